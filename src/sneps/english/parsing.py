"""The Earley parser of a built grammar, and the first pass that prunes it for a sentence.

lark compiles only the sentence skeleton (``english.lark``), and only when what it compiles
to, shipped as data, is stale (it is then kept in the user's cache); the rules built from a
lexicon become lark's rules directly, with the analysis its Earley parser needs computed
as lark computes it: the same rules in the same order, the same predictions, so the same
parse, in milliseconds rather than the half second lark takes to read and analyse a text of
a thousand rules.
"""

from __future__ import annotations

import copy
import re
import threading
from collections import deque
from collections.abc import Iterator, Mapping, Sequence
from functools import cache
from typing import Any, NamedTuple

from lark import Lark, Token, Tree
from lark.exceptions import GrammarError, UnexpectedInput
from lark.grammar import NonTerminal, Rule, RuleOptions, Terminal
from lark.lexer import PatternStr, TerminalDef
from lark.load_grammar import Grammar, load_grammar
from lark.parsers import earley as lark_earley
from lark.parsers.earley_forest import ForestSumVisitor, ForestToParseTree, TokenNode

from sneps.caching import load_pickled, save_pickled
from sneps.english import skeleton
from sneps.english.rules import NAME, SLOTS, BuiltGrammar, Lit, static_grammar

__all__ = ["LARKS", "Pruning", "compile_skeleton", "earley_parser", "is_number", "pruning",
           "skeleton_text"]


class _Compiled(Grammar):
    """A grammar compiled already (lark's BNF rules and terminals), for :class:`Lark`."""

    def __init__(self, compiled: tuple[Any, Any, Any]) -> None:
        self.compiled = compiled

    def compile(self, start: Any, terminals_to_keep: Any) -> Any:
        """The rules, terminals and ignored terminals, as compiled for ``start``."""
        if list(start) != _START or terminals_to_keep:  # pragma: no cover - not ours
            raise ValueError("compiled for another start symbol")
        return self.compiled


_START = ["start"]
LARKS: dict[str, Lark] = {}  # the parser of each grammar text, per process
LARKS_LIMIT = 16


class _Analysis:
    """lark's analysis of a grammar for Earley (FIRST, NULLABLE, the predictions), made here.

    Standing in for :class:`lark.parsers.grammar_analysis.GrammarAnalyzer` while a parser
    of built rules is made: it gives what was computed for those rules (the same objects),
    and lets lark analyse any other rules itself.
    """

    def __init__(self, rules: Any, first: Any, nullable: Any, predictions: Any) -> None:
        self.rules = rules
        self.FIRST = first
        self.NULLABLE = nullable
        self.predictions = predictions

    def expand_rule(self, origin: Any) -> list[Any]:
        """What lark's analyser gives: items whose ``rule`` is each rule predicted."""
        return [_Item(r) for r in self.predictions[origin]]


class _Item(NamedTuple):
    rule: Any


_ANALYSING = threading.Lock()
_PRUNINGS: dict[int, tuple[Lark, Pruning]] = {}


def pruning(parser: Lark) -> Pruning:
    """The first pass of ``parser``, made once per parser."""
    found = _PRUNINGS.get(id(parser))
    if found is None or found[0] is not parser:
        if len(_PRUNINGS) >= LARKS_LIMIT:
            del _PRUNINGS[next(iter(_PRUNINGS))]
        found = _PRUNINGS[id(parser)] = (parser, Pruning(parser))
    return found[1]


def _built(compiled: tuple[Any, Any, Any], analysis: _Analysis) -> Lark:
    """The Earley parser of compiled rules, with their analysis."""
    real = getattr(lark_earley, "GrammarAnalyzer")  # noqa: B009 - not in its __all__

    def analyser(parser_conf: Any, *args: Any, **kwargs: Any) -> Any:
        if parser_conf.rules is analysis.rules:
            return analysis
        return real(parser_conf, *args, **kwargs)

    with _ANALYSING:
        setattr(lark_earley, "GrammarAnalyzer", analyser)  # noqa: B010
        try:
            return Lark(_Compiled(compiled), parser="earley", lexer="basic", start=_START[0])
        finally:
            setattr(lark_earley, "GrammarAnalyzer", real)  # noqa: B010


class _Skeleton(NamedTuple):
    """The sentence skeleton as lark compiles it, once per process (and kept between them)."""

    terminals: list[TerminalDef]
    rules: list[Rule]    # its own rules, in the order of the text
    helpers: list[Rule]  # the rules lark makes of its EBNF (``_pre*``), put after every other
    ignore: list[str]


def skeleton_text() -> str:
    """What lark compiles of the skeleton: ``english.lark``, each slot with a placeholder."""
    return static_grammar() + "".join(f'\n{slot}: "{{nothing}}"' for slot in SLOTS) + "\n"


def compile_skeleton(text: str) -> _Skeleton:
    """The skeleton ``text`` compiled by lark, its slots' placeholders dropped."""
    grammar, _ = load_grammar(text, "<english>", [], False)  # type: ignore[no-untyped-call]
    terminals, rules, ignore = grammar.compile([*_START, "number"], set())
    slots = set(SLOTS)
    own = [r for r in rules if r.origin.name not in slots and not r.origin.name.startswith("__")]
    helpers = [r for r in rules if r.origin.name.startswith("__")]
    return _Skeleton(terminals, own, helpers, list(ignore))


@cache
def _skeleton() -> _Skeleton:
    """The skeleton compiled by lark, with its slots (``act_cmd``...) left for the built rules.

    Each slot is defined by a placeholder for lark to compile the text, and the placeholders
    are dropped; ``number`` is kept whether or not the skeleton uses it (the built rules do).
    What lark makes of the text is shipped as plain data (:mod:`sneps.english.skeleton`),
    used when it was made from this very text by this very version of lark; else it is
    compiled, once, and kept in the user's cache (:mod:`sneps.caching`).
    """
    text = skeleton_text()
    shipped = skeleton.shipped(text)
    if shipped is not None:
        return _Skeleton(*shipped)
    kept = load_pickled("english-skeleton", text)
    if isinstance(kept, _Skeleton):
        return kept
    made = compile_skeleton(text)
    save_pickled("english-skeleton", text, made)
    return made


def _compiled(g: BuiltGrammar) -> tuple[list[TerminalDef], list[Rule], list[str]]:
    """What lark's compilation of ``g.text()`` gives, made from the built rules themselves.

    The skeleton's rules (compiled once), the built rules, then the skeleton's EBNF helpers,
    which is lark's order; then, as lark does, the rules nothing uses and their words are
    dropped. Only the names of the words lark would call ``__ANON_n`` differ.
    """
    sk = _skeleton()
    terminals = list(sk.terminals)
    by_word = {str(t.pattern.value): t.name for t in terminals if t.pattern.type == "str"}
    rules = list(sk.rules)
    for name, priority, alternatives in g.definitions:
        origin = NonTerminal(name)
        options = RuleOptions(priority=priority)
        for i, alt in enumerate(alternatives):
            expansion: list[Any] = []
            for part in alt:
                if isinstance(part, Lit):
                    term = by_word.get(part)
                    if term is None:
                        term = by_word[part] = f"'{part}'"  # never a name lark gives
                        terminals.append(TerminalDef(term, PatternStr(str(part))))
                    expansion.append(Terminal(term, filter_out=True))
                elif part == NAME:  # a name of the run: its word kept in the tree
                    expansion.append(Terminal(NAME, filter_out=False))
                else:
                    expansion.append(NonTerminal(part))
            rules.append(Rule(origin, expansion, i, None, options))
    rules += sk.helpers
    if len(set(rules)) != len(rules):
        raise GrammarError("Rules defined twice")
    while True:  # lark's: drop the rules nothing uses, until none is left
        count = len(rules)
        used = {s for r in rules for s in r.expansion if not s.is_term and s != r.origin}
        used.add(NonTerminal(_START[0]))
        rules = [r for r in rules if r.origin in used]
        if len(rules) == count:
            break
    words = {s.name for r in rules for s in r.expansion if s.is_term}
    terminals = [t for t in terminals if t.name in words or t.name in sk.ignore]
    return terminals, rules, sk.ignore


def _analysis(rules: list[Rule]) -> _Analysis:
    """What lark's analyser gives the Earley parser, computed as it does, without FOLLOW.

    The predictions of a rule's origin are the rules of each part reached by first parts,
    breadth first, in the order of the rules (lark's ``expand_rule``).
    """
    by_origin: dict[Any, list[Rule]] = {}
    for r in rules:
        by_origin.setdefault(r.origin, []).append(r)
    predictions: dict[Any, list[Rule]] = {}
    for origin in by_origin:
        seen = {origin}
        todo = deque([origin])
        found: list[Rule] = []
        while todo:
            for r in by_origin[todo.popleft()]:
                found.append(r)
                if r.expansion and not r.expansion[0].is_term and r.expansion[0] not in seen:
                    seen.add(r.expansion[0])
                    todo.append(r.expansion[0])
        predictions[origin] = found
    nullable: set[Any] = set()
    changed = True
    while changed:  # lark's NULLABLE, to its fixpoint
        changed = False
        for r in rules:
            if r.origin not in nullable and all(s in nullable for s in r.expansion):
                nullable.add(r.origin)
                changed = True
    return _Analysis(rules, _First(rules, nullable), nullable, predictions)


class _First(Mapping[Any, set[Any]]):
    """lark's FIRST sets, computed when first read (lark's Earley parser keeps, never reads them).

    They are a third of the time of making a parser of a thousand rules.
    """

    def __init__(self, rules: list[Rule], nullable: set[Any]) -> None:
        self.rules = rules
        self.nullable = nullable
        self.sets: dict[Any, set[Any]] | None = None

    def _computed(self) -> dict[Any, set[Any]]:
        if self.sets is None:
            first: dict[Any, set[Any]] = {s: {s} for r in self.rules for s in r.expansion
                                          if s.is_term}
            for r in self.rules:
                first[r.origin] = set()
            changed = True
            while changed:  # lark's FIRST, to its fixpoint
                changed = False
                for r in self.rules:
                    into = first[r.origin]
                    for s in r.expansion:
                        more = first[s] - into
                        if more:
                            into |= more
                            changed = True
                        if s not in self.nullable:
                            break
            self.sets = first
        return self.sets

    def __getitem__(self, symbol: Any) -> set[Any]:
        return self._computed()[symbol]

    def __iter__(self) -> Iterator[Any]:
        return iter(self._computed())

    def __len__(self) -> int:
        return len(self._computed())


def earley_parser(g: BuiltGrammar) -> Lark:
    """The Earley parser of a built grammar: one per grammar text and process.

    Built from the rules themselves, not from the text: lark reads and compiles only the
    skeleton, once, so a new lexicon or map costs milliseconds, not the half second lark
    takes to read and analyse a grammar of a thousand rules.
    """
    text = g.text()
    found = LARKS.get(text)
    if found is not None:
        return found
    compiled = _compiled(g)
    made = _built(compiled, _analysis(compiled[1]))
    if len(LARKS) >= LARKS_LIMIT:
        del LARKS[next(iter(LARKS))]
    LARKS[text] = made
    return made


class _Words:
    """The tokens of a sentence of known words, for lark's Earley parser (``lex``)."""

    def __init__(self, tokens: list[Token]) -> None:
        self.tokens = tokens

    def lex(self, expects: Any) -> Iterator[Token]:
        """The tokens, one a word, as lark's basic lexer makes them."""
        return iter(self.tokens)


class _Pruned(dict[Any, list[Any]]):
    """lark's predictions, each list without the rules a sentence cannot use."""

    def __init__(self, full: Mapping[Any, list[int]], rules: Sequence[Any],
                 alive: bytearray) -> None:
        super().__init__()
        self.full = full
        self.rules = rules
        self.alive = alive

    def __missing__(self, origin: Any) -> list[Any]:
        rules, alive = self.rules, self.alive
        kept = [rules[i] for i in self.full[origin] if alive[i]]
        self[origin] = kept
        return kept


class Pruning:
    """A cheap first pass before the Earley parse: the rules a sentence can use.

    A rule with a word the sentence does not have, or a part that derives nothing from its
    words, can take no part in a parse of it. The Earley parser predicts only the others
    (a tenth of the grammar's thousand rules or fewer), so it does the same work for those
    and none for the rest: the same parse, the same tree. A sentence that does not parse so
    is parsed again with every rule, for lark to say where it goes wrong as it always did.

    Rules are numbered, and everything is looked up by number or by name, not by lark's
    objects (whose hashes are computed in Python).
    """

    def __init__(self, parser: Lark) -> None:
        self.frontend = parser.parser
        self.earley = self.frontend.parser
        self.types = {str(t.pattern.value): t.name for t in parser.terminals
                      if t.pattern.type == "str"}
        self.rules: list[Any] = list(parser.rules)
        number = {id(r): i for i, r in enumerate(self.rules)}
        self.predictions: dict[Any, list[int]] = {
            origin: [number[id(r)] for r in predicted]
            for origin, predicted in self.earley.predictions.items()}
        self.origins: list[str] = [r.origin.name for r in self.rules]
        self.terms: list[frozenset[str]] = []
        self.need: list[int] = []
        self.by_term: dict[str, list[int]] = {}
        self.users: dict[str, list[int]] = {}
        self.empty: list[int] = []
        # the word each rule begins with (None: it begins with a part, or is empty)
        self.heads: list[str | None] = [
            r.expansion[0].name if r.expansion and r.expansion[0].is_term else None
            for r in self.rules]
        for i, r in enumerate(self.rules):
            terms = frozenset(x.name for x in r.expansion if x.is_term)
            parts = {x.name for x in r.expansion if not x.is_term}
            self.terms.append(terms)
            self.need.append(len(parts))
            for t in terms:
                self.by_term.setdefault(t, []).append(i)
            for n in parts:
                self.users.setdefault(n, []).append(i)
            if not r.expansion:
                self.empty.append(i)

    def alive(self, types: frozenset[str], dead: frozenset[int] = frozenset()) -> bytearray:
        """The rules all of whose words are among ``types`` and whose parts derive some.

        ``dead``: rules that are not to be used at all (a role the run has no name for).
        """
        alive = bytearray(len(self.rules))
        derived: set[str] = set()
        todo: list[str] = []
        left: dict[int, int] = {}
        terms, need, origins = self.terms, self.need, self.origins

        def done(r: int) -> None:
            alive[r] = 1
            if origins[r] not in derived:
                derived.add(origins[r])
                todo.append(origins[r])

        for r in self.empty:
            if r not in dead:
                done(r)
        for t in types:
            for r in self.by_term.get(t, ()):
                if need[r] == 0 and terms[r] <= types and r not in dead:
                    done(r)
        while todo:
            for r in self.users.get(todo.pop(), ()):
                count = left.get(r)
                if count is None:
                    count = need[r] if terms[r] <= types and r not in dead else -1
                if count < 0:
                    left[r] = count
                    continue
                left[r] = count = count - 1
                if count == 0:
                    done(r)
        return alive

    def tokens(self, words: Sequence[str], types: Mapping[str, str],
               numbers: bool = True) -> list[Token] | None:
        """The tokens of ``words``; None for a word neither of ``types`` nor a number.

        A word that is both is a number with ``numbers`` (the first pass), else the word, as
        lark's lexer makes it (a literal its ``NUMBER`` matches is the literal).
        """
        tokens: list[Token] = []
        pos = 0
        for w in words:
            kind = types.get(w)
            if is_number(w) and (numbers or kind is None):
                kind = _NUMBER
            if kind is None:
                return None
            end = pos + len(w)
            tokens.append(Token(kind, w, pos, 1, pos + 1, 1, end + 1, end))
            pos = end + 1
        return tokens

    def parse(self, tokens: list[Token], alive: bytearray) -> Tree[Token]:
        """The tree of ``tokens`` with the rules ``alive``; lark's error where there is none."""
        pruned = copy.copy(self.earley)
        pruned.predictions = _Pruned(self.predictions, self.rules, alive)
        pruned.Tree = None  # the forest: its tree is made here
        forest = pruned.parse(_Words(tokens), _START[0])
        tree: Tree[Token]
        try:
            tree = _Forest(self.earley.callbacks).tree(forest)
        except _Cycle:  # lark's way with a cycle (none is known in these grammars)
            lark_tree = ForestToParseTree(  # type: ignore[no-untyped-call]
                self.earley.Tree, self.earley.callbacks,
                ForestSumVisitor(), True, False)  # type: ignore[no-untyped-call]
            tree = lark_tree.transform(forest)  # type: ignore[no-untyped-call]
        return tree

    def first(self, tokens: list[Token], dead: frozenset[int]) -> Tree[Token] | None:
        """The tree of ``tokens`` with the rules they can use, or None."""
        try:
            return self.parse(tokens, self.alive(frozenset(t.type for t in tokens), dead))
        except UnexpectedInput:
            return None

    def whole(self, tokens: list[Token], dead: frozenset[int]) -> Tree[Token]:
        """The tree of ``tokens`` with every rule but ``dead``; lark's error where there is none.

        Left out too, as they change nothing, are the rules that begin with a word the
        sentence does not have: predicted, they would wait for it in vain, and predict
        nothing. (A rule with such a word further on may take part up to it: it stays.)
        """
        types = {t.type for t in tokens}
        alive = bytearray(h is None or h in types for h in self.heads)
        for r in dead:
            alive[r] = 0
        return self.parse(tokens, alive)


class _Cycle(Exception):
    """A forest with a cycle: left to lark."""


class _Forest:
    """The tree lark makes of a parse forest (``ambiguity="resolve"``), made more directly.

    Of each node's derivations lark takes the first by (empty, -priority, the rule's order),
    a derivation's priority being its rule's (not for a part of a rule) and its children's,
    a node's the best of its derivations'; then it builds the tree of the one taken with the
    rules' callbacks. So does this, without lark's two walks of every node of the forest:
    priorities are computed only where a node has more than one derivation to choose from.
    A forest with a cycle is left to lark (:class:`_Cycle`).
    """

    def __init__(self, callbacks: Mapping[Any, Any]) -> None:
        self.callbacks = callbacks
        self.priorities: dict[int, float] = {}
        self.on_the_way: set[int] = set()

    def tree(self, node: Any) -> Any:
        """The tree of a symbol node (a rule complete), or a token's."""
        if isinstance(node, TokenNode):
            return node.token
        packed = self._taken(node)
        return self.callbacks[packed.rule](self._children(packed))

    def _children(self, packed: Any) -> list[Any]:
        out: list[Any] = []
        left, right = packed.left, packed.right
        while left is not None and left.is_intermediate:  # the parts before, right to left
            if right is not None:
                out.append(right)
            inner = self._taken(left)
            left, right = inner.left, inner.right
        if right is not None:
            out.append(right)
        if left is not None:
            out.append(left)
        out.reverse()
        return [self.tree(n) for n in out]

    def _taken(self, node: Any) -> Any:
        if node.paths:  # pragma: no cover - lark's Leo items, which it no longer makes
            raise _Cycle
        kids = node._children
        if len(kids) == 1:
            return next(iter(kids))
        return min(kids, key=lambda p: (p.is_empty, -self._packed(p), p.rule.order))

    def _priority(self, node: Any) -> float:
        if node is None or isinstance(node, TokenNode):
            return 0 if node is None else node.priority
        found = self.priorities.get(id(node))
        if found is not None:
            return found
        if id(node) in self.on_the_way:
            raise _Cycle
        self.on_the_way.add(id(node))
        best = max(self._packed(p) for p in node._children)
        self.on_the_way.discard(id(node))
        self.priorities[id(node)] = best
        return best

    def _packed(self, p: Any) -> float:
        own = p.rule.options.priority if not p.parent.is_intermediate else 0
        return (own or 0) + self._priority(p.right) + self._priority(p.left)


_NUMBER = "NUMBER"  # the skeleton's terminal of a number ("10", "10.5")
_NUMERAL = re.compile(r"[0-9]+(?:\.[0-9]+)?")


def is_number(word: str) -> bool:
    """Tell whether ``word`` is a number said in digits ("10", "2.5")."""
    return _NUMERAL.fullmatch(word) is not None
