"""The paper's test: maps computed from geometry, its failed networks, the comparison
of every method against the truth, and the report.

May import, of facerig: ``review``, ``engine`` and everything below them.
"""
