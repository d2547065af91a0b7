"""Running a whole mission in a test: the transcript's lines and the event log's records."""

from __future__ import annotations

import io
import json
from typing import Any

from uxo.cli import Transcript
from uxo.mission import Mission
from uxo.world import Scenario, builtin_scenario

Events = list[dict[str, Any]]


def run(scenario: Scenario | str) -> tuple[list[str], Events]:
    """Run ``scenario`` (or the builtin scenario of that name) to its end."""
    sc = builtin_scenario(scenario) if isinstance(scenario, str) else scenario
    out, events = io.StringIO(), io.StringIO()
    Mission(sc, line=Transcript(out), events=events).run()
    return out.getvalue().splitlines(), [json.loads(x) for x in events.getvalue().splitlines()]
