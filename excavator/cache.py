"""The package's cache folder, and atomic writes into it.

Things that are costly to make and the same every time for the same inputs (the URDF of a
parameter file, a compiled engine) are kept in ``$XDG_CACHE_HOME/excavator``, else
``~/.cache/excavator``, under names that hash their inputs. Entries are written atomically
(a temporary file renamed into place, never rewritten in place); a reader that finds one it
cannot use makes it again. Deleting the folder is always safe.

A cache folder that cannot be written (read-only, full, not a folder) is not an error: the
run falls back to a private temporary cache, removed when it ends, and says so in one line
on stderr.
"""

from __future__ import annotations

import atexit
import os
import shutil
import sys
import tempfile
from pathlib import Path

__all__ = ["cache_folder", "fall_back", "store"]

_private: Path | None = None


def cache_folder() -> Path:
    """``$XDG_CACHE_HOME/excavator``, else ``~/.cache/excavator``; this process's private
    cache once ``fall_back`` has chosen it."""
    if _private is not None:
        return _private
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "excavator"


def fall_back(folder: Path, error: OSError) -> Path:
    """Use a private temporary cache for the rest of the run, because ``folder`` could not
    be written (``error``): said once, on stderr. Returns the private folder."""
    global _private
    if _private is None:
        _private = Path(tempfile.mkdtemp(prefix="excavator-cache-"))
        atexit.register(shutil.rmtree, _private, ignore_errors=True)
        print(
            f"excavator: cache folder {folder} cannot be written "
            f"({error.strerror or error}): using a private temporary cache for this run",
            file=sys.stderr,
        )
    return _private


def store(path: Path, data: bytes) -> bool:
    """Write ``data`` to the cache entry ``path`` atomically, falling back to the private
    cache once where its folder cannot be written; False (nothing written) if neither can,
    which only costs the next run the time to make it again."""
    try:
        _write(path, data)
    except OSError as error:
        try:
            _write(fall_back(path.parent, error) / path.name, data)
        except OSError:
            return False
    return True


def _write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as out:
            out.write(data)
        os.replace(tmp, path)
    except OSError:
        os.unlink(tmp)
        raise
