"""Files at the edges: readable checks that tell a missing file from an unreadable one,
bounded reads, hashes of a file's bytes, output folders, atomic writes, and the rule that
no command writes over a file it reads.

A file on disk is whole or absent: every write goes to a temporary file beside its
target, is flushed to the disk and checked, then moved into place with ``os.replace``.
Inside :func:`staged`, a verb's writes land together only when all of them are complete,
so a failed or interrupted run leaves every earlier output as it was. Temporary names are
short and say which host and process made them, so a later run removes the ones a killed
process (SIGKILL) left behind.

Inside :func:`inputs_kept`, every file read through :func:`check_readable` (every reader
of facerig goes through it), or named with :func:`note_input` (a rig's maps, when the rig
is loaded), is an input, and an atomic write whose target is one of them (the same path
once links are resolved, or the same file) is refused, naming both, before it begins.
"""

from __future__ import annotations

import contextvars
import errno
import hashlib
import os
import signal
import socket
import tempfile
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from facerig.errors import FacerigError, InputError

__all__ = [
    "TEXT_LIMIT",
    "InputFiles",
    "atomic_target",
    "check_readable",
    "check_writable",
    "ensure_folder",
    "inputs_kept",
    "note_input",
    "read_bytes",
    "remove_stale_temps",
    "sha256_file",
    "staged",
    "unstaged",
    "write_error",
    "write_text",
]

#: The largest text input read (rigs, keyframes, takes, configs): no real one comes near.
TEXT_LIMIT = 256 * 2**20
_HASH_BLOCK = 1 << 20
#: Free space under which a written file is read back before it replaces anything: a
#: writer that ignores a full disk (some image writers do) leaves it truncated, and then
#: the disk is, necessarily, nearly full.
_LOW_SPACE = 8 * 2**20

# Why a write fails when the path given cannot be written: the user's input (exit 2).
# Every other reason (a full disk, a quota, an I/O error) is the machine's (exit 1).
_PATH_ERRNOS = frozenset({errno.EACCES, errno.EPERM, errno.EROFS, errno.ENOENT, errno.ENOTDIR,
                          errno.EISDIR, errno.ENAMETOOLONG, errno.ELOOP, errno.EEXIST})

_HOST = hashlib.blake2s(socket.gethostname().encode(), digest_size=2).hexdigest()
_TEMP = ".~fr."  # every temporary file starts so: .~fr.<host>.<pid>.<random><suffix>
_CLEANED: set[Path] = set()


def write_error(path: str | os.PathLike, reason: str, code: int | None = None, *,
                doing: str = "cannot write") -> FacerigError:
    """The error for a failed write of ``path``: an :class:`InputError` (exit 2) when the
    path itself cannot be written (``code`` a permission or missing-folder errno), else a
    :class:`FacerigError` (exit 1: the disk is full, a quota is reached, the device failed).
    """
    kind = InputError if code in _PATH_ERRNOS else FacerigError
    return kind(f"{path}: {doing} ({reason})")


@dataclass
class _Stage:
    """The writes of one :func:`staged` block: finished temporaries by target, and the
    folders the block created."""

    pending: dict[Path, Path] = field(default_factory=dict)
    created: list[Path] = field(default_factory=list)


_STAGE: contextvars.ContextVar[_Stage | None] = contextvars.ContextVar("stage", default=None)


class InputFiles:
    """The files a command reads, each with its role, which none of its outputs may
    replace. A file is known by its resolved path and, while it exists, by its device and
    inode (a hard link, or another spelling on a case-blind disk, is the same file)."""

    def __init__(self) -> None:
        self._roles: dict[str, tuple[Path, str | None]] = {}  # resolved path -> given, role
        self._ids: dict[tuple[int, int], str] = {}
        self._written: set[str] = set()

    @staticmethod
    def _identity(path: Path) -> tuple[str, tuple[int, int] | None]:
        try:
            stat = path.stat()
        except OSError:
            return os.path.realpath(path), None
        return os.path.realpath(path), (stat.st_dev, stat.st_ino)

    def add(self, path: str | os.PathLike, role: str | None = None) -> None:
        """Record ``path`` as read, as ``role`` (``"the base normal map of rig.yaml"``);
        a role given later replaces none given. A file this command wrote, read back, is
        not an input."""
        path = Path(path)
        if path.name.startswith(_TEMP):
            return
        resolved, identity = self._identity(path)
        if resolved in self._written:
            return
        if resolved not in self._roles or self._roles[resolved][1] is None:
            self._roles[resolved] = (path, role)
        if identity is not None:
            self._ids.setdefault(identity, resolved)

    def refuse(self, target: str | os.PathLike, label: str | None = None) -> None:
        """Refuse to write ``target`` (named as ``label`` where given) over an input, with
        an :class:`~facerig.errors.InputError` (exit 2) naming both and the input's role."""
        resolved, identity = self._identity(Path(target))
        found = self._roles.get(resolved) or self._roles.get(self._ids.get(identity, ""))
        if found is not None:
            path, role = found
            raise InputError(f"{label or target}: would write over {path}"
                             f"{f' ({role})' if role else ''}, which this command reads; "
                             f"nothing was written: choose another output")

    def wrote(self, target: Path) -> None:
        """Record ``target`` as this command's output."""
        self._written.add(os.path.realpath(target))


_INPUTS: contextvars.ContextVar[InputFiles | None] = contextvars.ContextVar("inputs",
                                                                          default=None)


@contextmanager
def inputs_kept() -> Iterator[InputFiles]:
    """Within, every file read is an input no atomic write may replace (see the module's
    docstring). A block inside another joins it."""
    inputs = _INPUTS.get()
    if inputs is not None:
        yield inputs
        return
    inputs = InputFiles()
    token = _INPUTS.set(inputs)
    try:
        yield inputs
    finally:
        _INPUTS.reset(token)


def note_input(path: str | os.PathLike, role: str | None) -> None:
    """Record ``path`` as an input of the running command, as ``role``, inside
    :func:`inputs_kept` (outside it, nothing is kept)."""
    inputs = _INPUTS.get()
    if inputs is not None:
        inputs.add(path, role)


@contextmanager
def staged() -> Iterator[None]:
    """Hold back every atomic write made inside until the block ends: then move them all
    into place; on any failure or interrupt discard them and the folders the block made.

    A block inside another joins it.
    """
    if _STAGE.get() is not None:
        yield
        return
    stage = _Stage()
    token = _STAGE.set(stage)
    try:
        yield
    except BaseException:
        for tmp in stage.pending.values():
            tmp.unlink(missing_ok=True)
        for folder in reversed(stage.created):
            try:
                folder.rmdir()
            except OSError:
                pass  # not empty: something else put a file there
        raise
    finally:
        _STAGE.reset(token)
    pending = list(stage.pending.items())
    try:
        while pending:
            path, tmp = pending[0]
            _replace(tmp, path)
            pending.pop(0)
    finally:  # an interrupt between two moves: what has not landed is removed
        for _, tmp in pending:
            tmp.unlink(missing_ok=True)


@contextmanager
def unstaged() -> Iterator[None]:
    """Let the writes made inside land at once, even within :func:`staged`: for work that
    lands as it goes by design (a bake's frames, which ``--resume`` trusts one by one)."""
    token = _STAGE.set(None)
    try:
        yield
    finally:
        _STAGE.reset(token)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # alive, another user's
    return True


def remove_stale_temps(folder: str | os.PathLike) -> None:
    """Remove the temporaries that processes of this host, now dead, left in ``folder``.

    Every write does so once per folder and process; a bake does again when done, as a
    worker killed mid-write leaves one.
    """
    folder = Path(folder)
    mine = f"{_TEMP}{_HOST}."
    try:
        entries = [entry.name for entry in os.scandir(folder) if entry.name.startswith(mine)]
    except OSError:
        return
    for name in entries:
        pid = name[len(mine):].split(".", 1)[0]
        if pid.isdigit() and int(pid) != os.getpid() and not _alive(int(pid)):
            (folder / name).unlink(missing_ok=True)


def _remove_stale_temps_once(folder: Path) -> None:
    if folder not in _CLEANED:
        _CLEANED.add(folder)
        remove_stale_temps(folder)


def _sync(path: Path) -> None:
    handle = os.open(path, os.O_RDONLY)
    try:
        os.fsync(handle)
    finally:
        os.close(handle)


def _replace(tmp: Path, path: Path) -> None:
    try:
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise write_error(path, exc.strerror or str(exc), exc.errno) from exc


def _low_on_space(folder: Path) -> bool:
    stats = os.statvfs(folder)
    return stats.f_bavail * stats.f_frsize < _LOW_SPACE


@contextmanager
def atomic_target(path: str | os.PathLike,
                  verify: Callable[[Path], None] | None = None) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` (same suffix); move it into place on success.

    The written file is flushed to the disk first; where the disk is nearly full,
    ``verify(tmp)`` reads it back and raises if it is not whole. On any failure or
    interrupt the temporary file is removed and ``path`` is left as it was. Inside
    :func:`staged`, the move waits for the end of the block.
    """
    path = Path(path)
    folder = path.parent
    if not folder.is_dir():
        raise InputError(f"{path}: cannot write, folder {folder} does not exist")
    if path.is_dir():
        raise InputError(f"{path}: cannot write, it is a folder")
    inputs = _INPUTS.get()
    if inputs is not None:
        inputs.refuse(path)
        inputs.wrote(path)
    _remove_stale_temps_once(folder)
    tmp: Path | None = None
    try:
        with _signals_held():  # an interrupt waits until the name is known, so it is cleaned
            handle, name = tempfile.mkstemp(prefix=f"{_TEMP}{_HOST}.{os.getpid()}.",
                                            suffix=path.suffix, dir=folder)
            tmp = Path(name)
        os.close(handle)
        os.chmod(tmp, 0o666 & ~_umask())
        yield tmp
        _sync(tmp)
        if verify is not None and _low_on_space(folder):
            verify(tmp)
        stage = _STAGE.get()
        if stage is None:
            os.replace(tmp, path)
        else:
            earlier = stage.pending.pop(path, None)
            stage.pending[path] = tmp  # the stage cleans it from here on
            if earlier is not None:
                earlier.unlink(missing_ok=True)
    except BaseException as exc:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise write_error(path, exc.strerror or str(exc), exc.errno) from exc
        raise


@contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back for a few instructions (main thread only)."""
    held = {signal.SIGINT, signal.SIGTERM}
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def check_writable(folder: str | os.PathLike, what: str = "output folder") -> None:
    """Refuse a folder no file can be written into (read-only, no permission), by making
    and removing a temporary there, named as every temporary is so a kill leaves none."""
    folder = Path(folder)
    name = None
    try:
        with _signals_held():
            handle, name = tempfile.mkstemp(prefix=f"{_TEMP}{_HOST}.{os.getpid()}.", dir=folder)
        os.close(handle)
    except OSError as exc:
        raise write_error(folder, f"{what}: {exc.strerror}", exc.errno) from None
    finally:
        if name is not None:
            os.unlink(name)


def check_readable(path: str | os.PathLike, what: str | None = None) -> Path:
    """Refuse a path that is missing, a folder or unreadable, telling those cases apart;
    inside :func:`inputs_kept`, the path is an input from then on.

    ``what`` names the kind of file in the messages (``"curve file does not exist"``).
    """
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: {what + ' ' if what else ''}does not exist")
    if path.is_dir():
        raise InputError(f"{path}: is a folder, not {'a ' + what if what else 'a file'}")
    if not os.access(path, os.R_OK):
        raise InputError(f"{path}: exists but cannot be read (permission denied)")
    note_input(path, f"the {what}" if what else None)
    return path


def read_bytes(path: str | os.PathLike, what: str | None = None, *,
               limit: int = TEXT_LIMIT) -> bytes:
    """A file's bytes, with an error that tells a missing file from an unreadable one, and
    one that names ``limit`` for a file (or a device such as /dev/zero) larger than it."""
    path = check_readable(path, what)
    try:
        with path.open("rb") as handle:
            data = handle.read(limit + 1)
    except OSError as exc:
        raise InputError(f"{path}: exists but cannot be read ({exc.strerror})") from None
    if len(data) > limit:
        raise InputError(f"{path}: larger than the {limit // 2**20} MiB limit for "
                         f"{what or 'this kind of file'}; no real one comes near it")
    return data


def sha256_file(path: str | os.PathLike) -> str:
    """The hex sha256 of a file's bytes, read in blocks (a bake's manifest records them)."""
    digest = hashlib.sha256()
    try:
        with open(path, "rb") as handle:
            while block := handle.read(_HASH_BLOCK):
                digest.update(block)
    except OSError as exc:
        raise InputError(f"{path}: cannot be read to hash it ({exc.strerror})") from None
    return digest.hexdigest()


def ensure_folder(path: str | os.PathLike) -> Path:
    """Create an output folder (and its parents) unless it exists; name it if that fails.

    Inside :func:`staged`, the folders made are removed again if the block fails.
    """
    path = Path(path)
    missing = [p for p in (path, *path.parents) if not p.exists()]
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise write_error(path, exc.strerror, exc.errno,
                          doing="cannot create the output folder") from exc
    stage = _STAGE.get()
    if stage is not None:
        stage.created += reversed(missing)
    return path


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write a UTF-8 text file atomically."""
    with atomic_target(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)
