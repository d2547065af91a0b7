"""Knowledge bases written the SNePS 2.8 way, outside the demos, run as the manual says."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).parent / "sneps28"
FILES = sorted(HERE.glob("*.snlog"))


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_a_sneps_2_8_style_file_runs_to_its_end_and_prints_what_the_manual_says(path: Path) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "sneps", "run", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    assert out.stderr == ""
    assert out.stdout == path.with_suffix(".out").read_text()


def test_there_are_several_such_files() -> None:
    assert len(FILES) >= 4
