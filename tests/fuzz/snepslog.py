"""Hypothesis strategies for SNePSLOG scripts.

Three families:

- :func:`grammar_scripts`: strings drawn straight from ``src/sneps/snepslog/snepslog.lark``
  (``hypothesis.extra.lark``), whatever the grammar allows, with terminals drawn from a small
  vocabulary so that the same names meet again;
- :func:`scripts`: well-formed commands built with the grammar's constructs in mind: terms,
  every connective and quantifier (with bound variables), SNeRE acts, plans and policies,
  priorities, and the commands (``perform``, ``clearkb``, ``WFF?``...);
- :func:`mutated_scripts`: a well-formed script mutated token by token (deleted, duplicated,
  swapped tokens, odd bytes, huge numbers, long names), as bytes, since a file on disk need
  not be UTF-8.
"""

from __future__ import annotations

import re
from pathlib import Path

from hypothesis import strategies as st
from hypothesis.extra.lark import from_lark
from lark import Lark

GRAMMAR = Path(__file__).resolve().parents[2] / "src" / "sneps" / "snepslog" / "snepslog.lark"

CONSTANTS = ("a", "b", "c", "Stu", "Bill", "Z1", "NOW", "you", "|odd name|")
PREDICATES = ("P", "Q", "R", "Person", "mortal", "Busy", "Armed", "Raining")
BINARY = ("Parent", "Likes", "Role")
ACTS = ("A", "B", "C", "Work(a)", "Dance")
VARIABLES = ("x", "y", "z")
ODD_STRINGS = ("", " ", "a\tb", "\\\"q\\\"", "é", "日本", "\\n", "x" * 40)

# ------------------------------------------------------------------ from the grammar

_ID = st.sampled_from(CONSTANTS[:-1] + PREDICATES + BINARY + VARIABLES + ("perform-x", "andy"))
# from_lark puts the ignored whitespace between tokens only now and then; a word ends with a
# space so that two words in a row stay two tokens.
_EXPLICIT = {
    "ID": _ID.map(lambda w: w + " "),
    "QID": st.sampled_from(["|a b|", "|and|", "|x\\|y|", "||"]),
    "STRING": st.sampled_from(['"hi"', '""', '"a \\" b"', '"\\\\"']),
    "QVAR": st.sampled_from(["?x ", "?y ", "?z "]),
    "NUMBER": st.sampled_from(["0 ", "1 ", "2 ", "3 ", "-1 ", "1.5 ", "1e3 ", "007 "]),
    "NIMPL": st.sampled_from(["1=>", "2=>", "0=>", "9=>"]),
    "WS": st.sampled_from([" ", "\n", "\t", "  "]),
    "COMMENT": st.sampled_from(["; note\n", ";\n"]),
    # issue 15: SNePS 2.8's other commands and names
    "EOL": st.just("\n"),
    "DIGITID": st.sampled_from(["16R ", "13RC8-C2 ", "2b "]),
    "LOADFILE": st.sampled_from(["load nosuch.snlog", 'demo "no such.snlog"',
                                 "demo nosuch.snlog t", "demo \\\n nosuch.snlog bv"]),
    "LISTASSERTEDCTX": st.just("list-asserted-wffs "),
    "ACTIVATE": st.just("activate "),
    "ACTIVATEBANG": st.just("activate! "),
    "QLIMIT": st.sampled_from(["?(1)", "?(2 1)"]),
    "LISPESC": st.sampled_from(["^^\n(f x)\n^^\n", "^ (car x)\n", "% (assert a b)\n"]),
    # issue 15 (parser2): a continued line, a wff's name with its !, demo's pause controls
    "CONT": st.sampled_from(["\\\n", " \\ \n"]),
    "WFFNAME": st.sampled_from(["wff1!", "WFF2!"]),
}


def grammar_scripts() -> st.SearchStrategy[str]:
    """Scripts drawn from the grammar itself: syntactically anything the lark file allows."""
    # The grammar's keywords are regexps with look-aheads (``/and(?![\w*-])/``), which
    # hypothesis cannot draw from exactly; give each its own word, and let the ignored
    # whitespace separate the tokens.
    text = GRAMMAR.read_text(encoding="utf-8")
    grammar = Lark(text, parser="lalr", start="start")
    explicit = dict(_EXPLICIT)
    for term in grammar.terminals:
        m = re.fullmatch(r"([a-z0-9-]+|_)\(\?!\[\\w\*-\]\)", term.pattern.value)
        if m:
            explicit[term.name] = st.just(m.group(1) + " ")
    return from_lark(grammar, start="start", explicit=explicit)


# ------------------------------------------------------------------ well-formed commands


@st.composite
def _arg(draw: st.DrawFn, bound: tuple[str, ...], query: bool) -> str:
    choices = list(CONSTANTS) + list(bound) * 3
    kind = draw(st.integers(0, 9))
    if kind == 0:
        return str(draw(st.integers(-3, 12)))
    if kind == 1:
        return '"' + draw(st.sampled_from(ODD_STRINGS)) + '"'
    if kind == 2:
        members = draw(st.lists(st.sampled_from(choices), min_size=1, max_size=3))
        return "{" + ", ".join(members) + "}"
    if kind == 3 and query:
        return draw(st.sampled_from(["?x", "?y"]))
    return draw(st.sampled_from(choices))


@st.composite
def atoms(draw: st.DrawFn, bound: tuple[str, ...] = (), query: bool = False) -> str:
    """An atomic proposition: ``P(a)``, ``Parent(x, {a, b})``, ``Holds(p-higher(A, B), NOW)``."""
    kind = draw(st.integers(0, 7))
    if kind == 0:
        return draw(st.sampled_from(PREDICATES[-3:]))  # a proposition with no argument
    if kind == 1:
        pred = draw(st.sampled_from(BINARY))  # drawn in this order: predicate, first, second
        first, second = draw(_arg(bound, query)), draw(_arg(bound, query))
        return f"{pred}({first}, {second})"
    if kind == 2:
        a1, a2 = draw(st.sampled_from(ACTS)), draw(st.sampled_from(ACTS))
        return f"Holds(p-higher({a1}, {a2}), NOW)"
    return f"{draw(st.sampled_from(PREDICATES))}({draw(_arg(bound, query))})"


def _members(w: st.SearchStrategy[str], lo: int = 1, hi: int = 4) -> st.SearchStrategy[str]:
    return st.lists(w, min_size=lo, max_size=hi).map(lambda xs: "{" + ", ".join(xs) + "}")


@st.composite
def wffs(draw: st.DrawFn, depth: int = 3, bound: tuple[str, ...] = (), query: bool = False) -> str:
    """A well-formed formula using every connective and quantifier of SNePSLOG."""
    if depth <= 0 or draw(st.integers(0, 3)) == 0:
        return draw(atoms(bound, query))
    sub = wffs(depth - 1, bound, query)
    kind = draw(st.integers(0, 15))
    if kind == 0:
        return f"~{draw(sub)}"
    if kind == 1:
        return f"({draw(sub)} and {draw(sub)})"
    if kind == 2:
        return f"({draw(sub)} or {draw(sub)})"
    if kind == 3:
        op = draw(st.sampled_from(["=>", "v=>", "&=>", "<=>"]))
        left = draw(_members(sub, 1, 3)) if op != "<=>" and draw(st.booleans()) else draw(sub)
        return f"({left} {op} {draw(sub)})"
    if kind == 4:
        ante = draw(st.lists(sub, min_size=1, max_size=4))
        n = draw(st.integers(1, len(ante)) if draw(st.integers(0, 4)) else st.integers(0, 5))
        return f"({{{', '.join(ante)}}} {n}=> {draw(sub)})"
    if kind == 5:
        conn = draw(st.sampled_from(["and", "or", "nand", "nor", "xor", "iff"]))
        return f"{conn}{draw(_members(sub))}"
    if kind == 6:
        ms = draw(st.lists(sub, min_size=1, max_size=4))
        i, j = _bounds(draw, len(ms))
        return f"andor({i}, {j}){{{', '.join(ms)}}}"
    if kind == 7:
        ms = draw(st.lists(sub, min_size=1, max_size=4))
        i, j = _bounds(draw, len(ms))
        tail = "" if draw(st.booleans()) else f", {j}"
        return f"thresh({i}{tail}){{{', '.join(ms)}}}"
    if kind in (8, 9, 10):
        vs = draw(st.lists(st.sampled_from(VARIABLES), min_size=1, max_size=2, unique=True))
        inner = wffs(depth - 1, bound + tuple(vs), query)
        if kind == 10:
            i, j = _bounds(draw, 2)
            k = j + draw(st.integers(0, 2))
            nums = [draw(st.sampled_from([str(n), str(n), "_"])) for n in (i, j, k)]
            return (f"nexists({', '.join(nums)})({', '.join(vs)})"
                    f"({draw(_members(inner, 1, 2))}: {draw(_members(inner, 1, 2))})")
        return f"all({', '.join(vs)})({draw(inner)})"
    return draw(atoms(bound, query))


def _bounds(draw: st.DrawFn, n: int) -> tuple[int, int]:
    """``i <= j <= n`` mostly, and now and then anything (refused with a located error)."""
    if draw(st.integers(0, 4)) == 0:
        return draw(st.integers(-1, 6)), draw(st.integers(-1, 6))
    i = draw(st.integers(0, n))
    return i, draw(st.integers(i, n))


@st.composite
def acts(draw: st.DrawFn, depth: int = 2) -> str:
    """A SNeRE act: primitive, mental or control."""
    if depth <= 0 or draw(st.integers(0, 2)) == 0:
        kind = draw(st.integers(0, 3))
        if kind == 0:
            n = draw(st.integers(1, 3))
            return "say(" + ", ".join(draw(_arg((), False)) for _ in range(n)) + ")"
        return draw(st.sampled_from(ACTS))
    sub = acts(depth - 1)
    prop = wffs(1)
    kind = draw(st.integers(0, 12))
    if kind == 0:
        return f"believe({draw(prop)})"
    if kind == 1:
        return f"disbelieve({draw(atoms())})"
    if kind == 2:
        return f"adopt({draw(policies(depth - 1))})"
    if kind == 3:
        return f"unadopt({draw(policies(depth - 1))})"
    if kind == 4:
        name = draw(st.sampled_from(["snsequence", "cascade"]))
        return f"{name}({', '.join(draw(st.lists(sub, min_size=1, max_size=3)))})"
    if kind == 5:
        name = draw(st.sampled_from(["do-all", "do-one", "p-do-all"]))
        return f"{name}({draw(_members(sub, 1, 3))})"
    if kind in (6, 7):
        name = "snif" if kind == 6 else "sniterate"
        guards = draw(st.lists(st.tuples(prop, sub), min_size=1, max_size=2))
        parts = [f"if({p}, {a})" for p, a in guards]
        if draw(st.booleans()):
            parts.append(f"else({draw(sub)})")
        return f"{name}({{{', '.join(parts)}}})"
    if kind in (8, 9):
        name = "withall" if kind == 8 else "withsome"
        pred = draw(st.sampled_from(PREDICATES))
        body = draw(st.sampled_from(['say(?x)', 'say("got", ?x)', 'believe(Q(?x))', draw(sub)]))
        els = f", {draw(sub)}" if draw(st.booleans()) else ""
        return f"{name}(?x, {pred}(?x), {body}{els})"
    if kind == 10:
        return f"achieve({draw(atoms())})"
    return draw(sub)


@st.composite
def policies(draw: st.DrawFn, depth: int = 1) -> str:
    """``whendo``, ``wheneverdo`` or ``ifdo`` of a proposition and an act."""
    name = draw(st.sampled_from(["whendo", "wheneverdo", "ifdo"]))
    return f"{name}({draw(wffs(1))}, {draw(acts(depth))})"


@st.composite
def plans(draw: st.DrawFn) -> str:
    """``ActPlan``, ``GoalPlan``, ``Precondition`` and ``Effect`` beliefs."""
    kind = draw(st.integers(0, 3))
    act = draw(st.sampled_from(ACTS))
    if kind == 0:
        return f"ActPlan({act}, {draw(acts())})"
    if kind == 1:
        return f"GoalPlan({draw(atoms())}, {draw(acts())})"
    if kind == 2:
        return f"Precondition({act}, {draw(atoms())})"
    return f"Effect({act}, {draw(atoms())})"


@st.composite
def commands(draw: st.DrawFn) -> str:
    """One SNePSLOG command, well formed."""
    kind = draw(st.integers(0, 14))
    if kind <= 3:
        return draw(wffs()) + draw(st.sampled_from([".", ".", "!"]))
    if kind <= 5:
        return draw(wffs(2, query=True)) + draw(st.sampled_from(["?", "?", "??"]))
    if kind == 6:
        return draw(plans()) + "."
    if kind == 7:
        return draw(policies()) + draw(st.sampled_from([".", "!"]))
    if kind <= 9:
        return "perform " + draw(acts())
    if kind == 10:
        frame = draw(st.sampled_from(["Frame1", "Frame2", "Person"]))
        slots = " ".join(draw(st.lists(st.sampled_from(["class", "member", "agent", "object"]),
                                       max_size=3)))
        return f"define-frame {frame} (nil {slots})"
    return draw(st.sampled_from([
        "clear-infer", "list-asserted-wffs", "set-mode-1", "set-mode-2", "set-mode-3",
        "list-wffs", "clearkb", "; a comment",
    ]))


def scripts(max_commands: int = 12) -> st.SearchStrategy[str]:
    """A well-formed script: a line per command."""
    return st.lists(commands(), min_size=1, max_size=max_commands).map(
        lambda cs: "\n".join(cs) + "\n")


# ------------------------------------------------------------------ mutations

_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|\|(?:[^|\\]|\\.)*\||[\w*?-]+|<=>|[0-9]*=>|&=>|\?\?|\S')

ODD_BYTES = (b"\x00", b"\xff", b"\xc3", b"\xe2\x80\xae", b"\r", b"\x1b[2J", b"\x0c", b"\t",
             "\u00a0".encode(), "\ufeff".encode(), "\U0001f600".encode(), b"\\", b'"', b"|")


@st.composite
def _odd_token(draw: st.DrawFn, huge: bool) -> bytes:
    kind = draw(st.integers(0, 5))
    if kind == 0:
        return draw(st.sampled_from(ODD_BYTES))
    if kind == 1:
        digits = draw(st.integers(20, 5000 if huge else 400))
        return b"9" * digits
    if kind == 2:
        return draw(st.sampled_from([b"1e308", b"-1e309", b"1e-400", b"-0", b"0.0000001"]))
    if kind == 3:
        n = draw(st.integers(50, 20000 if huge else 2000))
        return b"N" * n
    if kind == 4:
        return draw(st.binary(min_size=1, max_size=6))
    return draw(st.sampled_from([b"(", b")", b"{", b"}", b",", b".", b"!", b"?", b"~", b":",
                                 b"and", b"all(x)", b"perform", b"=>", b"\n"]))


@st.composite
def mutated_scripts(draw: st.DrawFn, huge: bool = False) -> bytes:
    """A well-formed script with a few tokens deleted, duplicated, swapped or replaced.

    Replaced by odd bytes, huge numbers or long names (``huge``: up to 5,000 digits and 20,000
    letters).
    """
    text = draw(scripts(6))
    tokens: list[bytes] = []
    seps: list[bytes] = []
    for line in text.splitlines():
        words = [t.encode() for t in _TOKEN.findall(line)]
        tokens += words
        seps += [b"\n"] + [b" "] * (len(words) - 1) if words else []
    if not tokens:
        tokens, seps = [b"P"], [b""]
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(tokens) - 1))
        op = draw(st.integers(0, 4))
        if op == 0 and len(tokens) > 1:
            del tokens[i], seps[i]
        elif op == 1:
            tokens.insert(i, tokens[i])
            seps.insert(i, b" ")
        elif op == 2:
            j = draw(st.integers(0, len(tokens) - 1))
            tokens[i], tokens[j] = tokens[j], tokens[i]
        elif op == 3:
            tokens[i] = draw(_odd_token(huge))
        else:
            tokens.insert(i, draw(_odd_token(huge)))
            seps.insert(i, draw(st.sampled_from([b"", b" ", b"\n"])))
    return b"".join(s + t for s, t in zip(seps, tokens, strict=True)) + b"\n"
