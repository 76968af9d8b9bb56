"""The YAML rig: its schema, parsing with source positions, driver expressions, and
sampling curves into per-frame layer-weight tables.

May import, of facerig: ``errors``, ``maps``, ``io`` and ``curves``.
"""
