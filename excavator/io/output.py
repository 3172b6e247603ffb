"""Writing outputs so that a failed run leaves nothing behind and harms nothing it replaces.

A run's outputs (stdout, ``--output FILE``, side files such as ``--plot`` and ``--html``) are
opened through one ``Outputs`` and committed together when the run succeeds, or discarded
together when it fails, is interrupted or is stopped by a signal:

- a regular file (or a new one) is written to a partial file in its folder,
  ``.NAME.excavator-partial.PID.RANDOM``, then renamed over it: atomic, and the file keeps an
  existing file's permission bits. A run killed by SIGKILL (or a power cut) can leave that
  partial and nothing else; the next run that writes NAME removes the partials whose process
  is gone, never a live run's;
- a symlink is followed, and its target is written as above;
- a device, FIFO or socket cannot be replaced atomically: the output is spooled and then
  written straight into it (``/dev/full`` then fails with "No space left on device");
- stdout is spooled too, so that a failed run prints nothing;
- the spool keeps 8 MiB in memory, then goes to a file in the temporary folder
  (``tempfile.gettempdir()``), so that a large run to stdout or a device needs room there:
  ``landing`` says where each output's bytes land, for the disk check before a run.

Every error names the user's path, never a temporary one.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import shutil
import stat
import sys
import tempfile
from pathlib import Path
from types import TracebackType
from typing import IO, Any, BinaryIO, TextIO, cast

from excavator.errors import OutputError

__all__ = ["PARTIAL", "Outputs", "free_space", "landing", "write_atomically"]

PARTIAL = "excavator-partial"
"""The word in a partial file's name: ``.NAME.excavator-partial.PID.RANDOM``."""

SPOOL_IN_MEMORY = 8 << 20
"""Bytes of spooled output (stdout, devices) kept in memory before it goes to a temporary
file."""


class _Entry:
    """One pending output: ``stream`` to write to; ``commit`` or ``discard`` at the end."""

    def __init__(self, shown: Path | str, binary: bool, raw: IO[bytes]) -> None:
        self.shown, self.raw = shown, raw
        self.stream: IO[Any] = (
            raw
            if binary
            else io.TextIOWrapper(raw, encoding="utf-8", newline="", write_through=False)
        )

    def prepare(self) -> None:
        """Flush what was written, so that ``commit`` has as little left as possible to fail."""
        try:
            self.stream.flush()
        except OSError as error:
            raise _named(self.shown, error) from None

    def commit(self) -> None:
        raise NotImplementedError

    def discard(self) -> None:
        """Drop what was written, without flushing buffers into the file first."""
        inner = getattr(self.raw, "raw", self.raw)
        inner.close()


class _NamedBuffer(io.BufferedWriter):
    """A file's buffer whose write errors (a full disk) name the user's path."""

    def __init__(self, fd: int, shown: Path | str) -> None:
        super().__init__(io.FileIO(fd, "wb"))
        self.shown = shown

    def write(self, data: Any) -> int:
        try:
            return super().write(data)
        except OSError as error:
            raise _named(self.shown, error) from None

    def flush(self) -> None:
        try:
            super().flush()
        except OSError as error:
            raise _named(self.shown, error) from None


class _Atomic(_Entry):
    """A regular file: a temporary file beside it, renamed over it."""

    def __init__(self, shown: Path, target: Path, binary: bool) -> None:
        _remove_dead_partials(target)
        try:
            fd, self.tmp = tempfile.mkstemp(
                prefix=f".{target.name}.{PARTIAL}.{os.getpid()}.", dir=target.parent
            )
        except OSError as error:
            raise _named(shown, error) from None
        try:
            mode = stat.S_IMODE(target.stat().st_mode)
        except FileNotFoundError:
            mode = 0o666 & ~_umask()  # as open() would make it, not mkstemp's 0600
        os.fchmod(fd, mode)
        self.target, self.buffer = target, _NamedBuffer(fd, shown)
        super().__init__(shown, binary, self.buffer)

    def prepare(self) -> None:
        super().prepare()
        try:
            os.fsync(self.raw.fileno())
        except OSError as error:
            raise _named(self.shown, error) from None

    def commit(self) -> None:
        try:
            self.buffer.raw.close()
            os.replace(self.tmp, self.target)
        except OSError as error:
            self.discard()
            raise _named(self.shown, error) from None

    def discard(self) -> None:
        super().discard()
        if os.path.lexists(self.tmp):
            os.unlink(self.tmp)


class _Direct(_Entry):
    """A device, FIFO or stdout: spooled, then written straight into it."""

    def __init__(self, shown: Path | str, target: Path | None, binary: bool) -> None:
        self.target = target
        super().__init__(shown, binary, tempfile.SpooledTemporaryFile(max_size=SPOOL_IN_MEMORY))  # noqa: SIM115

    def prepare(self) -> None:
        super().prepare()
        if self.target is None and _is_terminal(sys.stdout):
            _screenful(self.raw)

    def commit(self) -> None:
        self.raw.seek(0)
        try:
            if self.target is None:
                _to_stdout(self.raw)
            else:
                with self.target.open("wb") as device:
                    shutil.copyfileobj(self.raw, device)
        except BrokenPipeError:
            raise
        except OSError as error:
            raise _named(self.shown, error) from None
        finally:
            self.raw.close()


def _is_terminal(stream: Any) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def _screenful(spool: IO[bytes]) -> None:
    """Refuse to pour a CSV longer than the terminal's screen onto it: say what it is and how
    to send it elsewhere. Tables, JSON and prose are shown whatever their length."""
    spool.seek(0)
    header = spool.readline(4096)
    if not _CSV_HEADER.match(header):
        return
    lines, size = (
        1 + sum(block.count(b"\n") for block in iter(lambda: spool.read(1 << 20), b"")),
        spool.tell(),
    )
    if lines <= shutil.get_terminal_size().lines:
        return
    raise OutputError(
        f"stdout: the CSV is {_size(size)} ({lines:,} lines), more than a screen: send it to a "
        "file with --output FILE, or to a pipe (| less, > FILE)"
    )


_CSV_HEADER = re.compile(rb"^[A-Za-z_][A-Za-z0-9_]*(,[A-Za-z_][A-Za-z0-9_.]*)+\r?\n$")


def _to_stdout(spool: IO[bytes]) -> None:
    """Copy the spooled bytes to stdout: its binary buffer where it has one, else as text
    (a notebook's or a test's replacement stdout), chunk by chunk either way."""
    sys.stdout.flush()
    buffer = getattr(sys.stdout, "buffer", None)
    if buffer is not None:
        shutil.copyfileobj(spool, buffer)
        buffer.flush()
        return
    reader = io.TextIOWrapper(spool, encoding="utf-8", newline="")
    shutil.copyfileobj(reader, sys.stdout)
    reader.detach()
    sys.stdout.flush()


class Outputs:
    """The outputs of one run, committed when the ``with`` block ends without an exception,
    and all discarded when it ends with one (signals included). All are flushed (and files
    synced) first; then files are renamed into place, and devices and stdout, which cannot
    be taken back, are written last."""

    def __init__(self, name: str = "excavator", quiet: bool = False) -> None:
        self.name, self.quiet = name, quiet
        self._entries: list[_Entry] = []

    def open(self, path: Path | None) -> TextIO:
        """A text stream (UTF-8, ``\\n``) for ``path`` (None: stdout).

        Raises OutputError, naming ``path``, when it cannot be written: a missing or
        read-only folder, a directory, a device without write permission."""
        return cast(TextIO, self._open(path, binary=False))

    def open_binary(self, path: Path) -> BinaryIO:
        """A binary stream for ``path``, as ``open``; for pictures."""
        return cast(BinaryIO, self._open(path, binary=True))

    def _open(self, path: Path | None, binary: bool) -> IO[Any]:
        entry = _entry(path, binary)
        self._entries.append(entry)
        return entry.stream

    def __enter__(self) -> Outputs:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        entries, self._entries = self._entries, []
        if kind is not None:
            for entry in entries:
                entry.discard()
            return
        entries.sort(key=lambda entry: isinstance(entry, _Direct))  # stable: files first
        try:
            for entry in entries:
                entry.prepare()
        except BaseException:
            for entry in entries:
                entry.discard()
            raise
        for done, entry in enumerate(entries):
            try:
                entry.commit()
            except BaseException:
                for later in entries[done + 1 :]:
                    later.discard()
                raise
        for entry in entries:  # every regular file, said once it is in place
            if isinstance(entry, _Atomic) and not self.quiet:
                size = os.path.getsize(entry.target)
                print(f"wrote {entry.shown} ({_size(size)})", file=sys.stderr)


def _size(size: int) -> str:
    """A file's size for people: 512 B, 12.3 kB, 1.7 MB."""
    for unit, scale in (("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if size >= scale:
            return f"{size / scale:.1f} {unit}"
    return f"{size} B"


def _entry(path: Path | None, binary: bool) -> _Entry:
    if path is None:
        return _Direct("stdout", None, binary)
    target = Path(os.path.realpath(path))  # a symlink is followed to its target
    try:
        mode = target.stat().st_mode
    except FileNotFoundError:
        return _Atomic(path, target, binary)
    except OSError as error:
        raise _named(path, error) from None
    if stat.S_ISDIR(mode):
        raise OutputError(f"{path}: is a directory")
    if stat.S_ISREG(mode):
        return _Atomic(path, target, binary)
    if not os.access(target, os.W_OK):
        raise OutputError(f"{path}: cannot write: Permission denied")
    return _Direct(path, target, binary)


def _remove_dead_partials(target: Path) -> None:
    """Remove the partials of ``target`` left by runs whose process is gone (SIGKILL, a power
    cut); a live process's partial, or one whose process cannot be told, is left alone."""
    prefix = f".{target.name}.{PARTIAL}."
    try:
        names = [n for n in os.listdir(target.parent) if n.startswith(prefix)]
    except OSError:
        return
    for name in names:
        pid = name[len(prefix) :].split(".", 1)[0]
        if pid.isdigit() and not _alive(int(pid)):
            with contextlib.suppress(OSError):
                os.unlink(target.parent / name)


def _alive(pid: int) -> bool:
    """Whether process ``pid`` exists (another user's counts as alive)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


def landing(path: Path | None, size: float) -> Path | None:
    """The folder whose file system takes ``size`` bytes written to ``path`` (None: stdout):
    a regular file's own folder; the temporary folder for what the spool cannot keep in
    memory (stdout, devices, FIFOs); None where nothing lands on a disk, or the path cannot
    be written at all (its own error comes when it is opened)."""
    if path is not None:
        target = Path(os.path.realpath(path))
        try:
            mode = target.stat().st_mode
        except FileNotFoundError:
            return target.parent if target.parent.is_dir() else None
        except OSError:
            return None
        if stat.S_ISREG(mode):
            return target.parent
    return Path(tempfile.gettempdir()) if size > SPOOL_IN_MEMORY else None


def free_space(folder: Path) -> int:
    """Bytes free to an unprivileged user on ``folder``'s file system."""
    return shutil.disk_usage(folder).free


def write_atomically(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` as one run's only output: atomically for a regular file,
    straight into a device. A failure leaves any existing file as it was."""
    with Outputs() as outputs:
        outputs.open(path).write(text)


def _named(shown: Path | str, error: OSError) -> OutputError:
    return OutputError(f"{shown}: cannot write: {error.strerror or error}")


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask
