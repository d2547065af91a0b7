"""The timeline as a picture (``uxo report LOG --png FILE.png``), with matplotlib.

matplotlib is an optional extra (``pip install 'sneps-uxo[report]'``); without it,
:func:`write_png` raises :class:`ImportError` with what to install.
"""

from __future__ import annotations

from typing import Any

__all__ = ["COLOURS", "write_png"]

COLOURS = {"end": "#5b7fa6", "stop": "#e08a1e", "fail": "#c62828", "abort": "#7b3fa0",
           "nogoal": "#9e9e9e", "open": "#2e8b57"}
"""The colours of the bars, by how the act ended (as on the page)."""


def write_png(model: dict[str, Any], out: str, width: float = 12.0) -> None:
    """Draw ``model``'s timeline (lanes, bars, percepts, commands, decisions) into ``out``."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as err:
        raise ImportError("the timeline picture needs matplotlib: pip install "
                          "'sneps-uxo[report]'") from err
    lanes: list[str] = model["lanes"]
    n = len(lanes)
    t_end = max(float(model["t_end"]), 1e-9)
    fig, ax = plt.subplots(figsize=(width, 0.5 * n + 1.2), dpi=120)
    by_how: dict[str, list[tuple[float, float]]] = {}
    rows: dict[str, list[tuple[float, float]]] = {}
    for lane, _act, t0, t1, _i0, _i1, how, _resumed in model["bars"]:
        end = t_end if t1 is None else t1
        y = n - 1 - lane
        by_how.setdefault(how, []).append((t0, max(end - t0, t_end / 2000)))
        rows.setdefault(how, []).append((y - 0.35, 0.7))
    for how, spans in by_how.items():
        for (t0, w), (y, h) in zip(spans, rows[how], strict=True):
            ax.broken_barh([(t0, w)], (y, h), facecolors=COLOURS.get(how, "#888"),
                           edgecolor="none")
    percept_lane = lanes.index("perception") if "perception" in lanes else None
    xs = [m[2] for m in model["marks"] if m[0] == "percept"]
    if xs and percept_lane is not None:
        ax.plot(xs, [n - 1 - percept_lane] * len(xs), "o", ms=3, color="#0a8f8f")
    told = [m[2] for m in model["marks"] if m[0] == "input"]
    if told:
        ax.plot(told, [n - 0.4] * len(told), "v", ms=6, color="#111")
    for d in model["decisions"]:
        ax.axvline(d[0], color="#8a2be2", lw=0.6, ls="--", alpha=0.6)
    ax.set_yticks(range(n), list(reversed(lanes)))
    ax.set_xlim(0, t_end)
    ax.set_ylim(-0.6, n - 0.1)
    ax.set_xlabel("simulated time (s)")
    title = model.get("title") or ""
    end = model.get("end") or {}
    ax.set_title(f"{title}  ({end.get('status', 'no end')}; {len(model['bars'])} acts, "
                 f"{len(model['decisions'])} decisions)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
