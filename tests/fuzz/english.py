"""Hypothesis strategies for English commands, questions and knowledge, and odd text.

The words come from ``src/uxo/lexicon.toml`` (each act's verb and rest, its other
``commands``, each state's sentences and questions, the role phrases, the individuals) and
the README's sentences; :func:`sentences` puts them in the forms a user says them (plainly,
politely, one after the other, timed ``@T``), and :func:`odd_text` is anything else.
"""

from __future__ import annotations

import functools
import re
import tomllib
from pathlib import Path

from hypothesis import strategies as st

LEXICON = Path(__file__).resolve().parents[2] / "src" / "uxo" / "lexicon.toml"

# The README's sentences (its section "The commands").
README_SENTENCES = (
    "Clear the field.", "Blow up the UXOs.", "Go to Z3.", "Recharge the battery.",
    "Talk to Bill.", "Park.", "Stop.", "Abort.", "Could you please clear the field?",
    "Go and recharge.", "Go to Z4 and then drop the UXO.",
    "Recharging the battery has higher priority than searching.",
    "If you are in Z4, dropping the UXO has higher priority than recharging the battery.",
    "If a motor needs service, abort what you are doing.", "Where are you?",
    "Where are you going?", "What are you doing?", "Are you carrying a UXO?",
    "Is the battery low?", "How is the battery?", "Why are you going to Z3?",
    "Where is the drop-off zone?", "Help.", "Clear Z1.",
)


def _lexicon() -> dict[str, object]:
    with LEXICON.open("rb") as f:
        return tomllib.load(f)


@functools.lru_cache(maxsize=64)
def phrases(zones: tuple[str, ...] = ("Z1", "Z2", "Z3", "Z4")) -> tuple[list[str], list[str]]:
    """The command phrases and the state sentences of the lexicon.

    Commands such as ``"go to Z3"``, states such as ``"the battery is low"``; ``{0}`` is filled by
    zones, role phrases and people.
    """
    lex = _lexicon()
    roles = [h for r in lex.get("roles", {}).values() for h in r.get("hear", [])]
    people = [i.get("say", k) for k, i in lex.get("individuals", {}).items()]
    people += [h for i in lex.get("individuals", {}).values() for h in i.get("hear", [])]
    fills = {"zone": list(zones) + roles, "person": people,
             "role": roles, "act": ["search", "recharge the battery", "go to Z1"]}

    def fill(template: str, kinds: list[str]) -> list[str]:
        if "{0}" not in template:
            return [template]
        kind = kinds[0] if kinds else "zone"
        return [template.replace("{0}", f) for f in fills.get(kind, fills["zone"])]

    commands: list[str] = []
    for act in lex.get("acts", {}).values():
        kinds = list(act.get("args", []))
        base = f"{act['verb']} {act.get('rest', '')}".strip()
        for t in [base, *act.get("commands", [])]:
            commands += fill(t, kinds)
    states: list[str] = []
    for state in lex.get("states", {}).values():
        kinds = list(state.get("args", []))
        for t in [state.get("say", ""), *state.get("hear", []), *state.get("question", [])]:
            if t:
                states += fill(t, kinds)
    return commands, states


_PRON = (("I am ", "you are "), ("my ", "your "), ("I ", "you "))


def _to_you(sentence: str) -> str:
    for a, b in _PRON:
        if sentence.startswith(a):
            return b + sentence[len(a):]
    return sentence


def _cap(s: str) -> str:
    return s[:1].upper() + s[1:]


def _gerund(phrase: str) -> str:
    verb, _, rest = phrase.partition(" ")
    stem = verb[:-1] if verb.endswith("e") and not verb.endswith("ee") else verb
    return (stem + "ing " + rest).strip()


@st.composite
def sentences(draw: st.DrawFn, zones: tuple[str, ...] = ("Z1", "Z2", "Z3", "Z4"),
              timed: bool = True) -> str:
    """An English sentence the agent may understand.

    A command (plainly, politely, two in a row), a question, or knowledge; now and then timed (``"@T
    ..."``).
    """
    commands, states = phrases(zones)
    kind = draw(st.integers(0, 9))
    if kind <= 3:
        c = draw(st.sampled_from(commands))
        form = draw(st.sampled_from(["{}.", "Please {}.", "Could you please {}?", "{}!", "{}"]))
        text = _cap(form.format(c))
    elif kind == 4:
        a, b = draw(st.sampled_from(commands)), draw(st.sampled_from(commands))
        text = _cap(f"{a} and then {b}.")
    elif kind == 5:
        s = _to_you(draw(st.sampled_from(states)))
        m = re.match(r"(you are|the battery is|[A-Z]\w* is) (.*)", s)
        if m and draw(st.booleans()):
            subject, verb = m.group(1).rsplit(" ", 1)
            text = f"{_cap(verb)} {subject} {m.group(2)}?"
        else:
            text = _cap(s) + "?"
    elif kind == 6:
        a, b = draw(st.sampled_from(commands)), draw(st.sampled_from(commands))
        text = f"{_cap(_gerund(a))} has higher priority than {_gerund(b)}."
        if draw(st.booleans()):
            text = f"If {_to_you(draw(st.sampled_from(states)))}, {text[0].lower()}{text[1:]}"
    elif kind == 7:
        c = draw(st.sampled_from(commands))
        text = draw(st.sampled_from([f"Why are you {_gerund(c)}?", f"Did you fail to {c}?",
                                     "What are you doing?", "Where are you going?"]))
    else:
        text = draw(st.sampled_from(README_SENTENCES))
    if timed and draw(st.integers(0, 5)) == 0:
        text = f"@{draw(st.integers(0, 3000))} {text}"
    return text


def odd_text() -> st.SearchStrategy[str]:
    """Text that is not English the agent knows.

    Any characters, escape sequences, long words, huge times after ``@``, option-like words.
    """
    return st.one_of(
        st.text(min_size=1, max_size=40),
        st.sampled_from([
            "\x1b[2J\x1b[HClear the field.", "\x1b]0;title\x07Park.", "-x", "--help", "@",
            "@-1 Park.", "@1e308 Park.", "@nan Park.", "@600000 Park.", "@0", "Go to Z99.",
            "Go to .", "Go to Z1 and then and then park.", "?", "!!!", ".", "Clear the field" * 50,
            "\u202eClear the field.", "Clear\x00the field.", "Go to " + "Z" * 5000 + ".",
            "Recharging the battery has higher priority than recharging the battery.",
            "If you are in Z4, abort what you are doing.", "Stop. Stop. Stop.",
        ]),
        st.lists(st.sampled_from(["go", "to", "the", "UXO", "Z1", "and", "then", "?", "not",
                                  "if", "you", "are", "battery", "field", "priority", "é"]),
                 min_size=1, max_size=8).map(" ".join),
    )


def says(zones: tuple[str, ...] = ("Z1", "Z2", "Z3", "Z4")) -> st.SearchStrategy[list[str]]:
    """The ``--say`` texts of a run: mostly English, now and then odd."""
    one = st.one_of(sentences(zones), sentences(zones), sentences(zones), odd_text())
    return st.lists(one, min_size=1, max_size=3)
