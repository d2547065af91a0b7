"""Verb forms, by lemminflect, and the statements derived from a template.

The agent's words for a state ("I am in {0}") give what the user says ("you are in {0}",
by the person shift), its yes-no question ("are you in {0}"), its negation ("I am not in
{0}") and its past ("I was in {0}"): by subject-auxiliary inversion, or by do-support for
a verb in the third person or the past ("does a motor need service"). Verb forms are never
stored: lemminflect gives them ("going"/"went", "hiding"/"hid").
"""

from __future__ import annotations

from functools import lru_cache

from lemminflect import getAllInflections, getInflection, getLemma

from sneps.english.templates import Slot, Template

__all__ = ["inflect", "negative_of", "past_of", "question_of", "shift_person", "subject_of"]

_TAGS = {"progressive": "VBG", "gerund": "VBG", "past": "VBD", "third": "VBZ"}


@lru_cache(maxsize=4096)
def inflect(lemma: str, form: str) -> str:
    """Return ``lemma`` in ``form``, by lemminflect (regular rules for unknown verbs).

    The forms are ``"progressive"`` and ``"gerund"`` (VBG), ``"past"`` (VBD), ``"third"``
    (VBZ) and ``"base"`` (the lemma itself).
    """
    tag = _TAGS.get(form)
    if tag is None or not lemma:
        return lemma
    forms: tuple[str, ...] = getInflection(lemma.lower(), tag=tag) or ()
    if forms:
        return str(forms[0])
    if tag == "VBG":  # pragma: no cover - lemminflect inflects unknown words itself
        return (lemma[:-1] if lemma.endswith("e") and not lemma.endswith("ee") else lemma) + "ing"
    return lemma + ("d" if lemma.endswith("e") else "ed")  # pragma: no cover


@lru_cache(maxsize=4096)
def _verb_lemma(word: str) -> tuple[str, str] | None:
    """``(lemma, "third"|"past")`` when ``word`` is a third-person or past form of a verb."""
    lower = word.lower()
    lemmas: tuple[str, ...] = getLemma(lower, upos="VERB") or ()
    for lemma in lemmas:
        if lemma == lower:
            continue
        if lower in (getInflection(lemma, tag="VBZ") or ()):
            return str(lemma), "third"
        if lower in (getInflection(lemma, tag="VBD") or ()):
            return str(lemma), "past"
    return None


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
    # A verb lemminflect knows in that form (its table of inflections, already loaded for
    # the acts' forms: its table of lemmas takes a tenth of a second more to load).
    return bool(getAllInflections(verb, upos="VERB"))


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
