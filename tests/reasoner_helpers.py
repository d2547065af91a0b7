"""What the reasoner's tests share: counting the agendas a reasoner drains."""

from __future__ import annotations

from typing import Any

from sneps.inference import Reasoner


def counting_drains(r: Reasoner) -> list[int]:
    """Count the agendas ``r`` drains (each backward inference drains one)."""
    n = [0]
    drain = r._drain

    def counted(q: Any) -> None:
        n[0] += 1
        drain(q)

    r._drain = counted  # type: ignore[method-assign]
    return n
