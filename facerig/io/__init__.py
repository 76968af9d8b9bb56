"""Files at the edges: atomic writes, OpenImageIO images and bit depths, normal maps
and masks as files, and the position-keeping YAML reader rigs and keyframes share.

May import, of facerig: ``errors`` and ``maps``.
"""
