"""Animation curves: :class:`~facerig.curves.curve.Curve` (Maya semantics), frame rates
and timecode, input channel names, and ``readers`` (one registry of file readers).

May import, of facerig: ``errors``, ``maps`` and ``io``.
"""
