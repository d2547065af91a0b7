"""Knowledge bases written the SNePS 2.8 way, outside the demos, run as the manual says."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
HERE = ROOT / "tests" / "sneps28"
FILES = sorted(HERE.glob("*.snlog"))


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_a_sneps_2_8_style_file_runs_to_its_end_and_prints_what_the_manual_says(path: Path) -> None:
    # NAME.args: more arguments of ``sneps run`` (``--acts NAME_acts.py``), relative to here;
    # NAME.err: what goes to stderr (SNeBR's reports of a contradiction), else nothing.
    args = path.with_suffix(".args")
    extra = [f"tests/sneps28/{a}" if a.endswith(".py") else a
             for a in (args.read_text().split() if args.exists() else [])]
    out = subprocess.run(
        [sys.executable, "-m", "sneps", "run", f"tests/sneps28/{path.name}", *extra],
        capture_output=True,
        text=True,
        check=False,
        cwd=ROOT,
    )
    assert out.returncode == 0, out.stderr
    err = path.with_suffix(".err")
    assert out.stderr == (err.read_text() if err.exists() else "")
    assert out.stdout == path.with_suffix(".out").read_text()


def test_there_are_several_such_files() -> None:
    assert len(FILES) >= 4
