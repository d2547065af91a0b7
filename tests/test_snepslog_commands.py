"""SNePS 2.8's SNePSLOG commands, as its manual describes them (issue 15)."""

from __future__ import annotations

from pathlib import Path

import pytest

from sneps.session import Record, Session
from sneps.snepslog import parse
from sneps.terms import Term


class Run:
    def __init__(self, **kw: object) -> None:
        self.records: list[Record] = []
        self.session = Session(self.records.append, **kw)  # type: ignore[arg-type]

    def __call__(self, text: str, file: str = "<test>") -> list[Record]:
        start = len(self.records)
        self.session.run_text(text, file)
        return self.records[start:]

    def printed(self, text: str, file: str = "<test>") -> list[str]:
        out: list[str] = []
        for r in self(text, file):
            if r.lines is not None:
                out.extend(r.lines)
            elif r.type in ("message", "say"):
                out.extend((r.text or "").splitlines())
        return out


def test_a_told_wff_is_printed_with_its_wff_name_parts_numbered_first() -> None:
    run = Run()
    assert run.printed("~Is(Stu, here).") == ["wff2!:  ~Is(Stu, here)"]
    assert run.printed("Is(Stu, here)?") == ["wff2!:  ~Is(Stu, here)"]  # its negation


def test_a_term_keeps_its_number_and_clearkb_starts_the_numbering_again() -> None:
    run = Run()
    run("a(b).\nc(d).")
    assert run.printed("a(b)?") == ["wff1!:  a(b)"]
    assert run.printed("clearkb\nc(d).") == ["Knowledge Base Cleared", "wff1!:  c(d)"]


def test_a_wff_name_stands_for_its_wff_once_assigned_and_is_a_constant_before() -> None:
    run = Run()
    run("all(x)(Robin(x) => Bird(x)).")
    assert run.printed("Source(wff1, World-Book).") == [
        "wff2!:  Source(all(x)(Robin(x) => Bird(x)), World-Book)"
    ]
    assert run.printed("About(wff9).") == ["wff3!:  About(wff9)"]
    assert run.printed("wff1?") == ["wff1!:  all(x)(Robin(x) => Bird(x))"]


def test_expert_mode_shows_each_wff_with_its_support() -> None:
    run = Run()
    run("expert")
    assert run.printed("Man(Socrates).") == ["wff1!:  Man(Socrates)  {<hyp,{wff1}>}"]
    run("all(x)(Man(x) => Mortal(x)).")
    (line,) = run.printed("Mortal(Socrates)?")
    assert line.startswith("wff3!:  Mortal(Socrates)  {<der,{")
    assert "wff1" in line and "wff2" in line
    run("unlabeled")
    assert run.printed("Mortal(Socrates)?") == ["Mortal(Socrates)"]


def test_set_mode_resets_the_net_and_says_so() -> None:
    run = Run()
    run("P(a).")
    assert run.printed("set-mode-3 t") == ["Net reset"]  # t: no feedback (the manual)
    assert run.printed("P(a)?") == []
    assert run.printed("set-mode-1") == ["Net reset"]  # as SNePS 2.8's transcripts show
    assert run.printed("set-mode-2") == ["Net reset"]


def test_zero_argument_predicates_are_terms_of_their_own() -> None:
    run = Run()
    assert run.printed("adult().\nrobin().") == ["wff1!:  adult()", "wff2!:  robin()"]
    assert run.printed("adult and robin?") == []
    assert run.printed("adult()?") == ["wff1!:  adult()"]


def test_names_that_begin_with_a_digit_are_symbols_and_numbers_stay_numbers() -> None:
    (c,) = parse("Model(16R, 13RC8-C2, 1e2, 7).")
    assert c.term is not None
    kinds = [(getattr(a, "name", ""), getattr(a, "kind", "")) for a in getattr(c.term, "args", ())]
    assert kinds == [("16R", "symbol"), ("13RC8-C2", "symbol"), ("100", "number"), ("7", "number")]


def test_a_lisp_escape_is_skipped_with_a_warning_and_the_file_goes_on() -> None:
    run = Run()
    records = run(
        'P(a).\n^^\n(setf x "^^ not the end")\n(foo)\n^^\n^ (car x)\n% (assert a b)\nP(a)?\n'
    )
    warnings = [(r.line, r.message) for r in records if r.type == "warning"]
    assert [line for line, _ in warnings] == [2, 6, 7]
    assert [r.answers for r in records if r.type == "answer"] == [["P(a)"]]


def _shout(act: Term, executive: object) -> None:
    words = [getattr(a, "name", str(a)) for a in getattr(act, "args", ())]
    executive.emit({"type": "say", "text": " ".join(words).upper()})  # type: ignore[attr-defined]


def test_attach_primaction_in_a_lisp_block_names_a_python_act_without_evaluating_it() -> None:
    run = Run(acts={"shoutfun": _shout})
    run(
        "^^\n(define-primaction shoutfun (object1) (print object1))\n"
        "(attach-primaction shout shoutfun)\n^^\n"
    )
    assert run.printed('perform shout("hello")') == ["HELLO"]


def test_attach_primaction_as_a_command_and_an_unknown_function_is_a_warning() -> None:
    run = Run(acts={"shoutfun": _shout})
    records = run("attach-primaction yell shoutfun\nattach-primaction x nosuchfun\n")
    assert next(r.message for r in records if r.type == "warning").startswith(
        "attach-primaction x nosuchfun: no primitive act nosuchfun"
    )
    assert run.printed('perform yell("hi")') == ["HI"]


def test_ask_prints_positive_instances_and_askifnot_negative_ones() -> None:
    run = Run()
    run("P(a).\n~P(b).")
    assert run.printed("ask P(?x)?") == ["wff1!:  P(a)"]
    assert run.printed("askifnot P(?x)") == ["wff3!:  ~P(b)"]
    assert run("askwh P(?x)")[-1].answers == ["{?x/a}"]
    assert run("askwhnot P(?x)")[-1].answers == ["{?x/b}"]


def test_a_question_with_limits_stops_at_i_positive_and_j_negative_answers() -> None:
    run = Run()
    run("P(a).\nP(b).\nP(c).\n~P(d).")
    (answer,) = [r for r in run("P(?x)?(1 1)") if r.type == "answer"]
    assert answer.answers == ["P(a)", "~P(d)"]


def test_load_runs_a_file_relative_to_the_including_file_and_refuses_a_cycle(
    tmp_path: Path,
) -> None:
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "b.snlog").write_text("Q(b).\nload ../a.snlog\n")
    (tmp_path / "a.snlog").write_text("P(a).\nload sub/b.snlog\n")
    run = Run()
    records = run(f"load {tmp_path / 'a.snlog'}\nQ(b)?\n")
    assert [r.answers for r in records if r.type == "answer"] == [["Q(b)"]]
    (warning,) = [r for r in records if r.type == "warning"]
    assert warning.file == str(tmp_path / "sub" / "b.snlog") and warning.line == 2
    assert "cycle" in (warning.message or "")


def test_a_keyword_command_ends_with_its_line() -> None:
    kinds = [
        c.kind for c in parse("list-asserted-wffs\nP(a).\ntrace\ninference(a).\ndemo x.snlog\nQ.\n")
    ]
    assert kinds == ["list-asserted-wffs", "assert", "trace", "assert", "demo", "assert"]


def test_trace_and_untrace_turn_inference_tracing_on_and_off() -> None:
    run = Run()
    run("all(x)(Man(x) => Mortal(x)).")
    assert any(r.type == "trace" for r in run("trace inference\nMan(Plato)!"))
    assert not any(r.type == "trace" for r in run("untrace inference\nMan(Socrates)!"))


def test_forward_inference_prints_the_told_wff_and_what_it_derived_newest_first() -> None:
    # Manual, Semantics of wffCommands: "!" prints the wff "and all wffs newly asserted";
    # SNePS 2.8 prints a set of wffs newest (highest wffN) first.
    run = Run()
    run("all(x)(Man(x) => Mortal(x)).")
    assert run.printed("Man(Plato)!") == ["wff3!:  Mortal(Plato)", "wff2!:  Man(Plato)"]


def test_forward_inference_that_fires_a_policy_prints_only_what_the_acts_say() -> None:
    # A policy reached by forward inference acts at once ("if SNIP forward chains into p");
    # SNePS 2.8 then prints what the acts said and not the wffs. The records still go out.
    run = Run()
    run('all(x)(Dog(x) => Barks(x)).\nwheneverdo(Barks(Rex), say("Woof")).')
    records = run("Dog(Rex)!")
    assert [r.text for r in records if r.type == "say"] == ["Woof"]
    told = {r.text for r in records if r.type in ("asserted", "derived")}
    assert told == {"Dog(Rex)", "Barks(Rex)"}
    assert all(r.lines == [] for r in records if r.type in ("asserted", "derived"))
    assert run.printed("Dog(Fido)!") == ["wff7!:  Barks(Fido)", "wff6!:  Dog(Fido)"]  # no act: wffs
    # "." prints the wff (Semantics of wffCommands), whatever a policy then does.
    run('wheneverdo(Barks(Max), say("Grr")).')
    assert run.printed("Barks(Max).") == ["wff8!:  Barks(Max)", "Grr"]


def test_describe_terms_glosses_a_term_from_its_frames_description() -> None:
    run = Run()
    run('define-frame mother (nil motherof) "the mother of [motherof]"\n'
        'define-frame female (property object) "[object] is [property]"\n'
        "female(mother(Betty)).")
    assert run.printed("describe-terms female(mother(Betty))") == ["The mother of Betty is female."]
    assert run.printed("list-terms") == ["wff1:  mother(Betty)", "wff2!:  female(mother(Betty))"]


def test_max_steps_bounds_the_acts_of_one_instant() -> None:
    run = Run(max_steps=3)
    assert run.session.executive.max_steps == 3


def test_sneps_run_takes_primitive_acts_from_a_python_module_named_with_acts() -> None:
    import subprocess
    import sys

    root = Path(__file__).resolve().parent.parent / "examples" / "acts"
    done = subprocess.run(
        [sys.executable, "-m", "sneps", "run", str(root / "greet.snepslog"),
         "--acts", str(root / "greet_acts.py"), "--max-steps", "50"],
        capture_output=True, text=True, timeout=60,
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == "Net reset"
    assert "Hello Bill!" in lines and lines[-1] == "Hello Stu!"
    assert ":4: warning: a Lisp read-eval-print loop" in done.stderr


def test_an_acts_module_without_acts_is_refused_with_exit_2(tmp_path: Path) -> None:
    import subprocess
    import sys

    (tmp_path / "m.py").write_text("X = 1\n")
    (tmp_path / "f.snlog").write_text("P.\n")
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "sneps",
            "run",
            str(tmp_path / "f.snlog"),
            "--acts",
            str(tmp_path / "m.py"),
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2 and "ACTS" in done.stderr and "Traceback" not in done.stderr


def test_list_asserted_wffs_of_another_context_lists_what_holds_there() -> None:
    kb = Run()
    kb("Owns(Ann, car).\nOwns(Ben, bike).\nall(p)(Owns(p, car) => Drives(p)).\nDrives(Ann)?")
    kb("set-context small {Owns(Ben, bike)}")
    assert kb.printed("list-asserted-wffs small") == ["wff2!:  Owns(Ben, bike)"]
    kb("add-to-context small {wff1, wff3}")
    assert kb.printed("list-asserted-wffs small") == [
        "wff4!:  Drives(Ann)", "wff3!:  all(p)(Owns(p, car) => Drives(p))",
        "wff2!:  Owns(Ben, bike)", "wff1!:  Owns(Ann, car)"]
    kb("remove-from-context small Owns(Ann, car)")
    assert kb.printed("list-asserted-wffs small") == [
        "wff3!:  all(p)(Owns(p, car) => Drives(p))", "wff2!:  Owns(Ben, bike)"]


def test_list_wffs_lists_what_is_asserted_in_any_context_marking_the_current_ones() -> None:
    kb = Run()
    kb("Owns(Ann, car).\nOwns(Ben, bike).\nall(p)(Owns(p, car) => Drives(p)).\nDrives(Ann)?")
    kb("set-context small {Owns(Ben, bike), wff3}\nset-default-context small")
    assert kb.printed("list-asserted-wffs") == [
        "wff3!:  all(p)(Owns(p, car) => Drives(p))", "wff2!:  Owns(Ben, bike)"]
    assert kb.printed("list-wffs") == [
        "wff4:  Drives(Ann)", "wff3!:  all(p)(Owns(p, car) => Drives(p))",
        "wff2!:  Owns(Ben, bike)", "wff1:  Owns(Ann, car)"]


def test_list_asserted_wffs_of_no_such_context_is_a_warning() -> None:
    kb = Run()
    records = kb("list-asserted-wffs nowhere")
    assert [r.message for r in records if r.type == "warning"] == [
        "there is no context named nowhere"]


def test_beliefs_about_an_individual_lists_the_asserted_wffs_that_dominate_it() -> None:
    kb = Run()
    kb("Tall(Bob) and Strong(Bob).\nLikes(Ann, Bob).\nTall(Cy).")
    assert kb.printed("beliefs-about Bob") == [
        "wff4!:  Likes(Ann, Bob)", "wff3!:  Strong(Bob) and Tall(Bob)"]
    assert kb.printed("beliefs-about {Bob, Cy}")[0] == "wff5!:  Tall(Cy)"


def test_an_act_attached_to_a_control_act_performs_as_it() -> None:
    kb = Run()
    kb("set-mode-3\ndefine-frame snsequence4 (action object1 object2 object3 object4)")
    kb("^(attach-primaction snsequence4 snsequence)")
    assert kb.printed('perform snsequence4(say("a"), say("b"), say("c"), say("d"))') == [
        "a", "b", "c", "d"]
    kb("attach-primaction speak say")
    assert kb.printed('perform speak("hello", "there")') == ["hello there"]


def test_a_command_that_could_end_on_its_line_goes_on_after_a_backslash() -> None:
    # The manual (SNePSLOG Syntax): a command goes on over lines while it could not end;
    # if it could, a line ending with "\" goes on all the same.
    kb = Run()
    text = "Tall(Bob) and Strong(Bob).\nlist-asserted-wffs \\\n  default-defaultct"
    assert kb.printed(text) == ["wff3!:  Strong(Bob) and Tall(Bob)"] * 2


def test_a_loaded_file_that_does_not_parse_is_a_warning_naming_it_and_where(
    tmp_path: Path,
) -> None:
    (tmp_path / "bad.snlog").write_text("P(a).\nQ(b.\n")
    main = tmp_path / "main.snlog"
    kb = Run()
    records = kb("load bad.snlog\nload missing.snlog\n", str(main))
    warned = [(r.line, r.message or "") for r in records if r.type == "warning"]
    assert [line for line, _ in warned] == [1, 2]
    assert warned[0][1].startswith("load bad.snlog: line 2, column 4: ")
    assert warned[1][1] == "load missing.snlog: cannot read: no such file or directory"


def test_a_query_variable_may_stand_for_the_function_symbol_in_mode_1() -> None:
    # The manual (Syntax of SNePSLOG Wffs: atomicTerm ::= (qvar | SNePSLOGsymbol)(...);
    # set-mode-2: "unlike in Mode 1, variables may not be used as function symbols").
    kb = Run()
    kb("Tall(Bob).\nLikes(Ann, Bob).")
    assert kb.printed("?p(Bob)?") == ["wff1!:  Tall(Bob)"]


def test_a_wff_name_may_be_written_with_its_exclamation_mark_as_sneps_prints_it() -> None:
    # The manual (Syntax of SNePSLOG Wffs): wffName ::= wffi [!], wffi naming a wff.
    kb = Run()
    kb("all(x)(Robin(x) => Bird(x)).")
    assert kb.printed('Source(wff1!, "World Book").') == [
        'wff2!:  Source(all(x)(Robin(x) => Bird(x)), "World Book")']


@pytest.mark.parametrize("pause", ["t", "b", "bv", "a", "av", "n"])
def test_demo_takes_a_pause_control_after_its_file(tmp_path: Path, pause: str) -> None:
    # The manual (Syntax of SNePSLOG Commands): demo [filePath | ? | i] [t|b|bv|a|av|n] [.]
    (tmp_path / "shown.snlog").write_text("Color(sky, blue).\n")
    kb = Run()
    lines = kb.printed(f"demo shown.snlog {pause}\nColor(?x, blue)?\n", str(tmp_path / "m.snlog"))
    assert lines == ["wff1!:  Color(sky, blue)"] * 2


def test_a_query_variable_as_the_function_symbol_is_answered_through_rules() -> None:
    kb = Run()
    kb("all(x)(Man(x) => Mortal(x)).\nMan(Socrates).\nLikes(Socrates, Plato).")
    assert kb.printed("?p(Socrates)?") == ["wff4!:  Mortal(Socrates)", "wff2!:  Man(Socrates)"]
    assert kb.printed("askwh ?p(Socrates)") == ["{?p/Mortal}", "{?p/Man}"]
    assert kb.printed("?r(Socrates, ?x)??") == ["wff3!:  Likes(Socrates, Plato)"]
    # the questions, patterns, take no wff number
    assert kb.printed("Tall(Plato).") == ["wff5!:  Tall(Plato)"]


def test_a_query_variable_as_the_function_symbol_is_mode_1_only() -> None:
    kb = Run()
    kb("set-mode-2\nTall(Bob).")
    records = kb("?p(Bob)?")
    assert [r.message for r in records if r.type == "warning"] == [
        "?p: a query variable as a function symbol is allowed in Mode 1 only (set-mode-1)"]
    assert [r.answers for r in records if r.type == "answer"] == [[]]


# ------------------------------------------------ symbols read as SNePS 2.8 reads them (issue 15)


def test_a_session_reads_names_without_regard_to_case_and_prints_them_as_first_written() -> None:
    run = Run()
    run("Dog(rex). all(X)(DOG(x) => barks(X)).")
    assert run.printed("Barks(REX)?") == ["wff3!:  barks(rex)"]


def test_a_session_made_case_sensitive_keeps_names_apart_as_the_library_does() -> None:
    run = Run(fold_case=False)
    run("Dog(rex). all(X)(DOG(x) => barks(X)).")
    assert run.printed("Barks(REX)?") == []


def test_snere_names_and_primitive_functions_are_found_whatever_their_case() -> None:
    said: list[str] = []

    def shout(act: Term, executive: object) -> None:
        said.append(str(act))

    run = Run(acts={"shoutFn": shout})
    out = run.printed(
        "attach-primaction Shout SHOUTFN\n"
        "all(x)(Pet(x) => ACTPLAN(Greet(x), SNSEQUENCE(shout(x), Say(\"hi\", X)))).\n"
        "pet(Rex).\nperform GREET(rex)\n"
    )
    assert said == ["Shout(Rex)"]
    assert out[-1] == "hi Rex"


def test_describe_context_lists_the_context_s_hypotheses_by_their_wff_names() -> None:
    run = Run()
    run("Man(socrates).\nall(x)(Man(x) => Mortal(x)).\nMortal(socrates)?\n"
        "set-context few {Man(socrates)}\n")
    assert run.printed("describe-context") == [
        "((assertions (wff1 wff2))", " (restriction nil)", " (named (default-defaultct)))",
    ]
    assert run.printed("describe-context few")[0] == "((assertions (wff1))"


def test_describe_terms_describes_a_term_of_no_frame_description_as_itself() -> None:
    run = Run()
    run('set-mode-3\ndefine-frame Man (nil member) "[member] is a man"\n'
        "Man(socrates).\nall(x)(Man(x) => Mortal(x)).\n")
    assert run.printed("describe-terms") == [
        "Socrates is a man.", "all(x)(Man(x) => Mortal(x)).",
    ]


def test_a_variable_as_a_function_symbol_that_sneps_cannot_use_is_said_not_left_silent() -> None:
    run = Run()
    records = run("all(p)(p(a) => Q(p)).\nperform withall(?p, ?p(a), say(?p))\n")
    warned = [r.message or "" for r in records if r.type == "warning"]
    assert len(warned) == 1
    assert warned[0].startswith("withall over a query variable as the function symbol")
    assert not [r for r in run("all(x)(P(x) => Q(x)).") if r.type == "warning"]


def test_a_frames_description_names_its_relations_whatever_their_case() -> None:
    run = Run()
    run('set-mode-3\ndefine-frame mother (nil motherof) "the mother of [MotherOf]"\n'
        'define-frame says (nil agent object) "[Agent] says [object]"\n'
        'says(mother(Ann), "[agent] is here").\n')
    assert run.printed('describe-terms says(?x, ?y)') == [
        "The mother of Ann says [agent] is here."
    ]


def test_a_frames_relations_are_printed_as_its_define_frame_writes_them() -> None:
    run = Run()
    run("set-mode-3")
    assert run.printed('define-frame Mother (nil mother child) "[mother] is the mother of '
                       '[child]"') == ["Mother(x1,x2) will be represented by "
                                       "{<mother, x1>, <child, x2>}"]
    run("Mother(Liz, ann).")
    assert run.printed("describe-terms MOTHER(liz, Ann)") == ["Liz is the mother of ann."]


def test_activate_fires_a_rule_told_before_on_what_is_believed_of_its_antecedents() -> None:
    run = Run()
    run("Bird(tweety).\nall(x)(Bird(x) => Flies(x)).\nandor(0, 1){Cat(tom), Dog(tom)}.\n"
        "Cat(tom).\n")
    assert run.printed("Flies(tweety)??") == []
    assert run.printed("activate all(x)(Bird(x) => Flies(x)).") == [
        "wff6!:  Flies(tweety)", "wff2!:  all(x)(Bird(x) => Flies(x))",
    ]
    run("activate andor(0, 1){Cat(tom), Dog(tom)}.")
    assert run.printed("Dog(tom)??") == ["wff7!:  ~Dog(tom)"]


def test_define_path_show_and_lisp_are_skipped_with_a_warning_and_the_file_runs_on() -> None:
    run = Run()
    records = run(
        "define-path class (compose class (kstar (compose subclass- ! superclass)))\n"
        "P(a).\nundefine-path class\nshow P(a)\nlisp\n(defun f (x)\n  x)\n(snepslog)\n"
        "show(x).\nQ(b).\n"
    )
    warned = [(r.line, (r.message or "").split(" skipped")[0]) for r in records
              if r.type == "warning"]
    assert warned == [(1, "define-path"), (3, "undefine-path"), (4, "show"), (5, "lisp")]
    assert [r.text for r in records if r.type == "asserted"] == ["P(a)", "show(x)", "Q(b)"]


# ---------------------------------- a quantified variable as a function symbol (Mode 1, issue 15)
# The manual: atomicTerm ::= (qvar | SNePSLOGsymbol)(termSetSequence), and set-mode-1/-2: in
# Mode 1 the function symbol is at an arc of its own ({<r, {P}>, <a1, {x1}>, ...}), so a
# variable may stand there; "unlike in Mode 1, variables may not be used as function symbols"
# in Mode 2.


def test_a_rule_over_function_symbols_answers_a_question_by_backward_inference() -> None:
    run = Run()
    run("expert\nall(r)(Transitive(r) => all(x, y, z)({r(x, y), r(y, z)} &=> r(x, z))).\n"
        "Transitive(ancestor).\nancestor(Ann, Bob).\nancestor(Bob, Cy).\n")
    assert run.printed("ancestor(Ann, Cy)?") == [
        "wff6!:  ancestor(Ann, Cy)  {<der,{wff2,wff3,wff4,wff5}>}"]
    assert run.printed("Transitive(likes).\nlikes(a, b).\nlikes(b, c).\nlikes(a, ?w)?")[-2:] == [
        "wff12!:  likes(a, c)  {<der,{wff2,wff8,wff9,wff10}>}",
        "wff9!:  likes(a, b)  {<hyp,{wff9}>}"]


def test_a_rule_over_function_symbols_binds_the_symbol_to_a_term_of_the_conclusion() -> None:
    run = Run()
    run("all(p)(p(Bob) => Fact(p)).\nTall(Bob).\nRich(Ann).\n")
    assert run.printed("Fact(?q)?") == ["wff5!:  Fact(Tall)"]


def test_a_rule_whose_conclusion_s_function_symbol_is_a_variable_concludes_on_forward_inference(
) -> None:
    run = Run()
    run("all(p)(Property(p) => p(Rex)).\n")
    assert run.printed("Property(Furry)!") == ["wff4!:  Furry(Rex)", "wff3!:  Property(Furry)"]
    assert run.printed("?f(Rex)?") == ["wff4!:  Furry(Rex)"]


def test_a_function_symbol_told_after_the_rule_is_reached_by_it() -> None:
    run = Run()
    run("all(p)(p(a) => Seen(p)).\n")
    assert run.printed("Seen(Blue)?") == []
    run("Blue(a).\n")
    assert run.printed("Seen(Blue)?") == ["wff3!:  Seen(Blue)"]


def test_a_variable_stands_for_no_symbol_of_its_own_rule_and_two_for_distinct_ones() -> None:
    # The Unique Variable Binding Rule (the manual, allTerm).
    run = Run()
    run("all(p)(p(a) => Q(p)).\nQ(a).\nall(p, q)({p(b), q(b)} &=> Two(p, q)).\nR(b).\n")
    assert run.printed("Q(?x)?") == ["wff3!:  Q(a)"]
    assert run.printed("Two(?x, ?y)?") == []


def test_instances_of_a_rule_over_function_symbols_are_not_listed_and_go_with_it() -> None:
    run = Run()
    run("all(p)(p(a) => Q(p)).\nBlue(a).\n")
    assert run.printed("list-asserted-wffs") == [
        "wff3!:  Blue(a)", "wff2!:  all(p)(p(a) => Q(p))"]
    run("clear-infer\n")
    assert run.printed("Q(Blue)?") == ["wff4!:  Q(Blue)"]
    run("remove-from-context default-defaultct {wff2}\n")
    assert run.printed("Q(?x)?") == []


def test_a_quantified_variable_as_a_function_symbol_is_mode_1_only() -> None:
    run = Run()
    records = run("set-mode-2\nall(p)(p(a) => Q(p)).\nBlue(a).\n")
    assert [r.message for r in records if r.type == "warning"] == [
        "p(a): a quantified variable (p) as a function symbol is allowed in Mode 1 only "
        "(read as a function symbol named p)"]
    assert run.printed("Q(?x)?") == []


# ------------------------------------------ reduction by number of arguments (Modes 1 and 2)
# The manual (SNePSLOG semantics): "Function symbols do not have fixed arity in SNePSLOG. In
# fact p(a,b,c) implies p(a,b) by reduction inference."


def test_a_wff_implies_the_wffs_of_its_first_arguments_by_reduction() -> None:
    run = Run()
    run("expert\nGives(Ann, book, Bob).\n")
    assert run.printed("Gives(Ann, book)?") == ["wff2!:  Gives(Ann, book)  {<der,{wff1}>}"]
    assert run.printed("Gives(?x)?") == ["wff3!:  Gives(Ann)  {<der,{wff1}>}"]
    assert run.printed("Gives(book, Bob)?") == []  # (only the last places are dropped)


def test_what_reduction_derives_reaches_rules_and_is_listed_once_it_answers() -> None:
    run = Run()
    run("all(x, y)(Gives(x, y) => Generous(x)).\nGives(Ann, book, Bob).\n")
    assert run.printed("Generous(?who)?") == ["wff3!:  Generous(Ann)"]
    assert run.printed("list-asserted-wffs") == [
        "wff3!:  Generous(Ann)", "wff2!:  Gives(Ann, book, Bob)",
        "wff1!:  all(y, x)(Gives(x, y) => Generous(x))"]
    assert run.printed("Gives(Ann, book)?\nlist-asserted-wffs")[:3] == [
        "wff4!:  Gives(Ann, book)", "wff4!:  Gives(Ann, book)", "wff3!:  Generous(Ann)"]


def test_reduction_rests_on_the_longer_wff_and_leaves_negations_alone() -> None:
    run = Run()
    run("Gives(Ann, book, Bob).\n~Sells(Ann, car, Cy).\n")
    assert run.printed("Sells(Ann, car)?") == []
    run("remove-from-context default-defaultct {wff1}\n")
    assert run.printed("Gives(Ann, book)?") == []


# ------------------------------------------------- Mode 3's frames as the manual has them


def test_in_mode_3_snsequence_takes_two_acts_and_more_is_refused_at_its_line() -> None:
    from sneps.errors import SnepslogSyntaxError

    text = ("set-mode-3\ndefine-frame say (action object1)\n"
            "perform snsequence(say(a), say(b), say(c))")
    with pytest.raises(SnepslogSyntaxError) as exc:
        Run()(text, "k.snlog")
    message = str(exc.value)
    assert message.startswith("k.snlog:3:9: error: function snsequence takes 2 arguments in "
                              "Mode 3 (its predefined frame), given 3")
    assert message.splitlines()[0].endswith(
        "for more, define an act of its own, as the manual does for four (define-frame "
        "snsequence3 (action object1 object2 object3), then attach-primaction snsequence3 "
        "snsequence)")
    run = Run()  # which does what it says
    assert run.printed(
        "set-mode-3 t\ndefine-frame say (action object1)\n"
        "define-frame snsequence3 (action object1 object2 object3)\n"
        "attach-primaction snsequence3 snsequence\n"
        "perform snsequence3(say(a), say(b), say(c))") == ["Net reset", "a", "b", "c"]
    # in Mode 1 it takes any number of acts, as sneps's snsequence does
    assert Run().printed("perform snsequence(say(a), say(b), say(c))") == ["a", "b", "c"]


def test_a_frame_defined_before_set_mode_1_no_longer_fixes_its_arity() -> None:
    run = Run()
    run("set-mode-3\ndefine-frame Likes (nil agent object)\nset-mode-1\nLikes(a).")
    assert run.printed("Likes(?x)?") == ["wff1!:  Likes(a)"]
    run("set-mode-3\ndefine-frame Likes (nil agent object)")
    run("set-mode-2")
    assert run.printed("Likes(a).") == ["wff1!:  Likes(a)"]


def test_set_mode_3_lists_its_predefined_frames_and_with_t_says_only_net_reset() -> None:
    run = Run()
    out = run.printed("set-mode-3")
    assert out[:4] == [
        "Net reset", "In SNePSLOG Mode 3.", "Use define-frame <pred> <list-of-arc-labels>.",
        "achieve(x1) will be represented by {<action, achieve>, <object1, x1>}",
    ]
    assert "ActPlan(x1,x2) will be represented by {<act, x1>, <plan, x2>}" in out
    assert len(out) == 3 + 21
    assert run.printed("set-mode-3 t") == ["Net reset"]
    assert run.printed("define-frame say (action object1)") == []  # no feedback, as asked
    assert run.printed("set-mode-3\ndefine-frame say (action object1)")[-1] == (
        "say(x1) will be represented by {<action, say>, <object1, x1>}")


def test_a_function_symbol_with_no_frame_in_mode_3_is_warned_of_once_at_its_line() -> None:
    run = Run()
    run("set-mode-3 t\ndefine-frame Man (class member)\nMan(Socrates).\n"
        "all(x)(Man(x) => Mortal(x)).\nMortal(Plato).")
    assert [r.message for r in run.records if r.type == "warning"] == [
        "Mortal: no frame for it in Mode 3 (SNePS 2.8 builds no term of a function symbol "
        "without one: define-frame Mortal (...)); read as in Mode 1"
    ]
    assert [r.line for r in run.records if r.type == "warning"] == [4]
    assert run.printed("Mortal(Socrates)?") == ["wff4!:  Mortal(Socrates)"]
    run("set-mode-1\nMortal(Plato).")  # Mode 1 needs no frames
    assert len([r for r in run.records if r.type == "warning"]) == 1


def test_a_file_loaded_reads_the_frames_in_force_when_its_load_runs(tmp_path: Path) -> None:
    (tmp_path / "inner.snlog").write_text("Likes(a).\n")
    outer = tmp_path / "outer.snlog"
    outer.write_text("define-frame Likes (nil agent object)\nset-mode-1\nload inner.snlog\n")
    run = Run()
    run(outer.read_text(), str(outer))  # Likes(a) is read in Mode 1: no frame fixes it
    assert run.printed("Likes(?x)?") == ["wff1!:  Likes(a)"]


def test_withall_and_withsome_name_their_variables_one_by_one_and_may_leave_out_else() -> None:
    # The manual's grammar: (withsome | withall)(symbolSequence, termSet, termSet [, termSet])
    text = ("set-mode-3\ndefine-frame Is (nil agent location)\n"
            "define-frame say (action object1 object2)\n"
            "Is(Bill, here).\nIs(Stu, there).\n"
            "perform withall(?x, ?y, Is(?x, ?y), say(?x, ?y))\n"
            "perform withsome(?x, Is(?x, nowhere), say(?x, ?x))\n"
            "perform withsome(?x, ?y, Is(?x, ?y), say(?x, ?y), say(no, one))\n"
            "perform withall(?x, Is(?x, nowhere), say(?x, ?x), say(no, one))\n")
    printed = Run().printed(text)
    assert printed[-4:] in (["Bill here", "Stu there", "Bill here", "no one"],
                            ["Bill here", "Stu there", "Stu there", "no one"])
    assert Run().printed("Is(a, b).\nperform withall(?x, ?y, Is(?x, ?y), say(?x, ?y))")[-1] \
        == "a b"  # in Mode 1 too
