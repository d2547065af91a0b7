"""Verb forms, by lemminflect, and the statements derived from a template.

The agent's words for a state ("I am in {0}") give what the user says ("you are in {0}",
by the person shift), its yes-no question ("are you in {0}"), its negation ("I am not in
{0}") and its past ("I was in {0}"): by subject-auxiliary inversion, or by do-support for
a verb in the third person or the past ("does a motor need service"). Verb forms are never
written in a lexicon: lemminflect gives them ("going"/"went", "hiding"/"hid").

lemminflect's tables (and numpy, which it imports) take a third of a second and 68 MiB to
load, so what it says of each word of a lexicon is computed once, when the lexicon is
built, and shipped beside it as data (``LEXICON.forms.tsv``, written by ``python -m
sneps.english.make_forms LEXICON.toml``; :meth:`~sneps.english.Lexicon.load` reads it). A word
the data does not have (another lexicon, a word added since) is asked of lemminflect itself,
imported only then: its answer is the same as ever, where regular rules would get
irregular verbs wrong.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from functools import lru_cache
from pathlib import Path
from typing import Any, NamedTuple

from sneps.english.templates import Slot, Template

__all__ = ["VerbForms", "add_forms", "forms_file", "forms_of", "inflect", "lemminflect_forms",
           "lexicon_words", "negative_of", "past_of", "question_of", "read_forms",
           "shift_person", "subject_of", "write_forms"]

_TAGS = {"progressive": "VBG", "gerund": "VBG", "past": "VBD", "third": "VBZ"}


class VerbForms(NamedTuple):
    """What lemminflect says of one (lowercase) word, as this module asks it.

    ``inflections`` are its first VBG, VBD and VBZ forms as a lemma ("" for none);
    ``lemma`` and ``tense`` say that the word is the third person (``"third"``) or the
    past (``"past"``) of another verb, ``lemma`` (both "" otherwise); ``verb`` that it is
    a verb lemminflect knows in its plain form.
    """

    ing: str
    past: str
    third: str
    lemma: str
    tense: str
    verb: bool

    def inflection(self, tag: str) -> str:
        """The form of tag ``VBG``, ``VBD`` or ``VBZ``; "" for none."""
        return {"VBG": self.ing, "VBD": self.past, "VBZ": self.third}[tag]


_SHIPPED: dict[str, VerbForms] = {}  # what the lexicons' data files say, by word


def lemminflect_forms(word: str) -> VerbForms:
    """Ask lemminflect (imported on first use) what it says of ``word``, lowercased."""
    from lemminflect import getAllInflections, getInflection, getLemma

    lower = word.lower()

    def first(lemma: str, tag: str) -> str:
        forms: tuple[str, ...] = getInflection(lemma, tag=tag) or ()
        return str(forms[0]) if forms else ""

    lemma, tense = "", ""
    for found in getLemma(lower, upos="VERB") or ():
        if found == lower:
            continue
        if lower in (getInflection(found, tag="VBZ") or ()):
            lemma, tense = str(found), "third"
            break
        if lower in (getInflection(found, tag="VBD") or ()):
            lemma, tense = str(found), "past"
            break
    # A verb lemminflect knows in that form (its table of inflections: its table of
    # lemmas takes a tenth of a second more to load).
    verb = bool(getAllInflections(lower, upos="VERB"))
    return VerbForms(first(lower, "VBG"), first(lower, "VBD"), first(lower, "VBZ"), lemma,
                     tense, verb)


@lru_cache(maxsize=8192)
def forms_of(word: str) -> VerbForms:
    """What lemminflect says of ``word``: from a lexicon's data, else from lemminflect."""
    lower = word.lower()
    found = _SHIPPED.get(lower)
    return found if found is not None else lemminflect_forms(lower)


def add_forms(table: Mapping[str, VerbForms]) -> None:
    """Add what a lexicon's data file says (:func:`read_forms`) to what is known."""
    _SHIPPED.update(table)


_HEADER = "# word\ting\tpast\tthird\tlemma\ttense\tverb"
_COLUMNS = 7


def read_forms(text: str, file: str = "<forms>") -> dict[str, VerbForms]:
    """Read a data file of verb forms: a line a word, tab-separated, ``#`` comments.

    Raises :class:`ValueError` naming ``file`` and the line for a line of another shape.
    """
    out: dict[str, VerbForms] = {}
    for n, line in enumerate(text.splitlines(), 1):
        if not line or line.startswith("#"):
            continue
        cols = line.split("\t")
        if len(cols) != _COLUMNS or cols[6] not in ("0", "1") or not cols[0]:
            raise ValueError(f"{file}:{n}: expected {_COLUMNS} tab-separated columns "
                             f"(word, ing, past, third, lemma, tense, verb 0 or 1)")
        out[cols[0]] = VerbForms(cols[1], cols[2], cols[3], cols[4], cols[5], cols[6] == "1")
    return out


def write_forms(words: Iterable[str]) -> str:
    """The data file of ``words`` (lowercased, sorted), each asked of lemminflect."""
    import lemminflect

    lines = [f"# Verb forms by lemminflect {lemminflect.__version__}, generated: do not edit.",
             "# Regenerate with: python -m sneps.english.make_forms LEXICON.toml", _HEADER]
    for w in sorted({w.lower() for w in words if w and "\t" not in w}):
        f = lemminflect_forms(w)
        lines.append("\t".join((w, *f[:5], "1" if f.verb else "0")))
    return "\n".join(lines) + "\n"


def forms_file(lexicon: Path) -> Path:
    """Where the verb forms of the lexicon file ``lexicon`` are shipped: NAME.forms.tsv."""
    return lexicon.with_name(lexicon.stem + ".forms.tsv")


def lexicon_words(data: Any) -> set[str]:
    """Every word of a lexicon's TOML tables (keys and strings), and the person-shifted ones.

    A superset of the words whose forms building and saying the lexicon asks.
    """
    from sneps.english.words import words_of

    out: set[str] = set()
    todo: list[Any] = [data]
    while todo:
        v = todo.pop()
        if isinstance(v, dict):
            todo.extend(v.keys())
            todo.extend(v.values())
        elif isinstance(v, list):
            todo.extend(v)
        elif isinstance(v, str):
            out.update(w.lower() for w in words_of(v))
    out.update(_SHIFT.values())
    out.add("were")
    return out


@lru_cache(maxsize=4096)
def inflect(lemma: str, form: str) -> str:
    """Return ``lemma`` in ``form``, by lemminflect (regular rules for unknown verbs).

    The forms are ``"progressive"`` and ``"gerund"`` (VBG), ``"past"`` (VBD), ``"third"``
    (VBZ) and ``"base"`` (the lemma itself).
    """
    tag = _TAGS.get(form)
    if tag is None or not lemma:
        return lemma
    found = forms_of(lemma.lower()).inflection(tag)
    if found:
        return found
    if tag == "VBG":  # pragma: no cover - lemminflect inflects unknown words itself
        return (lemma[:-1] if lemma.endswith("e") and not lemma.endswith("ee") else lemma) + "ing"
    return lemma + ("d" if lemma.endswith("e") else "ed")  # pragma: no cover


def _verb_lemma(word: str) -> tuple[str, str] | None:
    """``(lemma, "third"|"past")`` when ``word`` is a third-person or past form of a verb."""
    f = forms_of(word.lower())
    return (f.lemma, f.tense) if f.tense else None


_SHIFT = {
    "i": "you", "am": "are", "me": "you", "my": "your", "mine": "yours",
    "myself": "yourself", "i'm": "you're", "i've": "you've", "i'll": "you'll",
}


def shift_person(t: Template) -> Template:
    """Return the agent's words as the user says them: I am -> you are, I was -> you were."""
    out: list[str | Slot] = []
    prev = ""
    for piece in t:
        if isinstance(piece, Slot):
            out.append(piece)
            prev = ""
            continue
        low = piece.lower()
        if low == "was" and prev == "i":
            out.append("were")
        else:
            out.append(_SHIFT.get(low, piece))
        prev = low
    return tuple(out)


_AUX = frozenset(
    {"am", "are", "is", "was", "were", "can", "could", "will", "would", "shall", "should",
     "may", "might", "must"}
)


def _aux_index(t: Template) -> int | None:
    for i, piece in enumerate(t):
        if isinstance(piece, str) and piece.lower() in _AUX:
            return i
    return None


def _verb_index(t: Template) -> tuple[int, str, str] | None:
    for i, piece in enumerate(t):
        if i == 0 or isinstance(piece, Slot):
            continue
        found = _verb_lemma(piece)
        if found is not None:
            return i, found[0], found[1]
    return None


def _has_not(t: Template) -> bool:
    return any((isinstance(p, str) and p.lower() in ("not", "never")) or
               (isinstance(p, str) and p.lower().endswith("n't")) for p in t)


_PRONOUNS = frozenset({"i", "you", "we", "they"})


def _plain_verb_after_pronoun(t: Template) -> bool:
    """Tell whether ``t`` is a pronoun and a verb in its plain form ("you have a UXO").

    Such a statement takes do-support: "do you have a UXO", "I do not have a UXO".
    """
    if len(t) < 2 or not all(isinstance(p, str) for p in t[:2]):
        return False
    subject, verb = str(t[0]).lower(), str(t[1]).lower()
    if subject not in _PRONOUNS or verb in _AUX:
        return False
    return forms_of(verb).verb


def question_of(t: Template) -> Template | None:
    """Return the yes-no question of a statement, or None when it cannot be derived.

    "you are in {0}" -> "are you in {0}", "a motor needs service" -> "does a motor need
    service", "you have a UXO" -> "do you have a UXO".
    """
    if not t or _has_not(t):
        return None
    i = _aux_index(t)
    if i is not None and i > 0:
        return (t[i],) + t[:i] + t[i + 1:]
    if _plain_verb_after_pronoun(t):
        return ("do",) + t
    found = _verb_index(t)
    if found is None:
        return None
    j, lemma, tense = found
    return ("does" if tense == "third" else "did",) + t[:j] + (lemma,) + t[j + 1:]


def negative_of(t: Template) -> Template | None:
    """Return the negation of a statement, or None when it cannot be derived.

    "I am in {0}" -> "I am not in {0}", "a motor needs service" -> "a motor does not need
    service".
    """
    if not t or _has_not(t):
        return None
    i = _aux_index(t)
    if i is not None and i > 0:
        return t[:i + 1] + ("not",) + t[i + 1:]
    if _plain_verb_after_pronoun(t):
        return t[:1] + ("do", "not") + t[1:]
    found = _verb_index(t)
    if found is None:
        return None
    j, lemma, tense = found
    return t[:j] + ("does" if tense == "third" else "did", "not", lemma) + t[j + 1:]


_PAST_AUX = {"am": "was", "is": "was", "are": "were", "can": "could", "will": "would",
             "shall": "should", "may": "might"}


def past_of(t: Template) -> Template | None:
    """Return the statement in the past, or None when it cannot be derived.

    "the battery is low" -> "the battery was low", "a motor needs service" -> "a motor
    needed service", "I have a UXO" -> "I had a UXO"; a statement already in the past is
    itself.
    """
    if not t:
        return None
    i = _aux_index(t)
    if i is not None and i > 0:
        word = str(t[i])
        past = _PAST_AUX.get(word.lower())
        if past is None:  # was, were, could, would, ... : already in the past
            return t
        return t[:i] + (past,) + t[i + 1:]
    if _plain_verb_after_pronoun(t):
        return t[:1] + (inflect(str(t[1]).lower(), "past"),) + t[2:]
    found = _verb_index(t)
    if found is None:
        return None
    j, lemma, tense = found
    if tense == "past":
        return t
    return t[:j] + (inflect(lemma, "past"),) + t[j + 1:]


def subject_of(t: Template) -> tuple[str, ...] | None:
    """Return the words of a statement's subject, before its auxiliary or verb.

    "the battery" of "the battery is low"; None when the subject holds a slot or cannot be
    found.
    """
    i = _aux_index(t)
    if i is None or i == 0:
        found = _verb_index(t)
        if found is None:
            return None
        i = found[0]
    head = t[:i]
    if not head or not all(isinstance(p, str) for p in head):
        return None
    return tuple(str(p).lower() for p in head)

