"""``python -m sneps.conformance``: reading and scoring SNePS 2.8 transcripts.

Reading SNePS 2.8 transcripts and demo files, comparing printed terms, and scoring ``sneps`` against
them. The transcript snippets here are written for these tests in the form SNePS 2.8 prints (banner,
``: `` prompts, ``CPU time`` lines).
"""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from sneps import conformance as conf

SAMPLE = Path(__file__).resolve().parents[2] / "shared" / "sneps28"

BANNER = """
   Welcome to a logic interface

Type `copyright' for detailed copyright information.

"""


def transcript(*outputs: str) -> str:
    """A transcript in SNePS 2.8's form.

    The banner, then each output after a prompt, ended by a CPU time line, then the final prompt.
    """
    body = "".join(f": {out}\n\n CPU time : 0.00 \n\n" for out in outputs)
    return BANNER + body + ": "


# ----------------------------------------------------------------------------- transcripts


def test_a_transcript_is_cut_into_one_chunk_a_command_after_the_banner() -> None:
    text = transcript("Knowledge Base Cleared\n", "\n\n  WFF1!:  OWL(HOOTY)    \n")
    chunks = conf.parse_transcript(text)
    assert len(chunks) == 2
    assert chunks[0].text.strip() == "Knowledge Base Cleared"
    assert "Welcome" not in chunks[0].text
    assert [w.term for w in conf.parse_output_lines(chunks[1].text).wffs] == ["OWL(HOOTY)"]


def test_a_transcript_without_cpu_time_lines_is_cut_at_its_prompts() -> None:
    text = BANNER + ": \n  WFF1!:  OWL(HOOTY)\n: \n\n: \nhoot\n: "
    chunks = conf.parse_transcript(text)
    assert [conf.parse_output_lines(c.text).show() for c in chunks] == [
        "OWL(HOOTY)", "(nothing)", "says 'hoot'"
    ]


def test_a_question_with_no_answer_prints_nothing() -> None:
    chunk = conf.parse_transcript(transcript("\n\n"))[0]
    printed = conf.parse_output_lines(chunk.text)
    assert printed.wffs == [] and printed.lines == []


def test_an_expert_mode_wff_line_gives_its_number_mark_term_and_support() -> None:
    w = conf.parse_wff_line("  WFF12!:  FLIES(TWEETY)  {<DER,{WFF3,WFF7}>,<HYP,{WFF12}>}  ")
    assert w == conf.Wff("FLIES(TWEETY)", 12, True, "{<DER,{WFF3,WFF7}>,<HYP,{WFF12}>}")
    unasserted = conf.parse_wff_line("  wff2:   all(x)(Owl(x) => Bird(x))    ")
    assert unasserted is not None and not unasserted.asserted and unasserted.support == ""
    assert conf.parse_wff_line("Hello there") is None


def test_lines_that_are_not_wffs_are_what_acts_printed_in_order() -> None:
    printed = conf.parse_output_lines("\nGood   morning\n  WFF4!:  AWAKE(AL)\nbye\n")
    assert printed.lines == ["Good morning", "bye"]
    assert [w.number for w in printed.wffs] == [4]


def test_warnings_and_lisp_echoes_are_not_act_output() -> None:
    text = "WARNING: redefining F\n   *** a node is odd ***\n--> \nNIL\n-->\n"
    assert conf.parse_output_lines(text).lines == ["NIL"]
    assert conf.parse_output_lines("WARNING: x\n   *** odd ***\n--> \n").lines == []


def test_a_belief_revision_dialogue_counts_its_prompts_and_keeps_only_what_follows() -> None:
    out = (
        "\n  A contradiction was detected within context DEFAULT.\n"
        "      WFF3!:  WET(ROAD)  {<HYP,{WFF3}>}\n"
        "  (please type a, c, r or d)\n=><= \n 1 :   WFF1!:  DRY(ROAD)\n\n=><= \n\n"
        "  WFF3!:  WET(ROAD)  {<HYP,{WFF3}>}\n"
    )
    chunk = conf.parse_transcript(transcript(out))[0]
    assert chunk.prompts == 2
    printed = conf.parse_output_lines(chunk.text)
    assert printed.contradiction and printed.lines == []
    assert [w.term for w in printed.wffs] == ["WET(ROAD)"]


# ----------------------------------------------------------------------------- demo files


def test_a_demo_is_cut_into_commands_as_snepslog_reads_them() -> None:
    demo = (
        ";;; a comment\n"
        "set-mode-1\n"
        "all(x)(Owl(x)\n"
        "   => Bird(x)).   ; a rule over two lines\n"
        "Owl(Hooty). Owl(Ann)!\n"
        "^^\n(setf *x* 1) ; lisp\n^^\n"
        "perform say(\"a; b\",\n   \"c\")\n"
        "ask Bird(?x)?\n"
        "Bird(Hooty)?(1 0)\n"
        "list-asserted-wffs\n"
    )
    got = [(c.line, c.kind, c.keyword, c.punctuation) for c in conf.split_demo(demo)]
    assert got == [
        (2, "keyword", "set-mode-1", ""),
        (3, "wff", "", "."),
        (5, "wff", "", "."),
        (5, "wff", "", "!"),
        (6, "lisp", "^^", ""),
        (9, "keyword", "perform", ""),
        (11, "keyword", "ask", "?"),
        (12, "wff", "", "?(1 0)"),
        (13, "keyword", "list-asserted-wffs", ""),
    ]
    cats = [c.category for c in conf.split_demo(demo)]
    assert cats == ["other", "other", "other", "forward", "other", "act", "question",
                    "question", "listing"]


def test_a_wff_name_bang_or_a_decimal_point_does_not_end_a_command() -> None:
    cmds = conf.split_demo("Weight(wff1!, 1.5) and Heavy(wff1)?\nOwl(a).\n")
    assert [(c.line, c.text) for c in cmds] == [
        (1, "Weight(wff1!, 1.5) and Heavy(wff1)?"), (2, "Owl(a).")
    ]


def test_the_lines_a_question_to_the_user_takes_are_not_commands() -> None:
    demo = "Wet(road).\nDry(road).\na\n1\nlist-asserted-wffs\n"
    cmds = conf.split_demo(demo, [0, 2, 0])
    assert [(c.line, c.kind) for c in cmds] == [
        (1, "wff"), (2, "wff"), (3, "answer"), (4, "answer"), (5, "keyword")
    ]


# ----------------------------------------------------------------------------- terms


@pytest.mark.parametrize(
    ("sneps28", "ours"),
    [
        ("ROBIN() and ADULT()", "and{adult(), robin()}"),
        ("all(M)({WORK(M)} v=> {ATTENDS(M,JOHN),ATTENDS(M,PETER)})",
         "all(m)(work(m) => {attends(m, Peter), attends(m, John)})"),
        ("{~NESTLING(),ROBIN()} &=> {LAYSEGGS()}", "{robin(), ~nestling()} &=> laysEggs()"),
        ("IS(|Stu|,HERE)", 'Is("Stu", here)'),
        ("all(X)(PIRATE(X) => (~EDUCATED(X)))", "all(x)(Pirate(x) => ~Educated(x))"),
        ("IN(M2,AFTERNOON) <=> IN(M1,MORNING)", "iff{in(m1, morning), in(m2, afternoon)}"),
        ("nexists(|1|,|1|,|4|)(P)[{PERSON(P)}:{HASJOB(P,J)}]",
         "nexists(1, 1, 4)(p)({Person(p)}: {hasJob(p, j)})"),
        ("PERSON({PETE,STEVE})", "Person({Steve, Pete})"),
        ("xor{SOCIAL(M),WORK(M)}", "xor{work(m), social(m)}"),
    ],
)
def test_the_same_term_printed_two_ways_is_one_term(sneps28: str, ours: str) -> None:
    assert conf.canonical_term(sneps28) == conf.canonical_term(ours)


@pytest.mark.parametrize(
    ("a", "b"),
    [
        ("P(A,B)", "P(B,A)"),
        ("{A(),B()} &=> {C()}", "{A(),B()} v=> {C()}"),
        ("~P(A)", "P(A)"),
        ("P(A) and Q(A)", "P(A) or Q(A)"),
    ],
)
def test_different_terms_stay_different(a: str, b: str) -> None:
    assert conf.canonical_term(a) != conf.canonical_term(b)


def test_a_term_that_cannot_be_read_is_compared_as_written_without_spaces_or_case() -> None:
    assert conf.canonical_term("((P ") == conf.canonical_term("((p")
    assert conf.canonical_term("((P ") != conf.canonical_term("((q")


# ----------------------------------------------------------------------------- scoring


def write_pair(folder: Path, name: str, demo: str, out: str) -> None:
    (folder / "demos").mkdir(exist_ok=True)
    (folder / "transcripts").mkdir(exist_ok=True)
    (folder / "demos" / f"{name}.snlog").write_text(demo)
    (folder / "transcripts" / f"{name}.out").write_text(out)


def run_tool(*args: str) -> str:
    buf = io.StringIO()
    assert conf.main(list(args), out=buf) == 0
    return buf.getvalue()


def test_a_demo_answered_as_its_transcript_says_agrees(tmp_path: Path) -> None:
    demo = "owl(hooty).\nall(x)(owl(x) => bird(x)).\nbird(hooty)?\nbird(ann)?\n"
    out = transcript(
        "\n  WFF1!:  OWL(HOOTY)\n", "\n  WFF2!:  all(X)(OWL(X) => BIRD(X))\n",
        "\n  WFF3!:  BIRD(HOOTY)\n", "\n\n",
    )
    write_pair(tmp_path, "owls", demo, out)
    text = run_tool(str(tmp_path))
    assert "owls.snlog: 2/2 questions agree" in text
    assert "\n2/2 questions agree\n" in text


def test_a_wrong_answer_is_shown_with_both_sides_under_v(tmp_path: Path) -> None:
    demo = "owl(hooty).\nbird(hooty)?\n"
    out = transcript("\n  WFF1!:  OWL(HOOTY)\n", "\n  WFF2!:  BIRD(HOOTY)  {<DER,{WFF1}>}\n")
    write_pair(tmp_path, "owls", demo, out)
    text = run_tool(str(tmp_path), "-v")
    assert "0/1 questions agree" in text
    assert "line 2 (question): bird(hooty)?" in text
    assert "SNePS 2.8: BIRD(HOOTY)" in text and "sneps:     (nothing)" in text


def test_a_file_sneps_cannot_parse_disagrees_on_every_question(tmp_path: Path) -> None:
    demo = "owl(hooty).\nowl(hooty)?\nthis is ( not snepslog\nowl(ann)?\n"
    out = transcript("\n  WFF1!:  OWL(HOOTY)\n", "\n  WFF1!:  OWL(HOOTY)\n", "\n", "\n")
    write_pair(tmp_path, "bad", demo, out)
    text = run_tool(str(tmp_path))
    assert "bad.snlog: 0/1 questions agree" in text
    assert "error" in text


def test_what_an_act_says_is_compared_in_order(tmp_path: Path) -> None:
    demo = "perform say(\"one\")\nperform snsequence(say(\"a\"), say(\"b\"))\n"
    out = transcript("\none\n", "\nb\na\n")
    write_pair(tmp_path, "acts", demo, out)
    text = run_tool(str(tmp_path), "-v")
    assert "(act outputs 1/2" in text
    assert "line 2 (act)" in text


def test_an_absent_folder_is_skipped_and_exits_zero(tmp_path: Path) -> None:
    assert run_tool(str(tmp_path / "nowhere")).startswith("skipped:")


@pytest.mark.skipif(not (SAMPLE / "demos").is_dir(), reason="no ../shared/sneps28 beside the repo")
def test_the_tool_scores_the_sample_of_sneps_2_8_demos() -> None:
    text = run_tool(str(SAMPLE))
    lines = text.splitlines()
    totals = [ln for ln in lines if ln.endswith(" questions agree") and "/" in ln.split()[0]]
    assert totals, text
    k, n = map(int, totals[-1].split()[0].split("/"))
    assert n > 0 and 0 <= k <= n
    assert "note:" not in text  # every demo lines up with its transcript, one command a chunk


def test_a_symbol_sneps_2_8_says_in_capitals_agrees_in_any_case_and_a_string_only_as_written(
    tmp_path: Path,
) -> None:
    # SNePS 2.8's reader read Bill as BILL, and its say prints it so; "Hello" stays a string
    demo = ('perform say("Hello", Bill)\nperform say("hello", Bill)\n'
            'perform do-all({say("Hi", Ann), say("Ho", Bob)})\n')
    out = transcript("\nHello BILL\n", "\nHello BILL\n", "\nHo BOB\nHi ANN\n")
    write_pair(tmp_path, "case", demo, out)
    text = run_tool(str(tmp_path), "-v")
    assert "(act outputs 2/3" in text
    assert "line 2 (act)" in text
