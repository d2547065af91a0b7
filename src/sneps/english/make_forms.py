"""``python -m sneps.english.make_forms LEXICON.toml ...``: ship a lexicon's verb forms.

Writes ``LEXICON.forms.tsv`` beside each lexicon: what lemminflect says of every word of
it (:mod:`sneps.english.forms`), so that a run with that lexicon never loads lemminflect.
Run it again when a lexicon gains words; a word the file lacks is still asked of
lemminflect, so a stale file is slower, never wrong.
"""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

from sneps.english.forms import forms_file, lexicon_words, write_forms

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    """Write each lexicon's verb forms beside it; 2 for a bad argument or lexicon."""
    args = sys.argv[1:] if argv is None else argv
    if not args or any(a.startswith("-") for a in args):
        sys.stderr.write("usage: python -m sneps.english.make_forms LEXICON.toml ...\n"
                         "writes the verb forms of each lexicon's words beside it\n")
        return 2
    for a in args:
        path = Path(a)
        try:
            words = lexicon_words(tomllib.loads(path.read_text(encoding="utf-8")))
        except (OSError, tomllib.TOMLDecodeError) as exc:
            sys.stderr.write(f"{path}: error: {exc}\n")
            return 2
        out = forms_file(path)
        out.write_text(write_forms(words), encoding="utf-8")
        print(f"{out}: {len(words)} words")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
