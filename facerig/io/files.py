"""Files at the edges: readable checks that tell a missing file from an unreadable one,
output folders, and atomic writes (a file on disk is whole or absent)."""

from __future__ import annotations

import errno
import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from facerig.errors import FacerigError, InputError

__all__ = ["atomic_target", "check_readable", "ensure_folder", "read_bytes", "write_text",
           "write_error"]

# Why a write fails when the path given cannot be written: the user's input (exit 2).
# Every other reason (a full disk, a quota, an I/O error) is the machine's (exit 1).
_PATH_ERRNOS = frozenset({errno.EACCES, errno.EPERM, errno.EROFS, errno.ENOENT, errno.ENOTDIR,
                          errno.EISDIR, errno.ENAMETOOLONG, errno.ELOOP})


def write_error(path: str | os.PathLike, reason: str, code: int | None = None) -> FacerigError:
    """The error for a failed write of ``path``: an :class:`InputError` (exit 2) when the
    path itself cannot be written (``code`` a permission or missing-folder errno), else a
    :class:`FacerigError` (exit 1: the disk is full, a quota is reached, the device failed).
    """
    kind = InputError if code in _PATH_ERRNOS else FacerigError
    return kind(f"{path}: cannot write ({reason})")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def atomic_target(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` (same suffix); move it into place on success.

    On any failure the temporary file is removed and ``path`` is left as it was.
    """
    path = Path(path)
    folder = path.parent
    if not folder.is_dir():
        raise InputError(f"{path}: cannot write, folder {folder} does not exist")
    if path.is_dir():
        raise InputError(f"{path}: cannot write, it is a folder")
    try:
        handle, name = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}",
                                        dir=folder)
    except OSError as exc:
        raise write_error(path, exc.strerror, exc.errno) from exc
    os.close(handle)
    tmp = Path(name)
    try:
        os.chmod(tmp, 0o666 & ~_umask())
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise write_error(path, exc.strerror or str(exc), exc.errno) from exc
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def check_readable(path: str | os.PathLike, what: str | None = None) -> Path:
    """Refuse a path that is missing, a folder or unreadable, telling those cases apart.

    ``what`` names the kind of file in the messages (``"curve file does not exist"``).
    """
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: {what + ' ' if what else ''}does not exist")
    if path.is_dir():
        raise InputError(f"{path}: is a folder, not {'a ' + what if what else 'a file'}")
    if not os.access(path, os.R_OK):
        raise InputError(f"{path}: exists but cannot be read (permission denied)")
    return path


def read_bytes(path: str | os.PathLike, what: str | None = None) -> bytes:
    """A file's bytes, with an error that tells a missing file from an unreadable one."""
    path = check_readable(path, what)
    try:
        return path.read_bytes()
    except OSError as exc:
        raise InputError(f"{path}: exists but cannot be read ({exc.strerror})") from None


def ensure_folder(path: str | os.PathLike) -> Path:
    """Create an output folder (and its parents) unless it exists; name it if that fails."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{path}: cannot create the output folder ({exc.strerror})") from exc
    return path


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write a UTF-8 text file atomically."""
    with atomic_target(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)
