"""The same script, or the same scenario and seed, gives the same output in every process.

Whatever Python's hash seed (the order of sets of terms must never leak into what is done).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

POLICIES = """\
Parent(abe, homer). Parent(homer, bart). Parent(homer, lisa). Parent(homer, maggie).
Parent(abe, herb). Parent(herb, zed). Parent(zed, {ann, bob, cy}).
all(x, z)(wheneverdo(Grandparent(x, z), say("grandparent", x, z))).
all(x, y, z)({Parent(x, y), Parent(y, z)} &=> Grandparent(x, z)).
Grandparent(?v, ?w)?
ActPlan(greet, do-all({say("hi"), say("ho"), say("ha"), believe({Seen(a), Seen(b), Seen(c)})})).
all(x)(wheneverdo(Seen(x), say("seen", x))).
perform greet
"""

KB = """\
all(x)(wheneverdo(Holding(x), say("I have it:", x))).
wheneverdo(Empty-handed, believe({Free(left), Free(right), Free(both)})).
all(x)(wheneverdo(Free(x), say("free", x))).
"""


def _run(args: list[str], seed: int, cwd: Path) -> str:
    env = {**os.environ, "PYTHONHASHSEED": str(seed)}
    done = subprocess.run([sys.executable, "-m", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    return done.stdout


# Slow: five sneps processes for each flag.
@pytest.mark.slow
@pytest.mark.parametrize("flags", [[], ["--trace"]])
def test_a_script_whose_policies_fire_on_many_derived_beliefs_prints_the_same_in_every_process(
    tmp_path: Path, flags: list[str]
) -> None:
    script = tmp_path / "order.snepslog"
    script.write_text(POLICIES)
    outputs = {
        _run(["sneps", "run", str(script), *flags], seed, tmp_path) for seed in (1, 2, 3, 4, 5)
    }
    assert len(outputs) == 1
    assert "grandparent abe bart" in outputs.pop()


# Slow: three uxo processes, each a whole Appendix A mission.
@pytest.mark.slow
def test_a_mission_with_extra_policies_gives_a_byte_identical_event_log_in_every_process(
    tmp_path: Path,
) -> None:
    kb = tmp_path / "extra.snepslog"
    kb.write_text(KB)
    logs = set()
    for seed in (1, 2, 3):
        log = tmp_path / f"events-{seed}.jsonl"
        _run(
            ["uxo", "demo", "gather", "--fast", "--kb", str(kb), "--events", str(log)],
            seed,
            tmp_path,
        )
        logs.add(log.read_bytes())
    assert len(logs) == 1
    assert b"free both" in logs.pop()
