"""The layout: every module of the distribution holds one concern, in at most 600 lines."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODULES = sorted((ROOT / "src").rglob("*.py"))
# Data written by a program, not code read by people (each says which program writes it).
GENERATED = {"_skeleton_data.py"}


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT / "src")))
def test_a_module_is_at_most_600_lines(path: Path) -> None:
    if path.name in GENERATED:
        assert "do not edit" in path.read_text(encoding="utf-8")[:400]
        return
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= 600, f"{path.relative_to(ROOT)} has {lines} lines: split it by concept"
