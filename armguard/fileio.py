"""Atomic file writes shared by every stage: a temp file in the target folder, then os.replace.

An interrupted write leaves the old file (or none) in place, never a half-written one.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def atomic_write(path, write, suffix: str | None = None) -> Path:
    """Call write(tmp_path) on a temp file beside `path`, then rename it to `path`; returns `path`.

    suffix: the temp file's suffix (libraries that pick a format from it, e.g. savefig or savez, need
    the real one); default the target's suffix.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix or path.suffix or ".tmp")
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def atomic_write_text(path, text: str) -> Path:
    return atomic_write(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))


def write_json(path, obj) -> Path:
    """Atomic JSON write (indent 1, a final newline): temp file in the same folder, then rename."""
    import json

    return atomic_write_text(path, json.dumps(obj, indent=1) + "\n")


def atomic_write_bytes(path, data: bytes) -> Path:
    return atomic_write(path, lambda tmp: Path(tmp).write_bytes(data))


# --- whole folders: staging, atomic swap, lock -------------------------------------------------------

_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two existing paths (Linux renameat2 RENAME_EXCHANGE); False if unsupported."""
    import ctypes
    import ctypes.util

    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    fn.restype = ctypes.c_int
    if fn(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    import errno

    if err in (errno.ENOSYS, errno.EINVAL, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), str(b))


def replace_dir(src, dst) -> None:
    """Put folder `src` at `dst`, replacing any folder there, so that `dst` is always either the old or the
    new complete folder (Linux: one atomic exchange). Elsewhere: dst -> a `.old` name, src -> dst, a window
    in which dst is missing but the old folder survives beside it."""
    import shutil

    src, dst = Path(src), Path(dst)
    if not dst.exists():
        os.rename(src, dst)
        return
    if _exchange(src, dst):
        shutil.rmtree(src, ignore_errors=True)          # src now holds the old folder
        return
    old = dst.with_name(f".{dst.name}.old-{os.getpid()}")
    os.rename(dst, old)
    os.rename(src, dst)
    shutil.rmtree(old, ignore_errors=True)


def _proc_start(pid: int) -> str:
    """The kernel's start time of `pid` (Linux /proc; '' elsewhere): tells a live owner from a reused pid."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        return stat.rsplit(")", 1)[1].split()[19]
    except (OSError, IndexError):
        return ""


def _alive(pid: int, start: str) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return not start or not _proc_start(pid) or _proc_start(pid) == start


class Locked(Exception):
    """Another live process holds the lock (its pid is in .pid)."""

    def __init__(self, path, pid):
        self.path, self.pid = path, pid
        super().__init__(f"{path} is held by pid {pid}")


class DirLock:
    """An exclusive lock on a target folder: `.<name>.lock` beside it, created with O_CREAT | O_EXCL.

    The file holds 'pid start_time'; a lock whose process is gone (or whose pid was reused) is stale and is
    taken over. `acquire()` raises Locked when a live process holds it.
    """

    def __init__(self, target):
        self.target = Path(target)
        self.path = self.target.with_name(f".{self.target.name}.lock")
        self.held = False

    def _read(self):
        try:
            pid_s, _, start = self.path.read_text().partition(" ")
            return int(pid_s), start.strip()
        except (OSError, ValueError):
            return None, ""

    def acquire(self) -> DirLock:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        me = f"{os.getpid()} {_proc_start(os.getpid())}\n"
        for _ in range(3):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                pid, start = self._read()
                if pid is None:                      # being written this instant, or garbage: look again
                    import time

                    time.sleep(0.05)
                    pid, start = self._read()
                    if pid is None:
                        self._break_stale()
                        continue
                if pid != os.getpid() and _alive(pid, start):
                    raise Locked(self.path, pid) from None
                self._break_stale()
                continue
            with os.fdopen(fd, "w") as fh:
                fh.write(me)
            self.held = True
            return self
        raise Locked(self.path, self._read()[0])

    def _break_stale(self):
        try:
            os.unlink(self.path)
        except FileNotFoundError:
            pass

    def release(self) -> None:
        if self.held:
            self.held = False
            self._break_stale()

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()


def clean_staging(target) -> list[Path]:
    """Remove staging and `.old` folders that killed writers left beside `target` (call with its lock held)."""
    import shutil

    target = Path(target)
    gone = []
    if not target.parent.is_dir():
        return gone
    for p in target.parent.glob(f".{target.name}.*"):
        if p.is_dir() and (".staging-" in p.name or ".old-" in p.name):
            shutil.rmtree(p, ignore_errors=True)
            gone.append(p)
    return gone


class staged_dir:
    """Write a whole folder, then put it in place at once.

        with staged_dir(out) as tmp:      # tmp: an empty folder beside out
            ...write files into tmp...
        # on success tmp replaced out (replace_dir); on an exception it is removed and out is untouched

    A killed writer leaves `out` as it was (old complete) plus a `.<out>.staging-*` folder that the next
    writer removes. With `lock=True` (default) a DirLock on `out` is held throughout (Locked if busy);
    pass `lock=<DirLock>` to reuse one acquired earlier (e.g. before a simulation).
    """

    def __init__(self, target, lock=True):
        self.target = Path(target)
        self._lock_arg = lock
        self.lock = None
        self.tmp = None

    def __enter__(self) -> Path:
        import tempfile

        if isinstance(self._lock_arg, DirLock):
            self.lock, self._own = self._lock_arg, False
        elif self._lock_arg:
            self.lock, self._own = DirLock(self.target).acquire(), True
        else:
            self._own = False
        try:
            self.target.parent.mkdir(parents=True, exist_ok=True)
            if self.lock is not None:
                clean_staging(self.target)
            self.tmp = Path(tempfile.mkdtemp(dir=self.target.parent, prefix=f".{self.target.name}.staging-"))
            os.chmod(self.tmp, 0o755)
        except BaseException:
            if self._own:
                self.lock.release()
            raise
        return self.tmp

    def __exit__(self, typ, val, tb):
        import shutil

        try:
            if typ is None:
                replace_dir(self.tmp, self.target)
            else:
                shutil.rmtree(self.tmp, ignore_errors=True)
        finally:
            if self._own:
                self.lock.release()
        return False


def lock_out_dir(out: Path, what: str = "run"):
    """The DirLock on an output folder, acquired (InputError on --out, exit 2, when another live writer holds it)."""
    from armguard.errors import InputError

    try:
        return DirLock(out).acquire()
    except Locked as e:
        raise InputError(out, "--out", f"another {what} (pid {e.pid}) is writing this folder; wait for it "
                                       f"or choose another --out (lock {e.path})") from None
