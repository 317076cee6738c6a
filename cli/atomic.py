"""Writing outputs without clobbering what stands at the path (issue 6 item 6, issue 14 item 1).

What the target is decides how it is written:

* a **regular file** (or a name that does not exist yet) is written atomically: the data goes
  to a recognisably named temporary file beside the target (same file system), which is
  flushed, synced and renamed over the target only when the block ends without an error; on
  an error the temporary file is removed and the target is untouched. A **symlink** is
  followed to its final target, which is the file replaced, so the link stays a link. The
  replaced file keeps its **mode and ownership** (a 0600 file stays 0600).
* a regular file with **several hard links** is not renamed over (that would break the
  links): the data is staged in a temporary file first, so a failure while producing it
  leaves the target untouched, and then copied **into** the file, keeping its inode, links,
  mode and owner. This last copy is not atomic (a crash during it leaves a partial file); the
  links are worth more. The same copy is used when the file's owner cannot be kept (we are
  not root) or its folder is not writable.
* a **device, FIFO or socket** (``/dev/null``, ``/dev/stdout``, a named pipe) is written
  straight into, never replaced; ``-`` is handled by the commands as standard output.
* an **empty name** or a **folder** is refused with a message saying so.

Temporary names are ``.<name>.dsmt-grasp-<pid>-<random>.tmp<suffix>``; the ones left by a
process that no longer runs (``kill -9``) are swept from a folder the next time something is
written there (:func:`sweep_stale`). :func:`atomic_folder` does the same for a whole folder of
outputs (``simulate --out``), and :func:`refuse_same_file` keeps an output from overwriting an
input (same file by device and inode, also through links).

>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> with atomic_open(folder / "out.txt") as f:
...     _ = f.write("done\\n")
>>> (folder / "out.txt").read_text()
'done\\n'
"""
from __future__ import annotations

import contextlib
import errno
import os
import re
import shutil
import signal
import stat
import tempfile
import threading
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

__all__ = ["atomic_open", "atomic_path", "atomic_write_text", "atomic_write_bytes",
           "atomic_folder", "refuse_same_file", "same_file", "sweep_stale", "TEMP_TAG",
           "STALE_AFTER"]

#: The mark in every temporary name, so a person (and :func:`sweep_stale`) can tell ours.
TEMP_TAG = "dsmt-grasp"
#: A temporary file of a dead process is removed once it is this many seconds old (a margin
#: for a process in another PID namespace writing into a shared folder).
STALE_AFTER = 60.0

_TEMP_NAME = re.compile(rf"^\..*\.{TEMP_TAG}-(\d+)-[A-Za-z0-9_]+\.tmp")
_NAME_ROOM = 80   # characters of the target's name kept in a temporary name (NAME_MAX is 255)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


# --- what stands at the path ---------------------------------------------------------------

@dataclass(frozen=True)
class _Plan:
    """How to write one target: ``create`` / ``replace`` (rename a temporary file over it),
    ``copy`` (stage, then copy into the existing file) or ``direct`` (write straight in)."""

    kind: str
    path: Path                          # the final target (links resolved) or, for direct, as given
    stat: os.stat_result | None = None  # the existing target's


def _plan(path: str | os.PathLike[str]) -> _Plan:
    text = os.fspath(path)
    if not isinstance(text, str):
        text = os.fsdecode(text)
    if text == "":
        raise FileNotFoundError(errno.ENOENT, "empty file name; give a file name, or - for "
                                "standard output", text)
    if "\0" in text:
        raise FileNotFoundError(errno.EINVAL, "the file name contains a NUL character", text)
    try:
        st = os.stat(text)          # follows every link, down to what would be written
    except FileNotFoundError:
        if text.endswith(os.sep):
            raise IsADirectoryError(errno.EISDIR, "names a folder; give a file name", text) from None
        real = Path(os.path.realpath(text))   # a dangling link: its target is created
        if not real.parent.is_dir():
            raise FileNotFoundError(errno.ENOENT, f"folder {real.parent} does not exist",
                                    text) from None
        return _Plan("create", real)
    if stat.S_ISDIR(st.st_mode):
        raise IsADirectoryError(errno.EISDIR, "is a folder; give a file name", text)
    if not stat.S_ISREG(st.st_mode):
        return _Plan("direct", Path(text), st)
    if _through_magic_link(text):
        return _Plan("copy", Path(text), st)   # /dev/stdout to a file: write into what it names
    real = Path(os.path.realpath(text))
    try:
        found = os.stat(real)
    except OSError:
        found = None
    if found is None or (found.st_dev, found.st_ino) != (st.st_dev, st.st_ino):
        return _Plan("copy", Path(text), st)   # e.g. /proc/self/fd/1 to a file: no name to rename to
    if not os.access(real, os.W_OK):
        raise PermissionError(errno.EACCES, f"permission denied (the file is read-only, mode "
                              f"{stat.S_IMODE(st.st_mode):04o})", text)
    return _Plan("copy" if st.st_nlink > 1 else "replace", real, st)


_MAGIC = ("/proc/", "/dev/fd/", "/dev/std")


def _through_magic_link(text: str) -> bool:
    """Whether ``text`` or a link it leads through is a per-process name (``/dev/stdout``,
    ``/proc/self/fd/1``): what it names is an open file, which must be written into."""
    current = os.path.abspath(text)
    for _ in range(40):   # the kernel's own bound on a link chain
        if current.startswith(_MAGIC):
            return True
        try:
            link = os.readlink(current)
        except OSError:
            return False
        current = os.path.normpath(os.path.join(os.path.dirname(current), link))
    return False


# --- temporary files: recognisable names, sweeping of dead processes' ----------------------

def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):
        return True
    return True


def sweep_stale(folder: str | os.PathLike[str], *, older_than: float = STALE_AFTER) -> list[Path]:
    """Remove the temporary files and folders this program left in ``folder`` when a process
    was killed before cleaning up (its PID no longer runs, the file is older than
    ``older_than`` seconds); returns what was removed. Errors are ignored: sweeping is a
    courtesy, never a reason to fail.
    """
    removed: list[Path] = []
    now = time.time()
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        match = _TEMP_NAME.match(entry.name)
        if not match or int(match.group(1)) == os.getpid() or _alive(int(match.group(1))):
            continue
        try:
            if now - entry.stat(follow_symlinks=False).st_mtime < older_than:
                continue
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(entry.path)
            else:
                os.unlink(entry.path)
            removed.append(Path(entry.path))
        except OSError:
            continue
    return removed


def _temp_affixes(target: Path) -> tuple[str, str]:
    return f".{target.name[:_NAME_ROOM]}.{TEMP_TAG}-{os.getpid()}-", f".tmp{target.suffix[:20]}"


def _mkstemp(target: Path, folder: Path) -> Path:
    sweep_stale(folder)
    prefix, suffix = _temp_affixes(target)
    fd, name = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=folder)
    os.close(fd)
    return Path(name)


def _staging_file(plan: _Plan) -> Path:
    """A temporary file for ``plan``'s data: beside the target where it will be renamed, else
    beside it if possible, else in the system's temporary folder (never in /dev)."""
    if plan.kind in ("create", "replace"):
        return _mkstemp(plan.path, plan.path.parent)
    if plan.kind == "copy":
        with contextlib.suppress(OSError):
            return _mkstemp(plan.path, plan.path.parent)
    return _mkstemp(plan.path, Path(tempfile.gettempdir()))


def _unlink_quietly(path: Path) -> None:
    with contextlib.suppress(OSError):
        path.unlink()


# --- putting the data in place --------------------------------------------------------------

def _copy_into(source: Path, plan: _Plan) -> None:
    """Copy ``source`` into the existing target (its inode, links, mode and owner stay)."""
    with open(source, "rb") as src, open(plan.path, "wb") as dst:
        shutil.copyfileobj(src, dst, 1 << 20)
        dst.flush()
        if plan.kind == "copy":
            os.fsync(dst.fileno())


def _keeps_owner(tmp: Path, st: os.stat_result) -> bool:
    """Give ``tmp`` the owner of ``st``; False where that is not allowed (not root)."""
    mine = os.stat(tmp)
    if (mine.st_uid, mine.st_gid) == (st.st_uid, st.st_gid):
        return True
    try:
        os.chown(tmp, st.st_uid, st.st_gid)
    except PermissionError:
        return False
    return True


def _commit(tmp: Path, plan: _Plan) -> None:
    """Put the complete data of ``tmp`` at ``plan``'s target (see the module's docstring)."""
    if plan.kind == "create":
        os.chmod(tmp, 0o666 & ~_umask())   # mkstemp makes 0600; give the usual permissions
    elif plan.kind == "replace":
        assert plan.stat is not None
        if _keeps_owner(tmp, plan.stat):
            os.chmod(tmp, stat.S_IMODE(plan.stat.st_mode))   # after chown, which clears setuid
        else:
            plan = _Plan("copy", plan.path, plan.stat)
    if plan.kind in ("create", "replace"):
        os.replace(tmp, plan.path)
        return
    _copy_into(tmp, plan)
    _unlink_quietly(tmp)


@contextlib.contextmanager
def _signals_deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM while a few renames run, so a signal cannot land halfway."""
    if threading.current_thread() is not threading.main_thread() or not hasattr(signal, "pthread_sigmask"):
        yield
        return
    held = {signal.SIGINT, signal.SIGTERM}
    old = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


# --- the public writers ----------------------------------------------------------------------

@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path for ``path``'s data; on success it is put at ``path``.

    For writers that take a file name (matplotlib's ``savefig``, Graphviz): the temporary
    name keeps the target's suffix, so format detection by extension still works. When the
    block raises, or leaves no file at the temporary path, the target is left unchanged. A
    device or FIFO target gets the data copied into it at the end (it is never replaced).
    """
    plan = _plan(path)
    tmp = _staging_file(plan)
    try:
        yield tmp
        if not tmp.exists():
            raise FileNotFoundError(errno.ENOENT, "nothing was written", os.fspath(path))
        _commit(tmp, plan)
    except BaseException:
        _unlink_quietly(tmp)
        raise


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str], mode: str = "w", *,
                encoding: str | None = "utf-8", newline: str | None = None) -> Iterator[IO[Any]]:
    """Open ``path`` for writing so that nothing at it is clobbered (see the module docstring).

    ``mode`` is ``"w"`` (text, ``encoding`` and ``newline`` as for :func:`open`) or ``"wb"``.
    A regular file is written through a temporary file renamed over it on success; a device
    or FIFO is opened and written directly.
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"atomic_open: mode must be 'w' or 'wb', got {mode!r}")
    text_args: dict[str, Any] = {} if mode == "wb" else {"encoding": encoding, "newline": newline}
    plan = _plan(path)
    if plan.kind == "direct":
        with open(plan.path, mode, **text_args) as handle:
            yield handle
            handle.flush()
        return
    tmp = _staging_file(plan)
    try:
        with open(tmp, mode, **text_args) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        _commit(tmp, plan)
    except BaseException:
        _unlink_quietly(tmp)
        raise


def atomic_write_text(path: str | os.PathLike[str], text: str, *, encoding: str = "utf-8") -> None:
    """Write ``text`` to ``path`` without clobbering (:func:`atomic_open`)."""
    with atomic_open(path, "w", encoding=encoding) as f:
        f.write(text)


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` without clobbering (:func:`atomic_open`)."""
    with atomic_open(path, "wb") as f:
        f.write(data)


@contextlib.contextmanager
def atomic_folder(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary sibling folder to write a run's files into; on success each file is
    moved into ``path`` (made with its parents if missing) with SIGINT/SIGTERM held, so an interrupted run
    leaves ``path`` as it was, never old files mixed with new ones. Other files already in
    ``path`` stay. On an error the temporary folder is removed.

    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "run"
    >>> with atomic_folder(out) as staging:
    ...     _ = (staging / "a.txt").write_text("new")
    >>> sorted(p.name for p in out.iterdir())
    ['a.txt']
    """
    target = Path(path)
    if os.fspath(path) == "":
        raise FileNotFoundError(errno.ENOENT, "empty folder name", "")
    if target.exists() and not target.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, "exists and is not a folder", os.fspath(path))
    real = Path(os.path.realpath(target))
    parent = real.parent
    parent.mkdir(parents=True, exist_ok=True)   # as ``mkdir -p`` would
    sweep_stale(parent)
    prefix, _ = _temp_affixes(real)
    staging = Path(tempfile.mkdtemp(prefix=prefix, suffix=".tmp", dir=parent))
    try:
        yield staging
        with _signals_deferred():
            if not real.exists():
                os.chmod(staging, 0o777 & ~_umask())
                os.replace(staging, real)
                return
            for item in sorted(staging.iterdir()):
                if item.is_dir() and not (real / item.name).exists():
                    os.replace(item, real / item.name)
                elif not item.is_dir():
                    _commit(item, _plan(real / item.name))
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)


# --- an output that is an input --------------------------------------------------------------

def _identity(path: str | os.PathLike[str]) -> tuple[int, int] | None:
    """(device, inode) of a regular file at ``path`` (``-`` = standard input), else None."""
    try:
        st = os.fstat(0) if os.fspath(path) == "-" else os.stat(path)
    except (OSError, ValueError):
        return None
    return (st.st_dev, st.st_ino) if stat.S_ISREG(st.st_mode) else None


def same_file(a: str | os.PathLike[str], b: str | os.PathLike[str]) -> bool:
    """Whether ``a`` and ``b`` name the same existing regular file (through links, by device
    and inode); ``-`` stands for standard input.

    >>> same_file(__file__, __file__), same_file(__file__, "no-such-file")
    (True, False)
    """
    ours = _identity(a)
    return ours is not None and ours == _identity(b)


def refuse_same_file(output: str | os.PathLike[str] | None, output_flag: str,
                     inputs: Iterable[tuple[str, str | os.PathLike[str] | None]]) -> None:
    """Raise :class:`cli.errors.UsageError` when ``output`` is one of ``inputs``
    (``(flag, path)`` pairs) as a file, so writing would destroy what is being read."""
    from cli.errors import UsageError

    if output is None or os.fspath(output) == "-":
        return
    for flag, source in inputs:
        if source is not None and same_file(output, source):
            raise UsageError(f"{output_flag} {os.fspath(output)}: is the same file as {flag} "
                             f"{os.fspath(source)}; writing it would destroy the input; "
                             "write to another file")
