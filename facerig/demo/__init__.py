"""The bundled demo face made procedurally (head mesh and UVs, wrinkle creases, skin),
and the demo job that drives it end to end.

May import, of facerig: ``paper``, ``review``, ``engine`` and everything below them.
"""
