"""``uxo sweep``'s throughput: the same 200 worlds with 1 and with 2 local workers.

``python -m bench sweep`` (or ``python -m bench.sweep [N] [--workers 1,2]``) runs a sweep
of N generated worlds (default 200, the default spec, seed 1) once for each number of
workers, each into a fresh directory, through the command itself
(:func:`uxo.sweep.command.main`), and prints the wall-clock time, worlds per second and
the speed-up over one worker, and the CPU time of the runs themselves (their records'
``cpu``: loading the agent in each process is not in it); it checks that every run gives
the same record (its CPU
time aside) whatever the number of workers. One worker runs in this process; more are a
pool of fresh processes, each paying for loading the agent once (some 1.5 s). The machine
is shared: a speed-up measured while other work runs is below the one an idle machine
gives. The figures go to ``bench/out/sweep.json`` too.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

OUT = Path(__file__).resolve().parent / "out"


def measure(worlds: int, workers: int, seed: int = 1) -> dict[str, Any]:
    """One sweep of ``worlds`` worlds with ``workers`` workers: its times and records."""
    from uxo.cli import main as uxo

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "sweep"
        wall0 = time.perf_counter()
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            status = uxo(["sweep", "--worlds", str(worlds), "--seed", str(seed), "--workers",
                          str(workers), "--out", str(out), "--no-plot"])
        wall = time.perf_counter() - wall0
        assert status == 0, f"uxo sweep exited {status}"
        records = {}
        cpu = 0.0
        for line in (out / "results.jsonl").read_text().splitlines():
            r = json.loads(line)
            cpu += r["cpu"]
            records[r["key"]] = {k: v for k, v in r.items() if k != "cpu"}
    verdicts: dict[str, int] = {}
    for r in records.values():
        verdicts[r["verdict"]] = verdicts.get(r["verdict"], 0) + 1
    return {"workers": workers, "worlds": worlds, "wall": wall, "cpu": cpu,
            "per_second": worlds / wall, "verdicts": verdicts, "records": records}


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its table."""
    p = argparse.ArgumentParser(prog="python -m bench.sweep")
    p.add_argument("worlds", nargs="?", type=int, default=200)
    p.add_argument("--workers", default="1,2", help="comma-separated (default 1,2)")
    ns = p.parse_args(sys.argv[1:] if argv is None else argv)
    counts = [int(w) for w in ns.workers.split(",")]
    runs = [measure(ns.worlds, w) for w in counts]
    base = runs[0]
    print(f"sweep: {ns.worlds} generated worlds (default spec, seed 1), "
          f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the end")
    print(f"  {'workers':>7} {'wall s':>8} {'run CPU s':>10} {'worlds/s':>9} {'speed-up':>9}")
    for r in runs:
        print(f"  {r['workers']:>7} {r['wall']:>8.1f} {r['cpu']:>10.1f} {r['per_second']:>9.2f} "
              f"{base['wall'] / r['wall']:>8.2f}x")
    same = all(r["records"] == base["records"] for r in runs)
    print(f"  verdicts {base['verdicts']}; the same records with every number of workers: "
          f"{'yes' if same else 'NO'}")
    OUT.mkdir(exist_ok=True)
    (OUT / "sweep.json").write_text(json.dumps(
        [{k: v for k, v in r.items() if k != "records"} for r in runs], indent=1) + "\n",
        encoding="utf-8")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
