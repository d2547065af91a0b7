"""``python -m sneps.english.make_skeleton``: ship the sentence skeleton compiled.

Writes ``src/sneps/english/_skeleton_data.py`` (beside this module): what lark compiles
``english.lark`` to, as plain data (:mod:`sneps.english.skeleton`), so that no run compiles
it. Run it again when ``english.lark`` changes or lark is upgraded; until then the data are
stale, and every process compiles the skeleton as if they were not there (a test says so).
"""

from __future__ import annotations

import sys
from pathlib import Path

import lark

from sneps.english.parsing import compile_skeleton, skeleton_text
from sneps.english.skeleton import module_text

__all__ = ["data_file", "main", "source"]


def data_file() -> Path:
    """Where the shipped data are: ``_skeleton_data.py`` beside this module."""
    return Path(__file__).with_name("_skeleton_data.py")


def source() -> str:
    """The data's source as it should be, for the skeleton and lark of this process."""
    text = skeleton_text()
    sk = compile_skeleton(text)
    return module_text(text, lark.__version__, sk.terminals, sk.rules, sk.helpers, sk.ignore)


def main(argv: list[str] | None = None) -> int:
    """Write the data; 2 for an argument (it takes none)."""
    args = sys.argv[1:] if argv is None else argv
    if args:
        sys.stderr.write("usage: python -m sneps.english.make_skeleton\n"
                         "writes what lark compiles english.lark to, as data, beside it\n")
        return 2
    out = data_file()
    out.write_text(source(), encoding="utf-8")
    print(f"{out}: the skeleton compiled by lark {lark.__version__}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
