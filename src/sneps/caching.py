"""Where lark keeps the analysis of a grammar between processes.

A grammar's LALR tables take a quarter of a second to compute and a twentieth to load:
lark saves them (``cache=``) to a file named by the grammar's digest and lark's version, in
the user's own cache directory (``$XDG_CACHE_HOME/sneps-uxo``, by default
``~/.cache/sneps-uxo``), not the shared temporary directory, since lark loads it with
pickle. Where that directory cannot be made, or is another user's or writable by others,
nothing is cached.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import sys
from pathlib import Path
from typing import Any

__all__ = ["cache_dir", "lark_cache", "load_pickled", "save_pickled"]

_KEEP = 64  # files of one name kept: the newest


def cache_dir() -> Path | None:
    """The user's cache directory of the project (made, private), or None."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    path = Path(base) / "sneps-uxo"
    try:
        path.mkdir(mode=0o700, parents=True, exist_ok=True)
        st = path.stat()
    except OSError:
        return None
    # Pickles are loaded from it: only from a directory of this user's that no one else can
    # write into (one given through XDG_CACHE_HOME may be shared).
    getuid = getattr(os, "getuid", None)
    if getuid is not None and (st.st_uid != getuid() or st.st_mode & 0o022):
        return None
    return path if os.access(path, os.W_OK) else None


def lark_cache(name: str, grammar: str) -> str | bool:
    """The ``cache=`` argument of :class:`lark.Lark` for ``grammar`` (False: no cache)."""
    import lark

    where = cache_dir()
    if where is None:
        return False
    digest = hashlib.sha256(grammar.encode("utf-8")).hexdigest()[:20]
    return str(where / f"{name}-{digest}-lark{lark.__version__}.pickle")


def _path(name: str, text: str, suffix: str) -> Path | None:
    import lark

    where = cache_dir()
    if where is None:
        return None
    digest = hashlib.sha256(text.encode("utf-8")).hexdigest()[:20]
    py = "".join(map(str, sys.version_info[:2]))
    return where / f"{name}-{digest}-lark{lark.__version__}-py{py}.{suffix}"


def load_pickled(name: str, text: str) -> Any:
    """What :func:`save_pickled` kept for ``text`` under ``name``; None when nothing is.

    A file that cannot be read back (damaged, another version) counts as nothing.
    """
    path = _path(name, text, "pickle")
    if path is None or not path.is_file():
        return None
    try:
        with path.open("rb") as f:
            kept_text, value = pickle.load(f)
    except Exception:  # damaged or of another version: built again
        return None
    return value if kept_text == text else None


def save_pickled(name: str, text: str, value: Any) -> None:
    """Keep ``value``, computed from ``text``, for later processes.

    The newest few of ``name`` are kept; nothing when it cannot be written.
    """
    path = _path(name, text, "pickle")
    if path is None:
        return
    part = path.with_name(f"{path.name}.{os.getpid()}.part")
    try:
        with part.open("wb") as f:
            pickle.dump((text, value), f, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(part, path)  # whole or not at all, whatever other processes do
        kept = sorted(path.parent.glob(f"{name}-*.pickle"), key=lambda p: p.stat().st_mtime)
        for old in kept[:-_KEEP]:
            old.unlink(missing_ok=True)
    except OSError:
        part.unlink(missing_ok=True)
