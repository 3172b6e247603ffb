"""The package's cache folder, and atomic writes into it.

Things that are costly to make and the same every time for the same inputs (the URDF of a
parameter file, a compiled engine) are kept in ``$XDG_CACHE_HOME/excavator``, else
``~/.cache/excavator``, under names that hash their inputs. Entries are written atomically
(a temporary file renamed into place, never rewritten in place); a reader that finds one it
cannot use makes it again. Deleting the folder is always safe.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

__all__ = ["cache_folder", "store"]


def cache_folder() -> Path:
    """``$XDG_CACHE_HOME/excavator``, else ``~/.cache/excavator``."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "excavator"


def store(path: Path, data: bytes) -> bool:
    """Write ``data`` to the cache entry ``path`` atomically; False (and nothing written) if
    the cache cannot be written, which only costs the next run the time to make it again."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
        with os.fdopen(fd, "wb") as out:
            out.write(data)
        os.replace(tmp, path)
    except OSError:
        return False
    return True
