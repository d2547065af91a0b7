"""How far ``sneps`` answers SNePS 2.8's own SNePSLOG demonstrations as SNePS 2.8 does.

``python -m sneps.conformance [DIR] [-v]`` reads ``DIR/demos/NAME.snlog`` and, beside it,
``DIR/transcripts/NAME.out`` (what SNePS 2.8 printed running the demo, prompt by prompt),
runs each demo through a :class:`~sneps.session.Session`, and compares, command by command:

- **questions** (a wff ending in ``?`` or ``??``, and ``ask``, ``askifnot``, ``askwh``,
  ``askwhnot``): the answers as sets of terms, case-insensitively, with the elements of sets
  unordered, ignoring wff numbers and supports (whether those match too is counted apart),
  and what acts print while the question is answered (``ifdo``);
- **act outputs** (``perform``, and any other command during which SNePS 2.8 printed what
  acts say): the printed lines in order (in any order for ``do-all``, ``withall`` and
  ``sniterate``; only their number for ``do-one``, ``withsome`` and ``snif``, which choose);
- **forward inferences** (a wff ending in ``!``, ``activate``): the wffs printed;
- **listings** (``list-asserted-wffs``, ``list-wffs``, ``list-terms``): the wffs listed.

It prints one line a file, ``NAME.snlog: k/n questions agree (...)``, then the total
``N/M questions agree`` and the totals of the other kinds; ``-v`` shows every disagreement
with both sides. A file ``sneps`` cannot parse disagrees on every item. The tool exits 0
whatever the score (it measures), 1 only for a failure of its own; when DIR (by default
``../shared/sneps28``, looked for from the current directory and from the repository) is
absent it says it skipped and exits 0.

The transcripts are read as SNePS 2.8 prints (see :func:`parse_transcript`): a banner, then
one chunk a command, each ending in a ``CPU time : ...`` line. The demo file is cut into
commands as SNePS 2.8 reads them (see :class:`DemoReader`); the k-th command owns the k-th
chunk, and a chunk in which SNePS asked the user something (``=><=``, belief revision) took
as many following lines of the file as answers.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import TextIO

from .compare import FileResult, Item, compare_file, items_of
from .demo import DemoCommand, DemoReader, split_demo
from .running import run_sneps
from .terms import canonical_support, canonical_term
from .transcript import Chunk, Printed, Wff, parse_output_lines, parse_transcript, parse_wff_line

__all__ = [
    "Chunk",
    "DemoCommand",
    "DemoReader",
    "Item",
    "Printed",
    "Wff",
    "canonical_support",
    "canonical_term",
    "compare_file",
    "FileResult",
    "items_of",
    "parse_wff_line",
    "run_sneps",
    "find_dir",
    "main",
    "parse_output_lines",
    "parse_transcript",
    "split_demo",
]

# ----------------------------------------------------------------------------- the command

CATEGORIES = (
    ("question", "questions"),
    ("act", "act outputs"),
    ("forward", "forward inferences"),
    ("listing", "listings"),
)


def find_dir(start: Sequence[Path] = ()) -> Path | None:
    """``shared/sneps28`` beside the current directory or the repository, or above them."""
    here = Path(__file__).resolve()
    roots = [*start, Path.cwd(), here.parents[3] if len(here.parents) > 3 else here.parent]
    for root in roots:
        for d in (root, *root.resolve().parents):
            cand = d / "shared" / "sneps28"
            if (cand / "demos").is_dir():
                return cand
            if d.name == "shared" and (d / "sneps28" / "demos").is_dir():
                return d / "sneps28"
    return None


def pairs(folder: Path) -> Iterator[tuple[Path, Path]]:
    """Each ``demos/NAME.snlog`` with a ``transcripts/NAME.out``, by name."""
    for demo in sorted((folder / "demos").glob("*.snlog")):
        out = folder / "transcripts" / (demo.stem + ".out")
        if out.is_file():
            yield demo, out


def report(results: list[FileResult], verbose: bool, out: TextIO) -> None:
    """Print the score: a line a file, then the totals."""
    totals = {cat: [0, 0] for cat, _ in CATEGORIES}
    exact = 0
    for r in results:
        counts = {cat: r.count(cat) for cat, _ in CATEGORIES}
        for cat, (k, n) in counts.items():
            totals[cat][0] += k
            totals[cat][1] += n
        exact += sum(i.exact for i in r.items if i.category == "question")
        k, n = counts["question"]
        others = ", ".join(
            f"{name} {counts[cat][0]}/{counts[cat][1]}" for cat, name in CATEGORIES[1:]
        )
        out.write(f"{r.name}: {k}/{n} questions agree ({others})\n")
        if r.error:
            out.write(f"  sneps: {r.error}\n")
        if r.alignment:
            out.write(f"  note: {r.alignment}\n")
        if verbose:
            for item in r.items:
                if item.agree:
                    continue
                first = item.command.text.splitlines()[0]
                more = " ..." if "\n" in item.command.text else ""
                out.write(f"  line {item.command.line} ({item.category}): {first}{more}\n")
                out.write(f"    SNePS 2.8: {item.expected.show()}\n")
                out.write(f"    sneps:     {item.actual.show()}\n")
                if item.note:
                    out.write(f"    ({item.note})\n")
    k, n = totals["question"]
    out.write(f"{k}/{n} questions agree\n")
    out.write(f"{exact}/{n} questions agree with wff numbers and supports too\n")
    for cat, name in CATEGORIES[1:]:
        k, n = totals[cat]
        out.write(f"{k}/{n} {name} agree\n")


def main(argv: Sequence[str] | None = None, out: TextIO | None = None) -> int:
    """``python -m sneps.conformance [DIR] [-v]``."""
    o = out if out is not None else sys.stdout
    ap = argparse.ArgumentParser(
        prog="python -m sneps.conformance",
        description="Run SNePS 2.8's SNePSLOG demos through sneps and compare the answers "
        "with SNePS 2.8's transcripts.",
    )
    ap.add_argument("dir", nargs="?", help="the folder with demos/ and transcripts/ "
                    "(default: ../shared/sneps28, found from here or the repository)")
    ap.add_argument("-v", "--verbose", action="store_true", help="show each disagreement")
    ap.add_argument("--lenient", action="store_true",
                    help="pass over the commands sneps cannot parse instead of failing the "
                    "whole file (measures the reasoning apart from the syntax)")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds allowed a demo")
    ns = ap.parse_args(argv)
    try:
        folder = Path(ns.dir) if ns.dir else find_dir()
        if folder is None or not (folder / "demos").is_dir():
            where = ns.dir or "../shared/sneps28"
            o.write(f"skipped: no SNePS 2.8 demos at {where}\n")
            return 0
        results = [compare_file(d, t, ns.timeout, ns.lenient) for d, t in pairs(folder)]
        report(results, ns.verbose, o)
        o.flush()
        return 0
    except BrokenPipeError:
        return 0
    except Exception as exc:
        sys.stderr.write(f"sneps.conformance: internal error: {type(exc).__name__}: {exc}\n")
        return 1
