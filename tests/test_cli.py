"""The sneps command: run scripts, print answers, refuse malformed files, the prompt."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path

import pytest

from sneps.cli import main, repl

from conftest import in_process

EXAMPLES = Path(__file__).parent.parent / "examples"


def run(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    """The ``sneps`` command with ``args``, run in this process: its code, stdout and stderr.

    Terms nested thousands deep are run in a process of their own (:func:`_sneps`).
    """
    return in_process(main, *args, stdin=stdin)


def write(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_sneps_run_prints_each_answer_on_a_line_and_what_say_says(tmp_path: Path) -> None:
    f = write(
        tmp_path,
        "a.snepslog",
        'all(x)(Man(x) => Mortal(x)).\nMan({Socrates, Plato}).\nMortal(?x)?\n'
        'perform say("done", 3)\n',
    )
    out = run("run", f)
    assert out.returncode == 0
    # issue 15: as SNePS 2.8 prints (normal mode): each told wff and each answer named.
    assert out.stdout == (
        "wff1!:  all(x)(Man(x) => Mortal(x))\nwff2!:  Man({Plato, Socrates})\n"
        "wff6!:  Mortal(Socrates)\nwff5!:  Mortal(Plato)\ndone 3\n"  # newest first
    )
    assert out.stderr == ""


def test_jsonl_gives_one_record_a_line_with_the_line_and_query_as_written(tmp_path: Path) -> None:
    f = write(
        tmp_path,
        "a.snepslog",
        "Man(Socrates).\n; a comment\nall(x)(Man(x) => Mortal(x)).\n\n"
        "Mortal(Socrates)?\nGod(Socrates)?\n",
    )
    out = run("run", "--jsonl", f)
    records = [r for line in out.stdout.splitlines() if (r := json.loads(line))["type"] == "answer"]
    assert records == [
        {
            "type": "answer",
            "line": 5,
            "query": "Mortal(Socrates)?",
            "answers": ["Mortal(Socrates)"],
        },
        {"type": "answer", "line": 6, "query": "God(Socrates)?", "answers": []},
    ]


def test_records_name_their_file_when_several_files_run(tmp_path: Path) -> None:
    a = write(tmp_path, "a.snepslog", "all(x)(Man(x) => Mortal(x)).\n")
    b = write(tmp_path, "b.snepslog", "Man(Plato).\nMortal(Plato)?\n")
    out = run("run", "--jsonl", a, b)
    (record,) = [
        r for line in out.stdout.splitlines() if (r := json.loads(line))["type"] == "answer"
    ]
    assert record["file"] == b and record["line"] == 2 and record["answers"] == ["Mortal(Plato)"]


def test_a_malformed_file_is_refused_whole_with_its_location_and_exit_2(tmp_path: Path) -> None:
    f = write(
        tmp_path,
        "bad.snepslog",
        'perform say("should not run")\nMan(Socrates).\nMortal(Socrates?\n',
    )
    out = run("run", f)
    assert out.returncode == 2
    assert out.stdout == ""
    first = out.stderr.splitlines()[0]
    assert first.startswith(f"{f}:3:")
    assert ": error: " in first
    assert "Traceback" not in out.stderr
    assert "^" in out.stderr


def test_a_malformed_second_file_stops_the_first_from_running(tmp_path: Path) -> None:
    a = write(tmp_path, "a.snepslog", 'perform say("first")\n')
    b = write(tmp_path, "b.snepslog", "P(\n")
    out = run("run", a, b)
    assert out.returncode == 2 and out.stdout == "" and out.stderr.startswith(f"{b}:")


def test_a_lisp_escape_is_skipped_with_a_warning_naming_its_line(tmp_path: Path) -> None:
    # Changed for issue 15: SNePS 2.8's files have ^^ blocks; the rest of the file runs.
    f = write(tmp_path, "lisp.snepslog", "P(a).\n^^(defun f () 1)\n^^\nP(a)?\n")
    out = run("run", f)
    assert out.returncode == 0
    assert out.stderr.startswith(f"{f}:2: warning: a Lisp read-eval-print loop")
    assert out.stdout == "wff1!:  P(a)\nwff1!:  P(a)\n"


def test_a_missing_file_is_an_error_with_exit_2(tmp_path: Path) -> None:
    out = run("run", str(tmp_path / "nope.snepslog"))
    assert out.returncode == 2 and "cannot read" in out.stderr and "Traceback" not in out.stderr


def test_a_contradiction_with_nobody_to_ask_is_revised_automatically_and_reported(
    tmp_path: Path,
) -> None:
    f = write(tmp_path, "c.snepslog", "P.\n~P.\nQ.\nP?\nQ?\n")
    out = run("run", f)
    assert out.returncode == 0
    # the first told, P, was the culprit (ties: order told); P? is answered by ~P
    assert out.stdout == "wff1!:  P\nwff2!:  ~P\nwff3!:  Q\nwff2!:  ~P\nwff3!:  Q\n"
    assert out.stderr == (
        f"{f}:2: contradiction: ~P and P in context default-defaultct\n"
        f"{f}:2: belief revision (auto): culprit P; 1 belief withdrawn\n"
    )


def test_a_contradiction_in_manual_mode_takes_the_answers_from_the_following_lines(
    tmp_path: Path,
) -> None:
    f = write(tmp_path, "c.snepslog", "br-mode manual\nP.\n~P.\nc\nP?\n")
    out = run("run", f)
    assert "You have the following options:" in out.stdout
    assert out.stdout.endswith("wff2!:  ~P\nwff1!:  P\n")  # continued: both stay
    assert "belief revision (continue)" in out.stderr


def test_trace_shows_what_is_told_and_derived(tmp_path: Path) -> None:
    f = write(tmp_path, "t.snepslog", "all(x)(Man(x) => Mortal(x)).\nMan(Plato)!\n")
    out = run("run", "--trace", f)
    assert "; derived: Mortal(Plato)" in out.stdout.splitlines()


def test_list_asserted_wffs_lists_the_newest_wff_first(tmp_path: Path) -> None:
    f = write(
        tmp_path, "l.snepslog", "all(x)(Man(x) => Mortal(x)).\nMan(Plato)!\nlist-asserted-wffs\n"
    )
    out = run("run", f)
    assert out.stdout.splitlines()[-3:] == [  # issue 15: named, newest first, as SNePS prints
        "wff3!:  Mortal(Plato)", "wff2!:  Man(Plato)", "wff1!:  all(x)(Man(x) => Mortal(x))"
    ]


def test_the_jobs_puzzle_example_runs_from_the_command_line() -> None:
    out = run("run", str(EXAMPLES / "jobs-puzzle.snepslog"))
    assert out.returncode == 0
    assert any(line.endswith("!:  Has-job(Thelma, chef)") for line in out.stdout.splitlines())


def test_the_prompt_reads_commands_that_span_lines_and_reports_errors() -> None:
    stdin = io.StringIO(
        "all(x)(Man(x)\n  => Mortal(x)).\nMan(Plato).\nMortal(Plato)?\nP(\n)).\nquit\n"
    )
    out = io.StringIO()
    assert repl(stdin=stdin, out=out) == 0
    text = out.getvalue()
    assert "Mortal(Plato)\n" in text
    assert text.startswith(": all(x)(Man(x)\n")


def test_sneps_with_no_arguments_opens_the_prompt() -> None:
    out = run(stdin="P.\nP?\n")
    assert out.returncode == 0
    assert "\nwff1!:  P\n" in out.stdout


def test_an_unknown_subcommand_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["frobnicate"])
    assert exc.value.code == 2


def test_a_bug_of_the_engine_is_said_in_one_line_with_exit_1_and_no_traceback(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from sneps.inference import Reasoner

    def broken(self: Reasoner, *args: object, **kwargs: object) -> list[object]:
        raise ValueError("something inside went wrong")

    monkeypatch.setattr(Reasoner, "ask", broken)
    monkeypatch.delenv("SNEPS_DEBUG", raising=False)
    f = tmp_path / "q.snepslog"
    f.write_text("Man(Socrates).\nMan(?x)?\n")
    assert main(["run", str(f)]) == 1
    err = capsys.readouterr().err
    assert err == ("sneps: internal error: ValueError: something inside went wrong "
                   "(a bug in sneps; SNEPS_DEBUG=1 shows where)\n")
    monkeypatch.setenv("SNEPS_DEBUG", "1")
    with pytest.raises(ValueError):
        main(["run", str(f)])


def _sneps(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "sneps", *args], input=stdin,
                          capture_output=True, text=True, timeout=120, check=False)


def test_a_term_nested_thousands_deep_is_printed_without_a_traceback(tmp_path: Path) -> None:
    n = 3000
    f = tmp_path / "deep.snepslog"
    f.write_text("P(" + "f(" * n + "a" + ")" * n + ").\nP(?x)?\n", encoding="utf-8")
    done = _sneps("run", str(f))
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    term = "P(" + "f(" * n + "a" + ")" * n + ")"
    assert done.stdout.splitlines()[-1].endswith("!:  " + term)


def test_the_prompt_reports_an_error_at_the_line_it_is_on() -> None:
    done = _sneps(stdin="a.\nb.\nc.\nfoo(.\nd?\n")
    assert "<stdin>:4:5: error:" in done.stderr
    done = _sneps(stdin="a.\nfoo(a,\n b.\n")
    assert "<stdin>:3:3: error:" in done.stderr


def test_nexists_with_more_than_its_total_is_refused_where_it_is_written(tmp_path: Path) -> None:
    f = tmp_path / "bad.snepslog"
    f.write_text("a.\nnexists(1, 2, 1)(x)({P(x)}: {Q(x)}).\n", encoding="utf-8")
    done = _sneps("run", str(f))
    assert done.returncode == 2
    assert f"{f}:2:" in done.stderr and "j <= k" in done.stderr


def test_a_command_too_deeply_nested_is_given_up_on_its_line_and_the_script_goes_on(
    tmp_path: Path,
) -> None:
    plan = 'say("x")'
    for i in range(1000):
        plan = f'snsequence({plan}, say("{i}"))'
    script = tmp_path / "deep.snepslog"
    script.write_text(f'perform say("before")\nperform {plan}\nperform say("after")\n')
    done = _sneps("run", str(script))
    assert done.returncode == 0
    assert done.stdout.splitlines() == ["before", "after"]
    assert f"{script}:2: warning:" in done.stderr and "nested too deeply" in done.stderr


def test_the_prompt_reports_a_command_left_unfinished_at_the_end_of_its_input() -> None:
    done = _sneps(stdin="P(a).\nR(a\n")
    assert "<stdin>:2:4: error: unexpected end of input" in done.stderr


def test_the_prompt_takes_the_trace_and_jsonl_options_of_run() -> None:
    done = _sneps("--trace", stdin="P(a)!\n")
    assert done.returncode == 0 and "; told: P(a)" in done.stdout
    done = _sneps("repl", "--jsonl", stdin="P(a). P(a)?\n")
    assert '{"type": "answer", "line": 1, "query": "P(a)?", "answers": ["P(a)"]}' in done.stdout


def test_a_question_too_deeply_nested_still_gets_its_empty_answer_record(tmp_path: Path) -> None:
    deep = "P(" + "f(" * 3000 + "a" + ")" * 3000 + ")"
    script = tmp_path / "deepq.snepslog"
    script.write_text(f"{deep}?\nQ(b).\nQ(?x)?\n")
    done = _sneps("run", "--jsonl", str(script))
    assert done.returncode == 0, done.stderr
    answers = [line for line in done.stdout.splitlines() if '"type": "answer"' in line]
    assert len(answers) == 2 and '"line": 1' in answers[0] and '"answers": ["Q(b)"]' in answers[1]


# ---- issue 18: the command's usage texts, its version, the prompt's source name


def test_sneps_run_with_no_file_says_its_own_usage_and_what_is_missing(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["run"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: sneps run [-h]")
    assert "sneps run: error: the following arguments are required: FILE" in err
    assert 'interactive prompt ": " run' not in err  # the garbled prog of before


@pytest.mark.parametrize("command", ["run", "repl"])
def test_the_help_of_each_sneps_command_begins_with_its_own_usage_line(
    command: str, capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit) as stop:
        main([command, "--help"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: sneps {command} [-h]")
    assert out.count("usage:") == 1
    assert "--jsonl" in out and "--trace" in out


def test_sneps_version_is_the_installed_distributions(capsys: pytest.CaptureFixture[str]) -> None:
    from importlib.metadata import version

    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out == f"sneps {version('sneps-uxo')}\n"


def test_the_prompt_names_its_source_alike_in_warnings_and_errors(
    capsys: pytest.CaptureFixture[str],
) -> None:
    out = io.StringIO()
    repl(stdin=io.StringIO("^^ (+ 1 2) ^^\nP(a.\n"), out=out)
    err = capsys.readouterr().err.splitlines()
    assert err[0].startswith("<stdin>:1: warning: a Lisp read-eval-print loop")
    assert err[1].startswith("<stdin>:2:4: error: ")


def test_at_the_prompt_a_line_ending_with_a_backslash_waits_for_the_next() -> None:
    out = io.StringIO()
    text = "Tall(Bob).\nlist-asserted-wffs \\\n  default-defaultct\nP(a). ; a note \\\nQ(b).\n"
    assert repl(stdin=io.StringIO(text), out=out) == 0
    printed = [x for x in out.getvalue().splitlines() if x.startswith("wff")]
    assert printed == ["wff1!:  Tall(Bob)", "wff1!:  Tall(Bob)", "wff2!:  P(a)", "wff3!:  Q(b)"]


@pytest.mark.parametrize("text", ["{{}} <=> P.\n", "P <=> {{}}.\n", "{{}} or {{}}.\n"])
def test_a_connective_with_an_empty_side_is_refused_with_its_location_and_exit_2(
    tmp_path: Path, text: str,
) -> None:
    f = write(tmp_path, "empty.snepslog", 'perform say("should not run")\n' + text)
    out = run("run", f)
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.startswith(f"{f}:2:") and ": error: " in out.stderr
    assert "Traceback" not in out.stderr


def test_the_prompt_is_a_star_while_a_contradiction_kept_by_the_user_holds() -> None:
    stdin = io.StringIO("all(x)(Fish(x) => ~Flies(x)).\nFlies(nemo).\nFish(nemo)!\nc\n"
                        "P(a).\nremove-from-context default-defaultct {Flies(nemo)}\nQ(a).\n")
    out = io.StringIO()
    assert repl(stdin=stdin, out=out) == 0
    prompts = [line.split(" ")[0] for line in out.getvalue().splitlines()
               if line[:2] in (": ", "*:")]
    assert prompts == [":", ":", ":", "*:", "*:", ":", ":"]  # the last two: Flies(nemo) gone


def test_at_the_prompt_snebr_asks_again_when_the_answer_is_none_of_its_options() -> None:
    stdin = io.StringIO("br-mode manual\nall(x)(Fish(x) => ~Flies(x)).\nFlies(nemo).\n"
                        "Fish(nemo)!\nx\nr\n9\n1\nFlies(nemo)?\n")
    out = io.StringIO()
    assert repl(stdin=stdin, out=out) == 0
    text = out.getvalue()
    assert "x: not an answer (a, c, r or d)\n=><= " in text
    assert "9: not an answer (a number from 1 to 3)\n=><= " in text
    assert text.rstrip().endswith("wff2!:  Flies(nemo)\n:")


def test_sneps_run_reads_a_symbol_in_any_case_as_one_unless_told_case_sensitive(
    tmp_path: Path,
) -> None:
    f = write(tmp_path, "case.snepslog", "all(x)(man(x) => Mortal(x)).\nMan(socrates).\n"
                                         "mortal(Socrates)?\n")
    folded = run("run", f)
    assert folded.returncode == 0
    assert "Mortal(socrates)\n" in folded.stdout  # each symbol as first written
    kept = run("run", f, "--case-sensitive")
    assert kept.returncode == 0
    assert "Mortal" not in kept.stdout.splitlines()[-1]  # mortal(Socrates) follows from nothing
    assert kept.stdout.splitlines()[:2] == [
        "wff1!:  all(x)(man(x) => Mortal(x))", "wff2!:  Man(socrates)"]


def test_the_prompt_keeps_names_apart_when_told_case_sensitive() -> None:
    said = {flag: [line for line in run(*flag, stdin="P(a).\np(A)?\nP(a)?\n").stdout.splitlines()
                   if line.startswith("wff")] for flag in ((), ("--case-sensitive",))}
    assert said[()] == ["wff1!:  P(a)"] * 3  # told, then the answer to each question
    assert said[("--case-sensitive",)] == ["wff1!:  P(a)"] * 2  # p(A)? has no answer
