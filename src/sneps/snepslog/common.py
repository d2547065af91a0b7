"""What both SNePSLOG parsers share: the connectives' terms, names as written, counts.

Nothing here imports lark: the hand-written parser (:mod:`sneps.snepslog.fast`) and the
grammar's callbacks (:mod:`sneps.snepslog.builder`) build the same terms with these.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from operator import itemgetter

from sneps.terms import AndOr, Not, Term, Thresh, Variable, andor, members, neg, tset

__all__ = ["FOLDED", "KEYWORD_TYPES", "MAX_COUNT_DIGITS", "MODE3", "MODE3_FRAMES", "and_",
           "andor_term", "arity_error", "bind", "brief", "count", "count_value", "keyword_text",
           "line_ends", "load_parts", "or_", "set_mode_frames", "spelled", "unbind", "unquote"]

_ESCAPE = re.compile(r"\\(.)", re.S)
_ESCAPED = itemgetter(1)  # what an escape stands for (much faster than a template "\1")
_WHOLE = re.compile(r"-?[0-9]+")
MAX_COUNT_DIGITS = 18  # digits of a count (andor, thresh, nexists, i=>): more is refused


#: The terminals whose text is a Lisp symbol as SNePS 2.8 reads it (names, names that begin
#: with a digit, query variables): read without regard to case when symbols are folded.
#: ``|escaped|`` names and ``"strings"`` keep their case, as in Lisp.
FOLDED = frozenset({"ID", "DIGITID", "QVAR"})
#: The keyword terminals, read without regard to case where names are (SNePS 2.8's reader).
KEYWORD_TYPES = frozenset({
    "PERFORM", "CLEARKB", "CLEARINFER", "SETMODE1", "SETMODE2", "SETMODE3", "LISTASSERTED",
    "LISTWFFS", "DEFINEFRAME", "BRMODE", "BRTIEMODE", "BRARG", "SETORDER", "SETCONTEXT",
    "SETDEFAULTCONTEXT", "ADDTOCONTEXT", "REMOVEFROMCONTEXT", "LISTCONTEXTS",
    "DESCRIBECONTEXT", "EXPERT", "NORMAL", "UNLABELED", "COPYRIGHT", "RESETNET", "TRACE",
    "UNTRACE", "DESCRIBETERMS", "LISTTERMS", "BELIEFSABOUT", "UNDEFINEFRAME",
    "LISTASSERTEDCTX", "ASK", "ASKIFNOT", "ASKWH", "ASKWHNOT", "ACTIVATE", "ACTIVATEBANG",
    "LOADFILE", "DEMO", "ATTACHPRIMACTION", "AND", "OR", "NAND", "NOR", "XOR", "IFF", "ANDOR",
    "THRESH", "ALL", "NEXISTS", "VIMPL",
})


#: SNePS 2.8's frames predefined in Mode 3 (its ``set-mode-3`` lists them in this order): each
#: function symbol, as the engine spells it, with its relations (the first, ``nil`` or the
#: arc to the symbol itself, then one a place; so ``snsequence`` takes two acts).
MODE3_FRAMES: dict[str, tuple[str, ...]] = {
    "achieve": ("action", "object1"), "ActPlan": ("nil", "act", "plan"),
    "believe": ("action", "object1"), "disbelieve": ("action", "object1"),
    "adopt": ("action", "object1"), "unadopt": ("action", "object1"),
    "do-all": ("action", "object1"), "do-one": ("action", "object1"),
    "Effect": ("nil", "act", "effect"), "else": ("nil", "else"),
    "GoalPlan": ("nil", "goal", "plan"), "if": ("nil", "condition", "then"),
    "ifdo": ("nil", "if", "do"), "Precondition": ("nil", "act", "precondition"),
    "snif": ("action", "object1"), "sniterate": ("action", "object1"),
    "snsequence": ("action", "object1", "object2"), "whendo": ("nil", "when", "do"),
    "wheneverdo": ("nil", "whenever", "do"),
    "withall": ("action", "vars", "suchthat", "do", "else"),
    "withsome": ("action", "vars", "suchthat", "do", "else"),
}
#: The key of a frames' arities table that says the text is read in Mode 3, where every
#: function symbol is to have a frame (no SNePSLOG symbol is spelled so).
MODE3 = "(mode 3)"


def set_mode_frames(arities: dict[str, int], mode: str) -> None:
    """``set-mode-1``, ``-2`` or ``-3`` (``mode``): the frames defined before are forgotten.

    SNePS 2.8's ``set-mode-N`` resets the network and undefines the frames; Mode 3 has its
    predefined ones (:data:`MODE3_FRAMES`), and every other function symbol needs a
    ``define-frame`` (its manual: "the user must specify how terms are represented"), which
    the key :data:`MODE3` says.
    """
    arities.clear()
    if mode == "set-mode-3":
        arities.update({name: len(rels) - 1 for name, rels in MODE3_FRAMES.items()})
        arities[MODE3] = 0


def binder_args(name: str, args: list[Term]) -> list[Term]:
    """A ``withall``'s or ``withsome``'s arguments with its variables gathered in one set.

    SNePS 2.8's grammar names them one by one (``withall(?x, ?y, P(?x, ?y), A(?x, ?y))``:
    a symbol sequence, then the condition, the act and an optional default act); the
    engine takes them as one argument, a set (``{?x, ?y}``). Leading query variables are
    gathered while a condition and an act remain after them.
    """
    if name not in _BINDING_ACTS or len(args) < 4 or not isinstance(args[1], Variable):
        return args
    k = 2
    while k < len(args) - 2 and isinstance(args[k], Variable):
        k += 1
    return [tset(args[:k]), *args[k:]]


#: The acts that bind variables, whose default act (the last argument) may be left out.
_BINDING_ACTS = frozenset({"withall", "withsome"})


def arity_error(arities: dict[str, int], name: str, given: int) -> str | None:
    """What is wrong with ``name`` applied to ``given`` arguments, with these frames (or None).

    A frame fixes its symbol's number of arguments. (A symbol with no frame in Mode 3 is
    not refused here: the session warns of it as it runs the command.)
    """
    expected = arities.get(name)
    if expected is None or expected == given:
        return None
    plural = "" if expected == 1 else "s"
    rels = MODE3_FRAMES.get(name)
    if MODE3 in arities and rels is not None and len(rels) - 1 == expected:
        if name in _BINDING_ACTS and given == expected - 1:  # no default act: [else]
            return None
        said = (f"function {name} takes {expected} argument{plural} in Mode 3 (its predefined "
                f"frame), given {given}")
        if rels[0] != "action" or given < expected:
            return said
        objects = " ".join(f"object{i}" for i in range(1, given + 1))
        return (f"{said}: for more, define an act of its own, as the manual does for four "
                f"(define-frame {name}{given} (action {objects}), then attach-primaction "
                f"{name}{given} {name})")
    return f"function {name} takes {expected} argument{plural} (define-frame), given {given}"


def keyword_text(typ: str, value: str) -> str:
    """A keyword token's text as the grammar spells it: SNePS 2.8 reads ``PERFORM`` as ``perform``.

    (Its Lisp reader reads every unescaped word in capitals.) A ``load``/``demo`` command
    keeps its file's name as written, and its pause control is read in small letters.
    """
    if typ != "LOADFILE":
        return value.lower()
    m = _LOAD_I.fullmatch(value)
    if m is None:  # pragma: no cover - the token's pattern is _LOAD's
        return value
    end = m.end(2)
    return value[:4].lower() + value[4:end] + value[end:].lower()


def bind(bound: dict[str, int], names: Iterable[str]) -> None:
    """A quantifier's ``names`` come into scope: ``bound`` counts each name's enclosing binders."""
    for n in names:
        bound[n] = bound.get(n, 0) + 1


def unbind(bound: dict[str, int], names: Iterable[str]) -> None:
    """A quantifier's ``names`` go out of scope (its body is read): undo :func:`bind`."""
    for n in names:
        left = bound[n] - 1
        if left:
            bound[n] = left
        else:
            del bound[n]


def spelled(symbols: dict[str, str], name: str) -> str:
    """``name`` as the symbol it is in SNePS 2.8: the spelling first written for it.

    SNePS 2.8 reads a SNePSLOG symbol with the Lisp reader, which reads ``socrates`` and
    ``Socrates`` as one symbol (``SOCRATES``). ``symbols`` maps each symbol (its name in
    capitals) to the spelling it was first written with, which is how it is printed; a
    name met for the first time is added.
    """
    key = name.upper()
    first = symbols.get(key)
    if first is None:
        symbols[key] = name
        return name
    return first


def line_ends(text: str, start: int, end: int) -> bool:
    r"""Whether a line ends in ``text[start:end]``, the blanks between two tokens.

    A newline ends its line unless the line ends with a backslash (``\``, perhaps followed
    by spaces) that is not in a comment: SNePS 2.8's continuation of a command on the next
    line. Between two tokens a ``;`` can only begin a comment and a backslash only continue
    its line.
    """
    i = text.find("\n", start, end)
    while i >= 0:
        begin = max(start, text.rfind("\n", start, i) + 1)
        seg = text[begin:i]
        if ";" in seg or not seg.rstrip(" \t\r").endswith("\\"):
            return True
        i = text.find("\n", i + 1, end)
    return False


_SEP = r"(?:[ \t]|\\[ \t]*\r?\n)+"  # blanks within a line, and continued line ends
_LOAD = re.compile(rf'(load|demo){_SEP}("[^"\n]*"|\S+?)(?:{_SEP}(bv|av|[tban]))?', re.S)
_LOAD_I = re.compile(_LOAD.pattern, re.S | re.I)


def load_parts(value: str) -> tuple[str, str, bool, str | None]:
    """The parts of a ``LOADFILE`` token.

    ``load`` or ``demo``, the file (unquoted), whether it was quoted, and demo's pause
    control (``t``, ``b``, ``bv``, ``a``, ``av``, ``n``) or ``None``.
    """
    m = _LOAD.fullmatch(value)
    assert m is not None, value
    path = m.group(2)
    quoted = path.startswith('"')
    return m.group(1), path[1:-1] if quoted else path, quoted, m.group(3)


def unquote(text: str) -> str:
    r"""The body of a ``"string"`` or ``|identifier|``, with ``\c`` read as ``c``."""
    body = text[1:-1]
    return _ESCAPE.sub(_ESCAPED, body) if "\\" in body else body


def brief(text: str) -> str:
    """``text`` as quoted in a message: at most 24 characters."""
    return text if len(text) <= 24 else text[:21] + "..."


def count_value(value: str) -> int | str:
    """The whole number ``value`` denotes, a count of arguments; else why it is refused.

    The refusal is ``"whole"`` (not a whole number) or ``"digits"`` (more than
    :data:`MAX_COUNT_DIGITS` digits).
    """
    if not _WHOLE.fullmatch(value):
        return "whole"
    sign, digits = ("-", value[1:]) if value.startswith("-") else ("", value)
    digits = digits.lstrip("0") or "0"
    if len(digits) > MAX_COUNT_DIGITS:
        return "digits"
    return int(sign + digits)


def count(args: list[Term]) -> int:
    """The number of distinct members of a connective's arguments (sets flattened)."""
    out: set[Term] = set()
    for a in args:
        out.update(members(a))
    return len(out)


def andor_term(lo: int, hi: int, args: list[Term]) -> Term:
    """``andor(lo, hi){args}``, where ``andor(0, 0){P}`` is ``neg(P)``.

    For a connective P that is its dual (``~and{...}`` is ``thresh(n, n){...}``), as it
    reads back from str().
    """
    t = andor(lo, hi, args)
    if isinstance(t, Not) and isinstance(t.arg, (AndOr, Thresh)):
        return neg(t.arg)
    return t


def and_(args: list[Term]) -> Term:
    """``and{args}``."""
    n = count(args)
    return andor_term(n, n, args)


def or_(args: list[Term]) -> Term:
    """``or{args}``."""
    return andor_term(1, count(args), args)
