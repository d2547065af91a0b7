"""``uxo sweep``'s throughput: the same 200 worlds with 1 and with 2 local workers.

``python -m bench sweep`` (or ``python -m bench.sweep [N] [--workers 1,2] [--rounds R]``)
runs a sweep of N generated worlds (default 200, the default spec, seed 1) once for each
number of workers, in rounds (default 2: 1, 2, 1, 2 workers), each as ``uxo sweep`` in a
fresh process (``python -m uxo sweep``), so that what a user waits for is measured: the
command's own start-up, its workers' start-up and the runs. It prints, for each number of
workers, the best round's wall-clock time, the CPU time of all the processes (the command,
its forkserver and its workers: this process becomes their subreaper on Linux, to collect
them), the CPU time of the runs themselves (their records' ``cpu``), worlds per second and
the speed-up over one worker; it checks that every run gives the same record (its CPU time
aside) whatever the number of workers.

The machine may be shared: the rounds alternate so that a load that comes and goes falls on
both; a speed-up measured under load is below an idle machine's, and the CPU times say how
much work each did whatever the wall clock. The figures go to ``bench/out/sweep.json`` too.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

OUT = Path(__file__).resolve().parent / "out"
PR_SET_CHILD_SUBREAPER = 36


def _subreaper() -> bool:
    """Make this process the reaper of its orphaned descendants (Linux).

    So that their CPU time (the forkserver's, which outlives the command by a moment) is
    counted.
    """
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return bool(libc.prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) == 0)
    except (OSError, AttributeError):
        return False


def _reap() -> None:
    """Wait for every descendant left (the orphans this process reaps)."""
    while True:
        try:
            os.waitpid(-1, 0)
        except ChildProcessError:
            return


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def measure(worlds: int, workers: int, seed: int = 1) -> dict[str, Any]:
    """One ``uxo sweep`` of ``worlds`` worlds with ``workers`` workers, in a fresh process.

    Returns its times and records.
    """
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "sweep"
        cpu0 = _children_cpu()
        wall0 = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-m", "uxo", "sweep", "--worlds", str(worlds), "--seed", str(seed),
             "--workers", str(workers), "--out", str(out), "--no-plot"],
            capture_output=True, text=True, check=False)
        wall = time.perf_counter() - wall0
        _reap()
        cpu = _children_cpu() - cpu0
        assert done.returncode == 0, f"uxo sweep exited {done.returncode}: {done.stderr[-2000:]}"
        records = {}
        run_cpu = 0.0
        for line in (out / "results.jsonl").read_text().splitlines():
            r = json.loads(line)
            run_cpu += r["cpu"]
            records[r["key"]] = {k: v for k, v in r.items() if k != "cpu"}
    verdicts: dict[str, int] = {}
    for r in records.values():
        verdicts[r["verdict"]] = verdicts.get(r["verdict"], 0) + 1
    return {"workers": workers, "worlds": worlds, "wall": wall, "cpu": cpu, "run_cpu": run_cpu,
            "per_second": worlds / wall, "verdicts": verdicts, "records": records}


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its table."""
    p = argparse.ArgumentParser(prog="python -m bench.sweep")
    p.add_argument("worlds", nargs="?", type=int, default=200)
    p.add_argument("--workers", default="1,2", help="comma-separated (default 1,2)")
    p.add_argument("--rounds", type=int, default=2, help="rounds of each (default 2)")
    ns = p.parse_args(sys.argv[1:] if argv is None else argv)
    counts = [int(w) for w in ns.workers.split(",")]
    reaping = _subreaper()
    load0 = os.getloadavg()[0]
    rounds: dict[int, list[dict[str, Any]]] = {w: [] for w in counts}
    for _ in range(max(1, ns.rounds)):
        for w in counts:
            rounds[w].append(measure(ns.worlds, w))
    best = {w: min(rs, key=lambda r: r["wall"]) for w, rs in rounds.items()}
    base = best[counts[0]]
    print(f"sweep: {ns.worlds} generated worlds (default spec, seed 1), {os.cpu_count()} cores, "
          f"load average {load0:.1f} at the start and {os.getloadavg()[0]:.1f} at the end; "
          f"the best of {max(1, ns.rounds)} alternating rounds"
          + ("" if reaping else " (the forkserver's CPU is not counted here)"))
    print(f"  {'workers':>7} {'wall s':>8} {'CPU s':>8} {'run CPU s':>10} {'worlds/s':>9} "
          f"{'speed-up':>9}  walls of the rounds")
    for w in counts:
        r = best[w]
        walls = " ".join(f"{x['wall']:.1f}" for x in rounds[w])
        print(f"  {w:>7} {r['wall']:>8.1f} {r['cpu']:>8.1f} {r['run_cpu']:>10.1f} "
              f"{r['per_second']:>9.2f} {base['wall'] / r['wall']:>8.2f}x  {walls}")
    same = all(r["records"] == base["records"] for rs in rounds.values() for r in rs)
    print(f"  verdicts {base['verdicts']}; the same records with every number of workers: "
          f"{'yes' if same else 'NO'}")
    OUT.mkdir(exist_ok=True)
    (OUT / "sweep.json").write_text(json.dumps(
        [{k: v for k, v in r.items() if k != "records"} for rs in rounds.values() for r in rs],
        indent=1) + "\n", encoding="utf-8")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
