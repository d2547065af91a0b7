"""The mind inspector: its model of an event log, its page, its records, its live server.

The model is counted against the log it was built from; the page is loaded in a real browser
(headless Chromium driven by selenium, where both are installed: ``.ci/run`` installs them),
which must show the lanes, bars and decision lines the log implies and, at a cursor, the
beliefs that the log says held.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from functools import cache
from pathlib import Path
from typing import Any, cast

import pytest

from uxo.cli import main
from uxo.report import INSPECTOR_TYPES, LANES, build_model, parse_log, render_page
from uxo.report.live import Hub, WebPage
from uxo.world import builtin_scenario

Records = list[dict[str, Any]]
ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "src" / "uxo" / "scenarios"
RUNS = ("appendix-a-gather", "appendix-a-blowup", "motor-fault")


def _run(name: str, inspect: bool) -> str:
    """The event log of ``uxo run NAME --fast [--inspect]`` (the builtin scenario NAME)."""
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "run.jsonl"
        with contextlib.redirect_stdout(io.StringIO()):
            assert main(["run", str(SCENARIOS / f"{name}.toml"), "--fast", "--events", str(log),
                         *(["--inspect"] if inspect else [])]) == 0
        return log.read_text()


@cache
def log_of(name: str, inspect: bool = True) -> str:
    return _run(name, inspect)


def records_of(name: str, inspect: bool = True) -> Records:
    return parse_log(log_of(name, inspect))


def starts(records: Records) -> int:
    return sum(1 for r in records if r["type"] == "act" and r["phase"] == "start")


def held_after(records: Records, i: int) -> set[str]:
    """The beliefs the log says held after its record ``i``."""
    held: set[str] = set()
    for r in records[: i + 1]:
        if r["type"] == "scene":
            held.update(r["beliefs"])
        elif r["type"] == "belief":
            (held.add if r["op"] == "assert" else held.discard)(r["prop"])
    return held


# ---------------------------------------------------------------------- the records


@pytest.mark.parametrize("name", ["appendix-a-gather", "motor-fault"])
def test_an_inspect_log_is_the_default_log_with_the_inspectors_records_added(name: str) -> None:
    plain = log_of(name, False).splitlines()
    inspected = [line for line in log_of(name).splitlines()
                 if json.loads(line)["type"] not in INSPECTOR_TYPES]
    assert inspected == plain
    assert len(log_of(name).splitlines()) > len(plain)


def test_the_scene_record_has_the_map_and_the_beliefs_held_at_the_start() -> None:
    scene = next(r for r in records_of("appendix-a-gather") if r["type"] == "scene")
    assert [z["name"] for z in scene["zones"]] == ["Z1", "Z2", "Z3", "Z4"]
    assert len(scene["objects"]) == len(builtin_scenario("appendix-a-gather").objects)
    assert "In(Z2)" in scene["beliefs"] and "Role(Z1, field)" in scene["beliefs"]
    assert scene["robot"]["at"] == [150.0, -20.0]


def test_a_pose_record_while_driving_says_where_to_and_till_when() -> None:
    records = records_of("appendix-a-gather")
    goto = next(r for r in records if r["type"] == "pose" and "to" in r)
    arrived = next(r for r in records if r["type"] == "pose" and r["t"] == goto["until"])
    assert arrived["at"] == goto["to"]


class _PublicOnly:
    """A world seen through its public reads alone: a private name is not there."""

    def __init__(self, world: Any) -> None:
        self.world = world

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(f"{name} is private to the World")
        return getattr(self.world, name)


def _inspected(name: str, public_only: bool) -> list[str]:
    from uxo.mission import Mission
    from uxo.report.recorder import InspectorRecorder

    out: list[str] = []
    mission = Mission(builtin_scenario(name), line=lambda kind, text: None)
    recorder = InspectorRecorder(mission, lambda r: out.append(json.dumps(r, sort_keys=True)))
    if public_only:
        recorder.world = cast(Any, _PublicOnly(mission.world))
    recorder.install()
    mission.run(None)
    return out


@pytest.mark.parametrize("name", ["appendix-a-gather", "appendix-a-blowup"])
def test_the_recorder_reads_the_world_through_its_public_reads_alone(name: str) -> None:
    public = _inspected(name, public_only=True)
    assert public == _inspected(name, public_only=False)
    assert any('"to": [' in r for r in public)  # the drives were seen, through World.motion


def test_the_mind_record_says_which_priority_stopped_an_act() -> None:
    records = records_of("appendix-a-gather")
    n = next(i for i, r in enumerate(records) if r["type"] == "decision" and r["stopped"])
    assert records[n]["stopped"] == ["Talk-to(you)"]
    mind = records[n + 1]
    assert mind["type"] == "mind"
    assert mind["stopped_by"] == {"Talk-to(you)": ["Recharge-battery > Talk-to(you)"]}
    assert "Talk-to(you)" in mind["pi"] and "Talk-to(you)" not in mind["sigma"]


def test_a_blast_is_recorded_where_its_charge_was_armed() -> None:
    records = records_of("appendix-a-blowup")
    armed = [r["at"] for r in records if r["type"] == "charge"]
    blasts = [r["at"] for r in records if r["type"] == "blast"]
    assert armed and sorted(armed) == sorted(blasts)


# ---------------------------------------------------------------------- the model


@pytest.mark.parametrize("name", RUNS)
def test_the_model_has_a_lane_per_modality_a_bar_per_start_and_a_line_per_decision(
        name: str) -> None:
    records = records_of(name)
    model = build_model(records)
    modalities = {r.get("modality") or "other" for r in records if r["type"] == "act"}
    assert model["lanes"][:4] == list(LANES)
    assert set(model["lanes"]) == set(LANES) | modalities
    assert len(model["bars"]) == starts(records)
    assert len(model["decisions"]) == sum(1 for r in records if r["type"] == "decision")
    percepts = [m for m in model["marks"] if m[0] == "percept"]
    assert len(percepts) == sum(1 for r in records if r["type"] == "percept")
    assert all(model["lanes"][m[1]] == "perception" for m in percepts)
    assert len(model["lines"]) == sum(1 for r in records
                                      if r["type"] in ("input", "say", "world", "warning"))


def test_a_stopped_act_ends_its_bar_and_its_next_start_is_a_resumption() -> None:
    model = build_model(records_of("appendix-a-gather"))
    talks = [b for b in model["bars"] if b[1] == "Talk-to(you)"]
    assert [b[6] for b in talks] == ["stop", "end"]
    assert [b[7] for b in talks] == [False, True]
    assert [m[0] for m in model["marks"] if m[4] == "Talk-to(you)"] == ["stop", "resume"]


def test_failures_aborts_and_ends_without_their_goal_are_told_apart() -> None:
    log = "\n".join(json.dumps(r) for r in [
        {"t": 0, "type": "act", "act": "Goto(Z1)", "phase": "start", "modality": "locomotion"},
        {"t": 1, "type": "act", "act": "Goto(Z1)", "phase": "fail", "modality": "locomotion",
         "reason": "motor"},
        {"t": 1, "type": "act", "act": "Pick-up", "phase": "start", "modality": "manipulation"},
        {"t": 2, "type": "act", "act": "Pick-up", "phase": "abort", "modality": "manipulation"},
        {"t": 2, "type": "act", "act": "Search", "phase": "start", "modality": "locomotion"},
        {"t": 3, "type": "act", "act": "Search", "phase": "end", "modality": "locomotion",
         "goal": "not achieved"},
        {"t": 3, "type": "act", "act": "Wave", "phase": "start", "modality": "arms"},
    ])
    model = build_model(parse_log(log))
    assert [b[6] for b in model["bars"]] == ["fail", "abort", "nogoal", "open"]
    assert model["lanes"] == [*LANES, "arms"]
    assert [m[0] for m in model["marks"]] == ["fail", "abort"]
    assert model["marks"][0][4] == "Goto(Z1): motor"


def test_a_belief_holds_from_its_assertion_to_its_retraction() -> None:
    records = records_of("appendix-a-gather")
    model = build_model(records)
    for i in (0, len(records) // 3, len(records) // 2, len(records) - 1):
        shown = {b[0] for b in model["beliefs"] if b[1] <= i and (b[2] is None or b[2] > i)}
        assert shown == held_after(records, i)


def test_a_default_log_has_no_map_but_every_lane_bar_and_decision() -> None:
    model = build_model(records_of("appendix-a-gather", inspect=False))
    assert model["scene"] is None and model["poses"] == []
    assert len(model["bars"]) == starts(records_of("appendix-a-gather", inspect=False))
    assert all(d[6] is None and d[5] is None for d in model["decisions"])


def test_a_log_line_that_is_not_a_record_is_refused_with_its_line_and_column(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"t": 0, "type": "input", "text": "Hi."}\n{"t": 1, "type": "say", \n')
    assert main(["report", str(bad)]) == 2
    err = capsys.readouterr().err
    assert re.match(rf"{re.escape(str(bad))}:2:\d+: error: not a JSON record", err)
    assert "Traceback" not in err
    (tmp_path / "nok.jsonl").write_text('{"type": "say"}\n')
    assert main(["report", str(tmp_path / "nok.jsonl")]) == 2
    assert ':1:1: error: a record needs "t"' in capsys.readouterr().err


# ---------------------------------------------------------------------- the page


def test_the_page_is_one_file_that_asks_nothing_of_the_network(tmp_path: Path) -> None:
    log = tmp_path / "run.jsonl"
    log.write_text(log_of("appendix-a-gather"))
    assert main(["report", str(log), "-o", str(tmp_path / "run.html")]) == 0
    page = (tmp_path / "run.html").read_text()
    assert "<script src" not in page and "<link" not in page and "@import" not in page
    assert re.findall(r"https?://[^\"' ]+", page) == ["http://www.w3.org/2000/svg"]
    embedded = re.search(r'<script type="application/json" id="model">(.*?)</script>', page, re.S)
    assert embedded is not None
    assert json.loads(embedded.group(1))["n"] == len(log_of("appendix-a-gather").splitlines())


def test_text_of_the_log_cannot_close_the_pages_script() -> None:
    log = json.dumps({"t": 0, "type": "input", "text": "</script><script>alert(1)</script>"})
    page = render_page(build_model(parse_log(log)))
    # the model's two parts', the live flag's and the script's own
    assert page.count("</script>") == 4


@pytest.mark.slow  # matplotlib's import and first figure (about 3 s)
def test_the_timeline_is_drawn_as_a_picture(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib", reason="the picture needs the 'report' extra (matplotlib)")
    log = tmp_path / "run.jsonl"
    log.write_text(log_of("motor-fault"))
    assert main(["report", str(log), "--png", str(tmp_path / "t.png")]) == 0
    assert (tmp_path / "t.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not (tmp_path / "run.html").exists()


# ---------------------------------------------------------------------- the live server


def _get(url: str, host: str | None = None) -> tuple[int, bytes]:
    req = urllib.request.Request(url, headers={"Host": host} if host else {})
    try:
        with urllib.request.urlopen(req, timeout=5) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as err:
        return err.code, err.read()


def _post(url: str, body: bytes, kind: str = "application/json") -> tuple[int, Any]:
    req = urllib.request.Request(url, data=body, headers={"Content-Type": kind}, method="POST")
    try:
        with urllib.request.urlopen(req, timeout=5) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as err:
        return err.code, err.read()


def test_the_live_server_serves_the_page_and_the_model_and_takes_sentences() -> None:
    hub = Hub("live")
    page = WebPage(hub, 0)
    try:
        assert page.server.server_address[0] == "127.0.0.1"
        status, body = _get(page.url)
        assert status == 200 and b"window.UXO_LIVE = true" in body
        for r in records_of("appendix-a-gather")[:50]:
            hub(r)
        status, body = _get(page.url + "model.json?n=-1")
        assert status == 200 and json.loads(body)["n"] == 50
        assert _get(page.url + "model.json?n=50")[0] == 204
        assert _post(page.url + "tell", json.dumps({"text": "Where are you?"}).encode()) == (
            200, {"ok": True})
        assert hub.inputs.get_nowait() == (True, "Where are you?")
        assert (
            _post(page.url + "tell", b"text=Stop.", "application/x-www-form-urlencoded")[0] == 415
        )
        assert _get(page.url, host="evil.example:80")[0] == 403
        hub.over = True
        status, answer = _post(page.url + "tell", json.dumps({"text": "Stop."}).encode())
        assert status == 400 and b"over" in answer
    finally:
        page.close()


# ---------------------------------------------------------------------- in a browser

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMEDRIVER = shutil.which("chromedriver")


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    """Headless Chromium, driven by selenium (skipped where either is missing)."""
    webdriver = pytest.importorskip("selenium.webdriver",
                                    reason="the browser tests need selenium (pip install selenium)")
    if CHROMIUM is None or CHROMEDRIVER is None:
        pytest.skip("no headless browser here: apt-get install chromium chromium-driver")
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1400,1000"):
        options.add_argument(arg)
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    try:
        yield driver
    finally:
        driver.quit()


def _wait(driver: Any, script: str, seconds: float = 10.0) -> Any:
    end = time.monotonic() + seconds
    while True:
        value = driver.execute_script(script)
        if value or time.monotonic() > end:
            return value
        time.sleep(0.1)


def _count(driver: Any, selector: str) -> int:
    return int(driver.execute_script(f"return document.querySelectorAll({selector!r}).length"))


def _painted(driver: Any) -> dict[str, int]:
    """What the timeline's canvas says it painted: bars, and marks by kind."""
    return {k: int(v) for k, v in driver.execute_script(
        "return {...document.getElementById('timeline-marks').dataset}").items()}


def _a_bar_is_painted_and_found_where_it_is(driver: Any) -> None:
    """The middle of the longest bar: painted in its colour, and the bar under the mouse there."""
    found = driver.execute_script("""
        const M = window.inspector.model(), I = window.inspector;
        let k = 0;
        M.bars.forEach((b, n) => { if ((b[3] ?? M.t_end) - b[2] > (M.bars[k][3] ?? M.t_end)
                                        - M.bars[k][2]) k = n; });
        const b = M.bars[k], t1 = b[3] ?? M.t_end;
        const px = (I.x(b[2]) + I.x(t1)) / 2, py = 22 + b[0] * 24 + 7;
        const c = document.getElementById('timeline-marks'), r = c.width / c.clientWidth;
        const d = c.getContext('2d').getImageData(Math.round(px * r), Math.round(py * r), 1, 1);
        const want = getComputedStyle(document.documentElement)
          .getPropertyValue('--' + (b[6] === 'end' ? 'done' : b[6])).trim();
        return [k, I.barAt(px, py), [...d.data].slice(0, 3), want, px, py, b[1]];""")
    k, hit, rgb, want, px, py, act = found
    assert hit == k
    assert "#" + "".join(f"{v:02x}" for v in rgb) == want.lower()
    # the mouse over it: what it is, in the tip
    from selenium.webdriver.common.action_chains import ActionChains

    svg = driver.find_element("css selector", "#timeline")
    ActionChains(driver).move_to_element_with_offset(
        svg, int(px - svg.size["width"] / 2), int(py - svg.size["height"] / 2)).perform()
    assert driver.find_element("css selector", "#tip").text.startswith(f"{act} (")


def _model_in_page(driver: Any) -> Any:
    """The model as the page's script rebuilt it from the page's compact form."""
    return json.loads(driver.execute_script("return JSON.stringify(window.inspector.model())"))


def _beliefs_shown(driver: Any) -> set[str]:
    texts = driver.execute_script(
        "return [...document.querySelectorAll('#beliefs li:not(.empty), #policies li:not(.empty)')]"
        ".map(li => li.firstChild.textContent)")
    return set(texts)


@pytest.mark.slow  # a real browser loads three pages (about 5 s)
def test_the_page_of_each_appendix_a_run_and_a_fault_shows_what_its_log_implies(
        browser: Any, tmp_path: Path) -> None:
    for name in RUNS:
        records = records_of(name)
        log = tmp_path / f"{name}.jsonl"
        log.write_text(log_of(name))
        page = tmp_path / f"{name}.html"
        assert main(["report", str(log), "-o", str(page)]) == 0
        browser.get(page.as_uri())
        assert _wait(browser, "return window.inspector && window.inspector.ready")
        assert _model_in_page(browser) == json.loads(json.dumps(build_model(records, log.name)))
        modalities = {r.get("modality") or "other" for r in records if r["type"] == "act"}
        assert _count(browser, "#timeline .lane") == len(set(LANES) | modalities)
        painted = _painted(browser)
        assert painted["bars"] == starts(records)
        assert _count(browser, "#timeline line.decision") == sum(
            1 for r in records if r["type"] == "decision")
        assert painted["percept"] == sum(1 for r in records if r["type"] == "percept")
        assert painted["stop"] == sum(
            1 for r in records if r["type"] == "act" and r["phase"] == "stop")
        _a_bar_is_painted_and_found_where_it_is(browser)
        assert _count(browser, "#map-view .zone") == 4
        # the cursor on a line of the transcript: the beliefs of the log at that record
        lines = browser.find_elements("css selector", "#lines .line")
        line = lines[len(lines) // 2]
        line.click()
        i = int(line.get_attribute("data-i"))
        assert browser.execute_script("return window.inspector.cursor()") == i
        assert "current" in line.get_attribute("class")
        assert _beliefs_shown(browser) == held_after(records, i)
        # the cursor on the timeline, at the first decision that stopped an act
        stop = next((n for n, r in enumerate(records)
                     if r["type"] == "decision" and r["stopped"]), None)
        if stop is not None:
            svg = browser.find_element("css selector", "#timeline")
            decision = browser.find_element(
                "css selector", f'#timeline line.decision[data-i="{stop}"]'
            )
            from selenium.webdriver.common.action_chains import ActionChains

            x = float(decision.get_attribute("x1")) - svg.size["width"] / 2
            ActionChains(browser).move_to_element_with_offset(svg, int(x) + 1, 0).click().perform()
            cursor = browser.execute_script("return window.inspector.cursor()")
            assert records[cursor]["t"] == pytest.approx(records[stop]["t"], abs=2.0)
            browser.execute_script(f"window.inspector.setCursor({stop + 1})")
            why = browser.find_element("css selector", "#why-stopped").text
            assert all(s in why for s in records[stop]["stopped"]) and " > " in why
            assert _beliefs_shown(browser) == held_after(records, stop + 1)
        browser.save_screenshot(str(tmp_path / f"{name}.png"))
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000


@pytest.mark.slow  # a mission paced in real time, watched in a browser (about 8 s)
def test_the_live_page_follows_a_running_mission_and_answers_what_it_is_told(
        browser: Any, tmp_path: Path) -> None:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "uxo", "run", str(SCENARIOS / "appendix-a-gather.toml"),
         "--web", "0", "--speed", "50", "--events", str(tmp_path / "live.jsonl")],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    try:
        assert proc.stderr is not None
        line = proc.stderr.readline()
        url = re.search(r"http://127\.0\.0\.1:\d+/", line)
        assert url is not None, line
        browser.get(url.group(0))
        assert _wait(browser, "return window.inspector && window.inspector.model() && "
                              "(window.inspector.model().bars || []).length > 0 && "
                              "window.inspector.drawn() !== null")
        first = _painted(browser)["bars"]
        assert _count(browser, "#map-view .zone") == 4
        box = browser.find_element("css selector", "#say")
        box.send_keys("Where are you?\n")
        assert _wait(browser, "return [...document.querySelectorAll('#lines .voice-input')]"
                              ".some(e => e.textContent.includes('Where are you?'))")
        assert _wait(browser, "return /I am /.test(document.getElementById('answers').textContent)")
        assert _wait(
            browser,
            f"return Number(document.getElementById('timeline-marks').dataset.bars) > {first}",
            seconds=20,
        )
        browser.save_screenshot(str(tmp_path / "live.png"))
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@pytest.mark.slow  # a mission paced at its real speed, watched in a browser (about 5 s)
def test_a_sentence_told_in_the_page_of_a_run_is_heard_at_once_not_at_the_next_event(
        browser: Any, tmp_path: Path) -> None:
    # at --speed 1 the robot's first drive (to Z1) takes 25 real seconds with no world event
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "uxo", "run", str(SCENARIOS / "appendix-a-gather.toml"),
         "--web", "0", "--speed", "1"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    try:
        assert proc.stderr is not None
        line = proc.stderr.readline()
        url = re.search(r"http://127\.0\.0\.1:\d+/", line)
        assert url is not None, line
        browser.get(url.group(0))
        assert _wait(browser, "return window.inspector && window.inspector.model() && "
                              "(window.inspector.model().bars || []).length > 0 && "
                              "window.inspector.drawn() !== null")
        told = time.monotonic()
        browser.find_element("css selector", "#say").send_keys("Where are you?\n")
        answered = ("const L = window.inspector.model().lines;"
                    "const k = L.findIndex(l => l[2] === 'input' && l[3].includes('Where are'));"
                    "return k >= 0 && L.slice(k + 1).some(l => l[2] === 'agent');")
        assert _wait(browser, answered, seconds=6.0), "not heard and answered within 6 s"
        waited = time.monotonic() - told
        lines = browser.execute_script("return window.inspector.model().lines")
        asked = next(x for x in lines if x[2] == "input" and "Where are you?" in x[3])
        assert "I am " in browser.find_element("css selector", "#answers").text
        # heard while still driving, a few simulated seconds in, not at the arrival (t = 25)
        assert 0.0 < asked[1] < 20.0, (waited, asked)
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _big_mission_page(n_objects: int) -> tuple[str, dict[str, Any]]:
    """The page (and model) of "Clear the field." on a generated field, with --inspect's records."""
    from uxo.mission import Mission
    from uxo.report.recorder import InspectorRecorder
    from uxo.world.generate import generate_field

    out: list[str] = []
    sink = lambda r: out.append(json.dumps(r))  # noqa: E731 (the mission's and the recorder's)
    mission = Mission(generate_field(n_objects), line=lambda kind, text: None, events=sink)
    InspectorRecorder(mission, sink).install()
    mission.run(["Clear the field."])
    model = build_model(parse_log("\n".join(out)), title=f"{n_objects} objects")
    return render_page(model), model


FIRST_DRAW_MS = 1000.0
"""The bound on opening the page of a 1,000-object mission: the issue's "under 1 s".

Measured as the best of three loads, or of up to five while none is under the bound (the
page's own clock, from the navigation's start to the first task after the animation frame
that shows the timeline and the map): on this 2-core machine shared with other test suites,
a load's wall time is the page's work plus the time the neighbours had the cores, and the
best load is the page's. It takes 0.15 to 0.5 s at a load average of 3 to 4.5, about 1 s
with the browser's CPU slowed four times (docs/inspector.md); the page before took 6,450
elements and, slowed four times, 1.7 to 3.9 s.
"""


@pytest.mark.slow  # a 1,000-object mission (about 8 s of CPU), then three to five loads of its page
def test_the_page_of_a_1000_object_mission_draws_its_timeline_and_map_in_under_a_second(
        browser: Any, tmp_path: Path) -> None:
    html, model = _big_mission_page(1000)
    assert model["n"] > 30_000 and len(model["bars"]) > 2_000
    page = tmp_path / "big.html"
    page.write_text(html, encoding="utf-8")
    painted: list[float] = []
    while len(painted) < 5 and (len(painted) < 3 or min(painted) >= FIRST_DRAW_MS):
        browser.get("about:blank")
        browser.get(page.as_uri())
        assert _wait(browser, "return window.inspector && window.inspector.ready", seconds=60)
        # the page's elements do not grow with the run (the timeline's and the map's thousands
        # of marks are painted): a load-independent measure of what the first draw costs
        assert browser.execute_script("return document.getElementsByTagName('*').length") < 1000
        timing = browser.execute_script("return window.inspector.timing")
        assert timing["first"] <= timing["painted"] <= timing["ready"]
        painted.append(timing["painted"])
    assert _model_in_page(browser) == json.loads(json.dumps(model))  # its compact form, lossless
    # what the first draw painted: every bar, every object still on the ground or dropped
    assert _painted(browser)["bars"] == len(model["bars"])
    on_map = int(browser.execute_script(
        "return Number(document.getElementById('map-marks').dataset.objects)"))
    assert 0 < on_map <= 1000
    assert min(painted) < FIRST_DRAW_MS, painted
