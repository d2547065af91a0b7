"""What ``sneps`` prints for SNePS 2.8's commands, as the SNePS 2.8 manual describes it."""

from __future__ import annotations

import io
from pathlib import Path

from sneps.cli import repl
from sneps.session import Record, Session


class Run:
    def __init__(self) -> None:
        self.records: list[Record] = []
        self.session = Session(self.records.append)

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


def test_the_members_of_a_set_are_numbered_in_the_order_they_are_written() -> None:
    # Semantics of wffNameCommands: wff names are assigned as SNePSLOG builds the terms.
    run = Run()
    run("and{Tall(Sam), Bald(Sam)}.")
    assert run.printed("list-terms") == [
        "wff1:  Tall(Sam)", "wff2:  Bald(Sam)", "wff3!:  Bald(Sam) and Tall(Sam)"
    ]


def test_a_wff_name_may_stand_as_an_argument_of_another_wff() -> None:
    # The manual's example: Source(wff1, "World Book") is Source of the rule named wff1.
    run = Run()
    run("all(x)(Robin(x) => Bird(x)).")
    assert run.printed('Source(wff1, "World Book").') == [
        'wff2!:  Source(all(x)(Robin(x) => Bird(x)), "World Book")'
    ]


def test_a_question_with_no_answer_prints_nothing_but_still_gets_its_record() -> None:
    # Semantics of wffCommands: "If no instances of it or its negation are asserted or
    # inferred nothing is printed."
    run = Run()
    records = run("Flies(Tweety)?")
    assert [r.type for r in records] == ["answer"] and records[0].lines == []


def test_load_runs_a_file_without_printing_what_its_commands_print(tmp_path: Path) -> None:
    # Semantics of Commands, load: "Executes the contents ... without doing any printing."
    (tmp_path / "kb.snlog").write_text("Man(Socrates).\nMan(?x)?\nlist-wffs\n")
    run = Run()
    assert run.printed(f"load {tmp_path / 'kb.snlog'}\n") == []
    assert run.printed("Man(?x)?") == ["wff1!:  Man(Socrates)"]


def test_demo_runs_a_file_printing_as_if_it_were_typed(tmp_path: Path) -> None:
    (tmp_path / "kb.snlog").write_text("Man(Socrates).\n")
    run = Run()
    assert run.printed(f"demo {tmp_path / 'kb.snlog'}\n") == ["wff1!:  Man(Socrates)"]


def test_load_at_the_prompt_takes_a_path_relative_to_the_current_directory(
    tmp_path: Path, monkeypatch: object
) -> None:
    (tmp_path / "kb.snlog").write_text("Man(Socrates).\n")
    import os

    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        run = Run()
        run("load kb.snlog\n", file="<stdin>")
        assert run.printed("Man(Socrates)??", file="<stdin>") == ["wff1!:  Man(Socrates)"]
    finally:
        os.chdir(here)


def test_define_frame_in_mode_3_says_how_its_terms_are_represented() -> None:
    run = Run()
    run("set-mode-3")
    assert run.printed("define-frame Owns (class owner thing)") == [
        "Owns(x1,x2) will be represented by {<class, Owns>, <owner, x1>, <thing, x2>}"
    ]
    # rel0 nil: "the node will have no arc pointing to P"
    assert run.printed("define-frame mother (nil motherof)") == [
        "mother(x1) will be represented by {<motherof, x1>}"
    ]


def test_define_frame_in_mode_1_prints_nothing() -> None:
    assert Run().printed("define-frame Owns (class owner thing)") == []


def test_set_mode_3_takes_t_or_nil_and_resets_the_net() -> None:
    run = Run()
    run("P(a).")
    assert run.printed("set-mode-3 nil")[0] == "Net reset"
    assert run.printed("P(a)??") == []


def test_copyright_and_resetnet_print_their_messages() -> None:
    run = Run()
    assert "UBPL" in "\n".join(run.printed("copyright"))
    run("P(a).")
    assert run.printed("resetnet") == ["Net reset"]
    assert run.printed("P(a)??") == []


def test_undefine_frame_forgets_a_frames_number_of_arguments() -> None:
    run = Run()
    run("define-frame Owns (class owner thing)\nundefine-frame Owns")
    assert run.printed("Owns(a).") == ["wff1!:  Owns(a)"]


def test_askwh_prints_the_substitutions_that_answer_the_question() -> None:
    # Semantics of Commands, askwh: "prints a list of substitutions".
    run = Run()
    run("Man(Socrates).\nMan(Plato).\n~Man(Zeus).")
    assert run.printed("askwh Man(?x)") == ["{?x/Plato}", "{?x/Socrates}"]
    assert run.printed("askwhnot Man(?x)") == ["{?x/Zeus}"]


def test_unlabeled_mode_prints_terms_without_names_and_normal_mode_restores_them() -> None:
    run = Run()
    run("unlabeled")
    assert run.printed("P(a).") == ["P(a)"]
    run("normal")
    assert run.printed("P(a)??") == ["wff1!:  P(a)"]


def test_activate_forward_chains_on_the_asserted_wffs_that_dominate_a_wff() -> None:
    # Semantics of Commands, activate: "forward inference on all asserted propositions
    # that dominate the wff".
    run = Run()
    run("Man(Plato).\nall(x)(Man(x) => Mortal(x)).")
    printed = run.printed("activate Man(Plato)")
    assert "wff3!:  Mortal(Plato)" in printed


def test_at_the_prompt_manual_belief_revision_asks_the_user_on_the_next_line() -> None:
    # SNeBR, Manual (Assisted) Culprit Choosing: the user is asked; "d" discards the new
    # contradictory assertion.
    stdin = io.StringIO("br-mode manual\nP.\n~P.\nd\nP??\n~P??\nquit\n")
    out = io.StringIO()
    assert repl(stdin=stdin, out=out) == 0
    text = out.getvalue()
    assert "You have the following options:" in text and "=><= d" in text
    after = text.split("=><= d\n", 1)[1]
    assert after.startswith(": P??\nwff1!:  P\n") and "!:  ~P" not in after  # ~P discarded


# ------------------------------------------- wffs printed as SNePS 2.8's printer prints them
# (its transcripts: a set is a list with the node made last at its front)


def test_a_conjunction_or_disjunction_of_two_is_printed_infix_newest_first() -> None:
    run = Run()
    assert run.printed("and{Tall(Sam), Bald(Sam)}.") == ["wff3!:  Bald(Sam) and Tall(Sam)"]
    assert run.printed("Rich(Sam) or Poor(Sam).") == ["wff6!:  Poor(Sam) or Rich(Sam)"]
    assert run.printed("iff{Up(a), Down(a)}.") == ["wff9!:  Down(a) <=> Up(a)"]
    assert run.printed("and{P(a), Q(a), R(a)}.") == ["wff13!:  and{R(a), Q(a), P(a)}"]


def test_a_set_s_members_and_a_quantifier_s_variables_are_printed_newest_first() -> None:
    run = Run()
    run("Knows(a, b).\n")
    assert run.printed("all(x, y)({Knows(x, y), Met(x, y)} &=> Likes(x, y)).") == [
        "wff2!:  all(y, x)({Met(x, y), Knows(x, y)} &=> {Likes(x, y)})"]
    # a closed term is one node, made when first written: Knows(a, b) is the older
    assert run.printed("xor{Met(a, b), Knows(a, b)}.") == ["wff4!:  xor{Met(a, b), Knows(a, b)}"]


def test_a_connective_beside_an_entailment_is_in_parentheses() -> None:
    run = Run()
    assert run.printed("all(x)((Big(x) and Red(x)) => ~Small(x)).") == [
        "wff1!:  all(x)((Red(x) and Big(x)) => (~Small(x)))"]
    assert run.printed("Work(m) => {Goes(Al, m), Goes(Bo, m)}.") == [
        "wff5!:  {Work(m)} v=> {Goes(Bo, m), Goes(Al, m)}"]
