"""The SNePSLOG parser: commands, terms, scoping, errors, speed, and str/parse round trips."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from sneps.errors import SnepsError, SnepslogSyntaxError
from sneps.snepslog import Command, parse, parse_term
from sneps.snepslog.parser import free_query_variables
from sneps.terms import (
    All,
    AndOr,
    App,
    Constant,
    Entail,
    NExists,
    Not,
    Term,
    TermSet,
    Thresh,
    Variable,
    andor,
    app,
    conj,
    disj,
    entail,
    forall,
    members,
    neg,
    nexists,
    num,
    string,
    sym,
    thresh,
    tset,
    var,
)

from conftest import Runner

P, Q, R, S = sym("P"), sym("Q"), sym("R"), sym("S")


def one(text: str) -> Command:
    (command,) = parse(text)
    return command


def error_of(text: str, file: str | None = "t.snepslog") -> SnepslogSyntaxError:
    with pytest.raises(SnepslogSyntaxError) as info:
        parse(text, file=file)
    return info.value


def first_line(text: str) -> str:
    line: str = error_of(text).format().splitlines()[0]
    return line


# --------------------------------------------------------------------------- commands


def test_a_wff_ending_in_a_period_is_asserted() -> None:
    c = one("Man(socrates).")
    assert c == Command("assert", app("Man", sym("socrates")), 1, 1, "Man(socrates).")


@pytest.mark.parametrize(
    ("text", "kind"),
    [("P(a).", "assert"), ("P(a)!", "assert-forward"), ("P(a)?", "ask"), ("P(a)??", "ask-noinfer")],
)
def test_the_terminator_decides_what_is_done_with_a_wff(text: str, kind: str) -> None:
    c = one(text)
    assert c.kind == kind
    assert c.term is app("P", sym("a"))


def test_perform_takes_an_act_and_an_optional_period() -> None:
    a, b = parse("perform Goto(Z4). perform Search")
    assert (a.kind, a.term, a.text) == ("perform", app("Goto", sym("Z4")), "perform Goto(Z4).")
    assert (b.kind, b.term, b.text) == ("perform", sym("Search"), "perform Search")


@pytest.mark.parametrize(
    ("text", "kind", "name"),
    [
        ("clearkb", "clearkb", None),
        ("clearkb.", "clearkb", None),
        ("clear-infer", "clear-infer", None),
        ("set-mode-1", "set-mode", "set-mode-1"),
        ("set-mode-2.", "set-mode", "set-mode-2"),
        ("set-mode-3", "set-mode", "set-mode-3"),
        ("list-asserted-wffs.", "list-asserted-wffs", None),
        ("list-wffs", "list-wffs", None),
    ],
)
def test_keyword_commands_may_be_followed_by_a_period(
    text: str, kind: str, name: str | None
) -> None:
    c = one(text)
    assert (c.kind, c.term, c.name, c.text) == (kind, None, name, text)


def test_several_commands_may_stand_on_one_line_and_one_may_span_lines() -> None:
    text = "clearkb P(a). Q(b)?\n  all(x)(Man(x)\n     => Mortal(x)).  ; a rule\nMortal(?y)?"
    cs = parse(text)
    assert [c.kind for c in cs] == ["clearkb", "assert", "ask", "assert", "ask"]
    assert [(c.line, c.column) for c in cs] == [(1, 1), (1, 9), (1, 15), (2, 3), (4, 1)]
    assert cs[3].text == "all(x)(Man(x)\n     => Mortal(x))."
    assert cs[4].text == "Mortal(?y)?"


def test_the_text_of_a_command_is_exactly_as_written() -> None:
    cs = parse("  mortal( socrates )?   perform say(\"a;b\")  ; not part of it\n")
    assert [c.text for c in cs] == ["mortal( socrates )?", 'perform say("a;b")']


def test_comments_run_to_the_end_of_the_line_but_not_inside_strings() -> None:
    cs = parse('; a comment\nsay("x; y"). ; another\n;; P(b).\n')
    assert [c.term for c in cs] == [app("say", string("x; y"))]


def test_an_empty_text_has_no_commands() -> None:
    assert parse("") == []
    assert parse("  ; only a comment\n\n") == []


def test_keywords_are_whole_words() -> None:
    assert one("andy(orange, allx, performer).").term is app(
        "andy", sym("orange"), sym("allx"), sym("performer")
    )
    assert one("clearkbs.").term is sym("clearkbs")


# --------------------------------------------------------------------------- define-frame


def test_define_frame_records_the_arity_in_the_dictionary_given() -> None:
    arities: dict[str, int] = {}
    (c,) = parse("define-frame Holds (nil prop time)", arities=arities)
    assert (c.kind, c.name, c.slots, c.term) == (
        "define-frame",
        "Holds",
        ("nil", "prop", "time"),
        None,
    )
    assert arities == {"Holds": 2}


def test_an_application_after_define_frame_must_have_that_many_arguments() -> None:
    text = "define-frame Holds (nil prop time).\nHolds(p).\n"
    assert first_line(text) == (
        "t.snepslog:2:1: error: function Holds takes 2 arguments (define-frame), given 1"
    )
    assert parse("Holds(p).") != []  # not declared in this call


def test_arities_carry_over_to_later_calls_given_the_same_dictionary() -> None:
    arities: dict[str, int] = {}
    parse("define-frame Goto (action place).", arities=arities)
    assert parse("Goto(Z1).", arities=arities)[0].term is app("Goto", sym("Z1"))
    with pytest.raises(SnepslogSyntaxError, match="function Goto takes 1 argument "):
        parse("Goto(Z1, Z2).", arities=arities)


def test_a_text_that_fails_to_parse_does_not_change_the_arities() -> None:
    arities = {"Old": 1}
    with pytest.raises(SnepslogSyntaxError):
        parse("define-frame New (a b c). P(", arities=arities)
    assert arities == {"Old": 1}


def test_define_frame_needs_a_slot() -> None:
    assert "needs at least one slot" in error_of("define-frame P ()").message


# --------------------------------------------------------------------------- atoms


def test_identifiers_may_hold_dashes_underscores_digits_and_start_with_a_star() -> None:
    for name in ["p-higher", "Recharge-battery", "p-do-all", "Goto", "Z4", "*NOW", "a_b", "nil"]:
        assert parse_term(name) is sym(name)


def test_a_quoted_identifier_may_hold_any_text() -> None:
    assert parse_term(r"|a b\|c\\d|") is sym("a b|c\\d")
    assert parse_term("|and|(x, y)") is app("and", sym("x"), sym("y"))


def test_numbers_are_integers_decimals_or_negative() -> None:
    assert parse_term("42") is num(42)
    assert parse_term("-3.5") is num(-3.5)
    assert parse_term("2.0") is num(2)
    assert parse_term("1e-05") is num(1e-05)


def test_strings_read_their_escapes() -> None:
    assert parse_term(r'"say \"hi\" \\ now"') is string('say "hi" \\ now')


def test_a_question_mark_name_is_a_query_variable() -> None:
    assert parse_term("Mortal(?x)") is app("Mortal", var("?x"))


def test_a_functional_term_takes_any_wffs_and_sets_as_arguments() -> None:
    t = parse_term("believe(P => Q, {a, b}, ~R, and{P, Q})")
    assert t is app("believe", entail([P], [Q]), tset([sym("a"), sym("b")]), neg(R), conj([P, Q]))


def test_a_set_of_one_member_is_that_member() -> None:
    assert parse_term("{a}") is sym("a")
    assert parse_term("Person({Stu})") is app("Person", sym("Stu"))


def test_a_set_is_unordered_and_without_duplicates() -> None:
    assert parse_term("{b, a, b}") is parse_term("{a, b}")
    assert isinstance(parse_term("{a, b}"), TermSet)


def test_the_empty_set_is_allowed_only_where_terms_are_expected() -> None:
    assert parse_term("f({})") is app("f", tset([]))
    assert first_line("{}.") == "t.snepslog:1:2: error: empty set {} where a wff is expected"
    assert first_line("and{}.") == "t.snepslog:1:5: error: and{} needs at least one argument"


def test_a_function_applied_to_nothing_is_a_term_of_its_own() -> None:
    # Changed for issue 15: SNePS 2.8 accepts zero-argument predicates and functions.
    (c,) = parse("f().")
    assert c.term is not None and str(c.term) == "f()" and c.term is not sym("f")


# --------------------------------------------------------------------------- logic


def test_infix_connectives_bind_not_then_and_then_or_then_entailment_then_iff() -> None:
    t = parse_term("~P and Q or R => S <=> T")
    inner = entail([disj([conj([neg(P), Q]), R])], [S])
    assert t is thresh(1, 1, [inner, sym("T")])


def test_parentheses_group() -> None:
    assert parse_term("~(P and Q)") is neg(conj([P, Q]))
    assert parse_term("(P or Q) and R") is conj([disj([P, Q]), R])


def test_a_chain_of_and_is_one_conjunction() -> None:
    assert parse_term("P and Q and R") is conj([P, Q, R])
    assert parse_term("P or Q or R") is disj([P, Q, R])


def test_entailments_associate_to_the_right() -> None:
    assert parse_term("P => Q => R") is entail([P], [entail([Q], [R])])


def test_the_kinds_of_entailment() -> None:
    assert parse_term("P => Q") is entail([P], [Q], "or")
    assert parse_term("{P, Q} => R") is entail([P, Q], [R], "or")
    assert parse_term("{P, Q} v=> {R, S}") is entail([P, Q], [R, S], "or")
    assert parse_term("{P, Q} &=> R") is entail([P, Q], [R], "and")
    t = parse_term("{P, Q, R} 2=> S")
    assert t is entail([P, Q, R], [S], "num", 2)
    assert isinstance(t, Entail) and (t.kind, t.threshold) == ("num", 2)


def test_v_is_an_identifier_unless_it_is_glued_to_the_arrow() -> None:
    assert parse_term("{v, w} v=> x") is entail([sym("v"), sym("w")], [sym("x")])
    assert parse_term("v => x") is entail([sym("v")], [sym("x")])


def test_a_numerical_entailment_with_too_high_a_number_is_an_error() -> None:
    assert first_line("{P, Q} 3=> R.") == (
        "t.snepslog:1:8: error: 3=> needs between 1 and 2 antecedents"
    )


def test_iff_of_two_wffs_is_a_threshold() -> None:
    assert parse_term("P <=> Q") is thresh(1, 1, [P, Q])


def test_iff_with_a_set_is_two_and_entailments() -> None:
    both = conj([entail([P, Q], [R], "and"), entail([R], [P, Q], "and")])
    assert parse_term("{P, Q} <=> R") is both


@pytest.mark.parametrize(
    ("text", "term"),
    [
        ("and{P, Q, R}", andor(3, 3, [P, Q, R])),
        ("or{P, Q, R}", andor(1, 3, [P, Q, R])),
        ("nand{P, Q, R}", andor(0, 2, [P, Q, R])),
        ("nor{P, Q}", andor(0, 0, [P, Q])),
        ("xor{P, Q}", andor(1, 1, [P, Q])),
        ("iff{P, Q, R}", thresh(1, 2, [P, Q, R])),
        ("andor(1, 2){P, Q, R}", andor(1, 2, [P, Q, R])),
        ("thresh(1){P, Q, R}", thresh(1, 2, [P, Q, R])),
        ("thresh(0, 1){P, Q, R}", thresh(0, 1, [P, Q, R])),
    ],
)
def test_the_connectives_with_braces(text: str, term: Term) -> None:
    assert parse_term(text) is term


def test_a_connective_with_impossible_numbers_is_an_error_at_the_connective() -> None:
    assert first_line("P(a). andor(3, 1){P, Q}.") == (
        "t.snepslog:1:7: error: andor(3, 1) needs 0 <= 3 <= 1 <= 2 arguments"
    )
    assert "whole numbers" in error_of("andor(1.5, 2){P, Q}.").message


# --------------------------------------------------------------------------- quantifiers


def test_the_variables_of_all_are_variables_in_its_body_only() -> None:
    t = parse_term("all(x)(Man(x) => Mortal(x)) and Man(x)")
    x = var("x")
    assert t is conj(
        [forall([x], entail([app("Man", x)], [app("Mortal", x)])), app("Man", sym("x"))]
    )


def test_all_takes_several_variables() -> None:
    x, y = var("x"), var("y")
    assert parse_term("all(x, y)(Loves(x, y))") is forall([x, y], app("Loves", x, y))


def test_a_nested_quantifier_shadows_and_then_releases_a_name() -> None:
    t = parse_term("all(x)(and{P(x), all(x)(Q(x)), R(x)})")
    x = var("x")
    assert t is forall([x], conj([app("P", x), forall([x], app("Q", x)), app("R", x)]))


def test_a_quoted_identifier_stays_a_constant_inside_all() -> None:
    x = var("x")
    assert parse_term("all(x)(P(x, |x|))") is forall([x], app("P", x, sym("x")))


def test_a_variable_listed_twice_is_an_error() -> None:
    assert first_line("all(x, x)(P(x)).") == "t.snepslog:1:8: error: variable x is listed twice"


def test_nexists_with_numbers_blanks_and_braces() -> None:
    x, y = var("x"), var("y")
    t = parse_term("nexists(_, 1, 3)(x, y)({A(x), B(y)}: {C(x, y)})")
    assert t is nexists(None, 1, 3, [x, y], [app("A", x), app("B", y)], [app("C", x, y)])
    assert isinstance(t, NExists)


def test_nexists_may_drop_the_braces_of_a_single_restriction_or_consequent() -> None:
    x = var("x")
    assert parse_term("nexists(1, _, _)(x)(A(x): C(x))") is parse_term(
        "nexists(1, _, _)(x)({A(x)}: {C(x)})"
    )
    assert parse_term("nexists(1, _, _)(x)(A(x): C(x))") is nexists(
        1, None, None, [x], [app("A", x)], [app("C", x)]
    )


def test_nexists_with_contradictory_numbers_is_an_error() -> None:
    assert first_line("nexists(2, 1, _)(x)(A(x): C(x)).") == (
        "t.snepslog:1:1: error: nexists(2, 1, ...) needs 2 <= 1"
    )


# --------------------------------------------------------------------------- errors


@pytest.mark.parametrize(
    ("text", "line"),
    [
        (
            "P(a) Q(b).",
            "t.snepslog:1:6: error: unexpected 'Q': expected one of: ., !, ?, ?? after the wff",
        ),
        (
            "P(a)).",
            "t.snepslog:1:5: error: unexpected ')': expected one of: ., !, ?, ?? after the wff",
        ),
        (
            "P(a).\nQ(b)",
            "t.snepslog:2:5: error: missing terminator (., !, ? or ??) at end of input",
        ),
        ('say("abc).', "t.snepslog:1:5: error: unterminated string"),
        ("|abc.", "t.snepslog:1:1: error: unterminated |quoted| identifier"),
        ("P(a b).", "t.snepslog:1:5: error: unexpected 'b': expected ',' or ')'"),
        ("{a b}.", "t.snepslog:1:4: error: unexpected 'b': expected ',' or '}'"),
        ("P(a", "t.snepslog:1:4: error: unexpected end of input: expected ',' or ')'"),
        ("P(,).", "t.snepslog:1:3: error: unexpected ',': expected a wff"),
        (".", "t.snepslog:1:1: error: unexpected '.': expected a wff or a command"),
        ("P(a) =>.", "t.snepslog:1:8: error: unexpected '.': expected a wff"),
        ("all(x) P(x).", "t.snepslog:1:8: error: unexpected 'P': expected '('"),
        ("nexists(1,2,3)(x)(A(x) C(x)).", "t.snepslog:1:24: error: unexpected 'C': expected ':'"),
        ("andor(a, 1){P}.", "t.snepslog:1:7: error: unexpected 'a': expected a number"),
        ("P(a) & Q.", "t.snepslog:1:6: error: unexpected character '&'"),
        (
            "P(a) andy.",
            "t.snepslog:1:6: error: unexpected 'andy': expected one of: ., !, ?, ?? after the wff",
        ),
        ("perform a !", "t.snepslog:1:11: error: unexpected '!': expected '.' or the next command"),
        (
            "define-frame P (a b",
            "t.snepslog:1:20: error: unexpected end of input: expected an identifier or ')'",
        ),
        ("all(1)(P).", "t.snepslog:1:5: error: unexpected '1': expected an identifier"),
    ],
)
def test_malformed_text_gets_a_human_message_at_the_first_problem(text: str, line: str) -> None:
    assert first_line(text) == line


def test_the_lisp_escape_is_refused_where_it_stands() -> None:
    err = error_of('P(a).\nperform ^^(format t "hi")')
    assert err.format().splitlines() == [
        "t.snepslog:2:9: error: a Lisp escape (^^, ^ or %) may only begin a command: "
        "primitive acts are attached from Python",
        '    perform ^^(format t "hi")',
        "            ^",
    ]


def test_an_error_carries_its_file_line_column_and_source_line() -> None:
    err = error_of("ok(a).\n  bad(a b).\n")
    assert isinstance(err, SnepsError)
    assert (err.file, err.line, err.column, err.source_line) == ("t.snepslog", 2, 9, "  bad(a b).")
    assert err.format().splitlines()[1:] == ["      bad(a b).", "            ^"]


def test_without_a_file_name_the_error_says_input() -> None:
    assert error_of("P(", file=None).format().startswith("<input>:1:3: error: ")


def test_the_first_problem_is_reported_even_when_a_later_one_is_a_syntax_error() -> None:
    assert first_line("andor(3, 1){P, Q}.\nP(.") == (
        "t.snepslog:1:1: error: andor(3, 1) needs 0 <= 3 <= 1 <= 2 arguments"
    )


def test_parse_term_refuses_a_terminator_and_trailing_text() -> None:
    with pytest.raises(SnepslogSyntaxError):
        parse_term("P(a).")
    with pytest.raises(SnepslogSyntaxError):
        parse_term("P(a) Q")
    with pytest.raises(SnepslogSyntaxError):
        parse_term("")


def test_threads_may_parse_at_the_same_time() -> None:
    from concurrent.futures import ThreadPoolExecutor

    def work(i: int) -> list[Term | None]:
        return [c.term for c in parse(f"all(x)(P{i}(x) => Q(x)). R{i}(a)?")]

    with ThreadPoolExecutor(max_workers=8) as pool:
        results = list(pool.map(work, range(64)))
    x = var("x")
    for i, terms in enumerate(results):
        assert terms == [
            forall([x], entail([app(f"P{i}", x)], [app("Q", x)])),
            app(f"R{i}", sym("a")),
        ]


# --------------------------------------------------------------------------- speed


def test_ten_thousand_facts_parse_into_ten_thousand_commands_in_order() -> None:
    # How fast is measured by `python -m bench inference` (goal: well under 2 s), not here.
    text = "\n".join(f"P{i}(a{i})." for i in range(10_000))
    commands = parse(text)
    assert len(commands) == 10_000
    assert commands[0].term is app("P0", sym("a0"))
    assert commands[-1].term is app("P9999", sym("a9999"))


# --------------------------------------------------------------------------- round trips

_KEYWORDS = {
    "and", "or", "nand", "nor", "xor", "iff", "andor", "thresh", "all", "nexists", "perform",
    "clearkb", "clear-infer", "set-mode-1", "set-mode-2", "set-mode-3", "list-asserted-wffs",
    "list-wffs", "define-frame",
    # issue 15: SNePS 2.8's other command keywords
    "expert", "normal", "unlabeled", "copyright", "resetnet", "trace", "untrace",
    "describe-terms", "list-terms", "beliefs-about", "undefine-frame", "ask", "askifnot",
    "askwh", "askwhnot", "activate", "demo", "attach-primaction",
}
_VARS = ["x", "y", "z", "u", "w2"]
_EMPTY = tset([])

constants = st.one_of(
    st.from_regex(r"[A-Z*][A-Za-z0-9_*-]{0,5}", fullmatch=True),
    st.from_regex(r"[a-z][a-z0-9-]{0,5}", fullmatch=True).filter(
        lambda n: n not in _KEYWORDS and n not in _VARS
    ),
).map(sym)
numbers = st.one_of(
    st.integers(-(10**9), 10**9), st.floats(allow_nan=False, allow_infinity=False)
).map(num)
strings = st.text(max_size=8).map(string)
query_vars = st.from_regex(r"\?[a-z][a-z0-9]{0,3}", fullmatch=True).map(var)
functors = st.one_of(
    st.from_regex(r"[A-Za-z][A-Za-z0-9_-]{0,5}", fullmatch=True),
    st.text(min_size=1, max_size=6),
    st.sampled_from(sorted(_KEYWORDS)),
).filter(lambda f: f != "list-wffs")


def _n(args: list[Term]) -> int:
    out: set[Term] = set()
    for a in args:
        out.update(members(a))
    return len(out)


@st.composite
def wffs(draw: st.DrawFn, depth: int = 3, scope: frozenset[str] = frozenset()) -> Term:
    """A term that may stand where a wff stands (never the empty set).

    The names in ``scope`` are bound by an enclosing quantifier.
    """
    leaves = [constants, numbers, strings, query_vars]
    if scope:
        leaves.append(st.sampled_from(sorted(scope)).map(var))
    if depth <= 0:
        return draw(st.one_of(leaves))
    sub = wffs(depth - 1, scope)
    some = st.lists(sub, min_size=1, max_size=3)
    arg = st.one_of(
        sub, st.just(_EMPTY), st.lists(st.one_of(sub, st.just(_EMPTY)), max_size=3).map(tset)
    )
    kind = draw(st.integers(0, 11))
    if kind == 0:
        return draw(st.one_of(leaves))
    if kind == 1:
        return app(draw(functors), *draw(st.lists(arg, min_size=1, max_size=3)))
    if kind == 2:
        # A set standing as a wff: its members are no sets, since the connectives flatten
        # the sets among their arguments again each time they are rebuilt (terms.neg).
        plain = sub.filter(lambda t: not isinstance(t, TermSet))
        return tset(draw(st.lists(plain, min_size=1, max_size=3)))
    if kind == 3:
        return neg(draw(sub))
    if kind in (4, 5):
        args = draw(some)
        n = _n(args)
        lo = draw(st.integers(0, n))
        hi = draw(st.integers(lo, n))
        t = andor(lo, hi, args) if kind == 4 else thresh(lo, hi, args)
        if isinstance(t, Not) and isinstance(t.arg, (AndOr, Thresh)):
            # terms.andor(0, 0, [C]) gives Not(C) for a connective C where neg(C) gives
            # C's dual; str() cannot tell them apart, and the parser reads the dual.
            return neg(t.arg)
        return t
    if kind == 6:
        # terms.conj/disj flatten their arguments twice (a set inside a set member is
        # lost), so build and{}/or{} with andor, which flattens once as the parser does.
        args = draw(some)
        n = _n(args)
        return andor(n, n, args) if draw(st.booleans()) else andor(1, n, args)
    if kind == 7:
        ants, cqs = draw(some), draw(some)
        how = draw(st.sampled_from(["or", "and", "num"]))
        threshold = draw(st.integers(1, _n(ants))) if how == "num" else None
        return entail(ants, cqs, how, threshold)
    if kind in (8, 9):
        names = draw(st.lists(st.sampled_from(_VARS), min_size=1, max_size=2, unique=True))
        inner = wffs(depth - 1, scope | frozenset(names))
        if kind == 8:
            return forall([var(n) for n in names], draw(inner))
        least = draw(st.none() | st.integers(0, 3))
        most = draw(st.none() | st.integers(least or 0, 4))
        total = draw(st.none() | st.integers(max(least or 0, most or 0), 5))  # i <= j <= k
        ants = draw(st.lists(inner, min_size=1, max_size=2))
        cqs = draw(st.lists(inner, min_size=1, max_size=2))
        return nexists(least, most, total, [var(n) for n in names], ants, cqs)
    if kind == 10:
        return draw(st.sampled_from([P, Q, R, S]))
    return app(draw(functors), draw(sub))


# Slow: 400 random terms, each printed and parsed back.
@pytest.mark.slow
@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(wffs())
def test_every_printed_term_parses_back_to_itself(t: Term) -> None:
    assert parse_term(str(t)) is t


# Slow: 200 random scripts of up to 4 terms, printed and parsed back.
@pytest.mark.slow
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(wffs(depth=2), min_size=1, max_size=4))
def test_printed_wffs_parse_back_as_commands(ts: list[Term]) -> None:
    # (a bare variable asked about is a command; asserted, it is an error: see below)
    # (nor may a told wff hold a query variable ?x: see test_snepslog_limits)
    assume(not any((isinstance(t, Variable) or free_query_variables(t)) and i % 4 < 2
                   for i, t in enumerate(ts)))
    enders = [".", "!", "?", "??"]
    text = "\n".join(f"{t}{enders[i % 4]}" for i, t in enumerate(ts))
    commands = parse(text)
    assert [c.term for c in commands] == ts
    assert [c.text for c in commands] == [f"{t}{enders[i % 4]}" for i, t in enumerate(ts)]


def test_nor_of_one_connective_is_its_dual() -> None:
    assert parse_term("nor{and{P, Q}}") is neg(conj([P, Q]))
    assert parse_term("nor{and{P, Q}}") is parse_term(
        "nand{P, Q}"
    )  # a thresh that is an andor is it


def test_the_kinds_of_term_all_round_trip() -> None:
    x = var("x")
    samples: list[Term] = [
        sym("a"), num(-2.5), string('q"\\'), var("?q"), app("f", tset([]), tset([P, Q])),
        neg(P), conj([P, Q]), thresh(1, 1, [P, Q, R]), entail([P, Q], [R], "num", 1),
        forall([x], app("P", x)), nexists(None, None, None, [x], [app("A", x)], [app("C", x)]),
    ]
    kinds = (
        Constant,
        Constant,
        Constant,
        Variable,
        type(samples[4]),
        Not,
        AndOr,
        Thresh,
        Entail,
        All,
        NExists,
    )
    for t, k in zip(samples, kinds, strict=True):
        assert isinstance(t, k)
        assert parse_term(str(t)) is t


def test_a_bare_variable_cannot_be_asserted() -> None:
    assert (
        first_line("P(a).\n?x.")
        == "t.snepslog:2:1: error: ?x is a variable, not a proposition: it cannot be asserted"
    )


def test_identifiers_may_have_letters_of_any_alphabet(kb: Runner) -> None:
    kb("Stadt(München). Stadt(Zürich). Café(Zoë_2).")
    assert kb.ask("Stadt(?straße)?") == ["Stadt(München)", "Stadt(Zürich)"]
    assert kb.ask("Café(?x)?") == ["Café(Zoë_2)"]


# ---------------------------------------------------------------- issue 15 (parser2)


def _kinds(text: str) -> list[tuple[str, str | None, str | None, str | None, tuple[str, ...]]]:
    return [(c.kind, None if c.term is None else str(c.term), c.name, c.arg, c.slots)
            for c in parse(text, "t.snlog")]


def test_a_backslash_ending_a_line_continues_the_command_on_the_next() -> None:
    assert _kinds("trace inference \\\n  acting\nP(a).") == [
        ("trace", None, None, None, ("inference", "acting")), ("assert", "P(a)", None, None, ())]
    # a letter before a continued line end is not SNeBR's answer alone on its line
    assert _kinds("a \\\n(b).") == [("assert", "a(b)", None, None, ())]
    assert _kinds("load \\\n  f.snlog\nP.")[0] == ("load", None, None, "f.snlog", ())
    with pytest.raises(SnepslogSyntaxError) as exc:  # a backslash elsewhere is still refused
        parse("P(a) \\ Q.", "t.snlog")
    assert (exc.value.line, exc.value.column) == (1, 6)
    # a backslash in a comment is the comment's: its line ends
    assert _kinds("trace inference ; a note \\\nP(a).") == [
        ("trace", None, None, None, ("inference",)), ("assert", "P(a)", None, None, ())]


def test_a_wff_name_with_its_exclamation_mark_is_the_wff_name_where_a_term_can_be() -> None:
    assert _kinds("Source({wff1!, WFF2!}, wff3! and P).") == [
        ("assert", "Source({WFF2, wff1}, and{P, wff3})", None, None, ())]
    assert _kinds("wff1!? wff2!. wff3!!") == [
        ("ask", "wff1", None, None, ()), ("assert", "wff2", None, None, ()),
        ("assert-forward", "wff3", None, None, ())]
    # wffi! ending a command is still the command wffi!, and the next command follows
    assert _kinds("wff1!\nand{P, Q}.") == [
        ("assert-forward", "wff1", None, None, ()), ("assert", "and{P, Q}", None, None, ())]


@pytest.mark.parametrize("pause", ["t", "b", "bv", "a", "av", "n"])
def test_demo_reads_its_pause_control_after_its_file(pause: str) -> None:
    assert _kinds(f"demo f.snlog {pause}.\nP.")[0] == ("demo", None, pause, "f.snlog", ())
    assert _kinds(f'demo "a b.snlog" {pause}')[0] == ("demo", None, pause, "a b.snlog", ())
    # a word that begins the next command is not a pause control
    assert _kinds(f"demo f.snlog {pause}(x).") == [
        ("demo", None, None, "f.snlog", ()), ("assert", f"{pause}(x)", None, None, ())]


def test_a_query_variable_may_be_the_function_symbol_of_a_question_not_of_a_told_wff() -> None:
    (c,) = parse("?p(Bob, ?x)?")
    assert isinstance(c.term, App) and c.term.functor == "?p"
    assert free_query_variables(c.term) == {var("?p"), var("?x")}
    with pytest.raises(SnepslogSyntaxError) as exc:
        parse("P(a).\n?p(Bob).", "t.snlog")
    assert (exc.value.line, exc.value.column) == (2, 1)
    assert exc.value.message.startswith("?p is a query variable")
    (c,) = parse("perform withall(?p, ?p(a), say(?p))")  # bound by withall
    assert c.kind == "perform"


@pytest.mark.parametrize("text, column", [
    ("{{}} <=> P.", 6), ("P <=> {{}}.", 3), ("{{}} or {{}}.", 6),
])
def test_a_connective_with_an_empty_side_is_refused_at_its_operator(text: str, column: int) -> None:
    with pytest.raises(SnepslogSyntaxError) as exc:
        parse(text, "t.snlog")
    assert (exc.value.line, exc.value.column) == (1, column)
    assert "an empty set is none" in exc.value.message


def test_a_term_constructor_refusing_what_was_written_is_a_located_error(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from sneps.snepslog import builder, wffs

    def refuse(*args: object) -> Term:
        raise ValueError("no such term")

    monkeypatch.setattr(builder, "neg", refuse)  # (the fast parser then gives the text up)
    monkeypatch.setattr(wffs, "neg", refuse)
    with pytest.raises(SnepslogSyntaxError) as exc:
        parse("P.\n~Q(a).", "t.snlog")
    assert exc.value.message == "no such term" and exc.value.line == 2


# ---------------------------------------------- names without regard to case (SNePS 2.8, issue 15)


def test_names_that_differ_in_case_only_are_one_symbol_spelled_as_first_written() -> None:
    symbols: dict[str, str] = {}
    cs = parse("Man(socrates). all(X)(man(x) => MORTAL(X)). mortal(Socrates)? Is(?Who, ?WHO)?",
               symbols=symbols)
    assert [str(c.term) for c in cs] == [
        "Man(socrates)", "all(X)(Man(X) => MORTAL(X))", "MORTAL(socrates)", "Is(?Who, ?Who)",
    ]
    assert symbols["SOCRATES"] == "socrates"
    assert parse_term("mortal(SOCRATES)", symbols=symbols) is cs[2].term


def test_without_a_table_of_symbols_names_keep_their_case_as_the_library_does() -> None:
    cs = parse("Man(socrates). man(Socrates).")
    assert [str(c.term) for c in cs] == ["Man(socrates)", "man(Socrates)"]


def test_escaped_names_and_strings_keep_their_case_when_names_fold() -> None:
    cs = parse('P(bob). Q(|Bob|, "BOB", BOB).', symbols={})
    assert [str(c.term) for c in cs] == ["P(bob)", 'Q(Bob, "BOB", bob)']


def test_a_frames_arity_is_checked_whatever_the_case_its_name_is_written_in() -> None:
    symbols: dict[str, str] = {}
    arities: dict[str, int] = {}
    parse("define-frame Likes (nil agent object)", arities=arities, symbols=symbols)
    assert str(parse("LIKES(a, b).", arities=arities, symbols=symbols)[0].term) == "Likes(a, b)"
    with pytest.raises(SnepslogSyntaxError, match="Likes takes 2 arguments"):
        parse("likes(a).", arities=arities, symbols=symbols)


def test_a_text_that_does_not_parse_adds_no_symbol_to_the_table() -> None:
    symbols = {"A": "a"}
    with pytest.raises(SnepslogSyntaxError):
        parse("Foo(bar). Baz(", symbols=symbols)
    assert symbols == {"A": "a"}


# ------------------------------------------------ a SNePS 2.8 user's mistakes (issue 15)


@pytest.mark.parametrize(
    ("text", "line"),
    [
        (  # a forgotten full stop at the end of a line
            "Man(socrates)\nMortal(socrates)?",
            "t.snepslog:1:14: error: missing terminator (., !, ? or ??) after the wff: "
            "the next line begins with 'Mortal'",
        ),
        (  # a command SNePSLOG does not have
            "Man(socrates).\nlist-beliefs\nMan(plato).",
            "t.snepslog:2:1: error: list-beliefs is not a SNePSLOG command (as a wff, it would "
            "need ., !, ? or ?? after it)",
        ),
        ("and{Man(a), Man(b).", "t.snepslog:1:19: error: unexpected '.': expected ',' or '}'"),
        (  # br-mode's argument misspelt
            "br-mode often\nP(a).",
            "t.snepslog:1:9: error: br-mode takes auto or manual (or nothing), not often",
        ),
        (  # a bracket left open at the end of a line
            'all(x)(Man(x) => Mortal(x)\nMan(a).',
            "t.snepslog:2:1: error: unexpected 'Man': expected ')' (to close the '(' of line 1, "
            "column 7)",
        ),
        (  # brackets in strings, |names| and comments are not counted
            'and{Says(a, "(}"), ; a { comment\n Says(|)|, b).',
            "t.snepslog:2:14: error: unexpected '.': expected ',' or '}' (to close the '{' of "
            "line 1, column 4)",
        ),
        (
            "P(a)}.",
            "t.snepslog:1:5: error: unexpected '}': expected one of: ., !, ?, ?? after the wff",
        ),
        (
            "set-mode-3\ndefine-frame Likes (nil agent object)\nlikes(a).",
            "t.snepslog:3:1: error: function Likes takes 2 arguments (define-frame), given 1",
        ),
    ],
)
def test_a_sneps_users_mistake_is_said_where_it_is(text: str, line: str) -> None:
    symbols: dict[str, str] = {}
    try:
        parse(text, file="t.snepslog", symbols=symbols)
    except SnepslogSyntaxError as err:
        assert err.format().splitlines()[0] == line
    else:
        raise AssertionError("parsed")


def test_a_string_or_a_name_beginning_with_a_digit_may_be_a_function_symbol() -> None:
    # SNePS 2.8: a SNePSLOGsymbol may be a Lisp string, coerced to the symbol of that name
    cs = parse('"is a"(Bob, dog). |is a|(Bob, dog). 16R(a). "likes"().')
    assert cs[0].term is cs[1].term and str(cs[0].term) == "|is a|(Bob, dog)"
    assert isinstance(cs[2].term, App) and cs[2].term.functor == "16R"
    assert isinstance(cs[3].term, App) and cs[3].term.functor == "likes" and not cs[3].term.args
