"""The Jobs Puzzle (Wos et al. 1984): SNePS 2.8 finds each person's two jobs."""

from __future__ import annotations

from pathlib import Path

from conftest import Runner

EXAMPLE = Path(__file__).parent.parent / "examples" / "jobs-puzzle.snepslog"
SOLUTION = {
    "Roberta": ["guard", "teacher"],
    "Thelma": ["boxer", "chef"],
    "Steve": ["nurse", "police-officer"],
    "Pete": ["actor", "clerk"],
}


def holders(answers: list[str], person: str) -> list[str]:
    prefix = f"Has-job({person}, "
    return sorted(a[len(prefix):-1] for a in answers if a.startswith(prefix))


def test_the_jobs_puzzle_gives_each_person_exactly_their_two_jobs(kb: Runner) -> None:
    records = kb(EXAMPLE.read_text())
    answers = [r for r in records if r.type == "answer"]
    assert len(answers) == 4
    for person, record in zip(SOLUTION, answers, strict=True):
        assert holders(record.answers or [], person) == SOLUTION[person]
        negatives = [a for a in record.answers or [] if a.startswith("~")]
        assert len(negatives) == 6
    assert kb.warnings() == []


def test_the_jobs_puzzle_is_solved_by_forward_inference_too(kb: Runner) -> None:
    text = EXAMPLE.read_text().split("; Who holds which job?")[0]
    facts = [line for line in text.splitlines() if line and not line.startswith((";", "all"))]
    rules = [line for line in text.splitlines() if line.startswith("all")]
    kb("\n".join(rules))
    kb("\n".join(f[:-1] + "!" for f in facts))
    for person, jobs in SOLUTION.items():
        found = kb.ask(f"Has-job({person}, ?j)??")
        assert holders(found, person) == jobs


def test_a_question_about_one_job_finds_its_only_holder(kb: Runner) -> None:
    kb(EXAMPLE.read_text().split("; Who holds which job?")[0])
    assert kb.ask("Has-job(?who, boxer)?")[0] == "Has-job(Thelma, boxer)"
