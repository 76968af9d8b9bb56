"""Where the repository's own files are, for tests that read them (configs/, maps/, tools/)."""

from __future__ import annotations

from pathlib import Path

#: The repository's root: the folder that holds facerig/, tests/ and configs/.
ROOT = Path(__file__).resolve().parents[2]
