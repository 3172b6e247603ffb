"""The step engine: the machine's equations in casadi, compiled to C for speed and exact
derivatives, checked against Pinocchio (``excavator.dynamics``) and the closed forms
(``excavator.hydraulics``). Needs the optional extra ``[engine]`` (casadi)."""

from __future__ import annotations

from excavator.engine.engine import (
    CHUNK,
    NO_COMPILER,
    Engine,
    build_engine,
    cache_folder,
    rollout,
    rollout_batch,
)

__all__ = [
    "CHUNK",
    "NO_COMPILER",
    "Engine",
    "build_engine",
    "cache_folder",
    "rollout",
    "rollout_batch",
]
