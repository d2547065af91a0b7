"""A live picture of the ASCII world, drawn with rich, for ``uxo run --map``.

``render(world)`` returns a rich renderable that draws, on a character grid scaled to the
width it is given (the terminal's, in a ``rich.live.Live``):

- the zones, each filled with its role's mark and labelled with its name at its north-west
  corner (field ``.``, parking ``=``, recharge ``+``, drop-off ``~``, safe ``:``);
- the objects: ``?`` not yet examined, ``X`` a UXO found, ``c`` clutter examined, ``u`` a
  UXO dropped off, ``*`` a UXO destroyed; ``!`` an armed charge;
- the robot ``@``;
- under the grid, a battery bar and the robot's state, and a legend.

North is up. A cell is twice as tall as it is wide, as terminal characters are. Drawing
only reads the world (:meth:`World.peek`), so a ``Live`` may refresh it from its own thread.
"""

from __future__ import annotations

import io
import math
from typing import TYPE_CHECKING

from rich.console import Console, ConsoleOptions, RenderResult
from rich.text import Text

from uxo.world.world import DESTROYED, DROP_OFF, FIELD, World

if TYPE_CHECKING:
    from rich.console import RenderableType

ROLE_MARK = {"field": ".", "parking": "=", "recharge": "+", "drop-off": "~", "safe": ":"}
ROLE_STYLE = {"field": "green", "parking": "blue", "recharge": "yellow", "drop-off": "magenta",
              "safe": "cyan"}
LEGEND = "@ robot  ? unexamined  X UXO  c clutter  u dropped off  * destroyed  ! charge"


class WorldMap:
    """The renderable :func:`render` returns; it sizes itself to the width rich offers."""

    def __init__(self, world: World, max_rows: int = 30, bar_width: int = 10) -> None:
        self.world = world
        self.max_rows = max_rows
        self.bar_width = bar_width

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        yield from self.lines(max(options.max_width, 20))

    def lines(self, width: int) -> list[Text]:
        """The picture as lines of styled text, ``width`` characters wide at most."""
        w = self.world
        b = w.bounds
        cols = width
        sx = max(b.width, 1e-9) / cols
        rows = max(1, min(self.max_rows, math.ceil(b.height / (2 * sx))))
        sy = max(b.height, 1e-9) / rows
        chars = [[" "] * cols for _ in range(rows)]
        styles = [[""] * cols for _ in range(rows)]

        def cell(x: float, y: float) -> tuple[int, int]:
            c = min(max(int((x - b.x0) / sx), 0), cols - 1)
            r = min(max(int((b.y1 - y) / sy), 0), rows - 1)
            return r, c

        def put(x: float, y: float, ch: str, style: str) -> None:
            r, c = cell(x, y)
            chars[r][c] = ch
            styles[r][c] = style

        # the biggest zones first, so that a small one stays visible over a big one
        zones = sorted(w.zones, key=lambda z: -z.area.width * z.area.height)
        boxes = []
        for z in zones:
            r0, c0 = cell(z.area.x0, z.area.y1)
            r1, c1 = cell(z.area.x1, z.area.y0)
            boxes.append((z, r0, c0, c1))
            mark, style = ROLE_MARK.get(z.role, "."), ROLE_STYLE.get(z.role, "")
            for r in range(r0, r1 + 1):
                for c in range(c0, c1 + 1):
                    chars[r][c] = mark
                    styles[r][c] = f"dim {style}"
        for z, r0, c0, c1 in boxes:
            style = ROLE_STYLE.get(z.role, "")
            for i, ch in enumerate(z.name[: max(c1 - c0 + 1, len(z.name))]):
                if c0 + i < cols:
                    chars[r0][c0 + i] = ch
                    styles[r0][c0 + i] = f"bold {style}"
        for o in w.objects:
            if o.where == FIELD:
                if not o.examined:
                    put(*o.at, "?", "bold white")
                elif o.kind == "uxo":
                    put(*o.at, "X", "bold red")
                else:
                    put(*o.at, "c", "dim white")
            elif o.where == DROP_OFF and o.kind == "uxo":
                put(*o.at, "u", "bold magenta")
            elif o.where == DESTROYED:
                put(*o.at, "*", "red")
        for charge in list(w.armed):
            put(*charge.at, "!", "bold red reverse")
        put(*w.peek().at, "@", "bold cyan")

        out: list[Text] = []
        for r in range(rows):
            line = Text()
            run_style, run = styles[r][0], [chars[r][0]]
            for c in range(1, cols):
                if styles[r][c] == run_style:
                    run.append(chars[r][c])
                else:
                    line.append("".join(run), style=run_style or None)
                    run_style, run = styles[r][c], [chars[r][c]]
            line.append("".join(run), style=run_style or None)
            out.append(line)
        out.append(self.status())
        out.append(Text(LEGEND[:width], style="dim"))
        return out

    def status(self) -> Text:
        """``battery [######----] 58/100  charges 3  holding UXO  motors ok  t 412 s``."""
        w = self.world
        spec = w.spec
        robot = w.peek()
        level = robot.battery
        full = round(self.bar_width * level / spec.battery)
        style = "red" if level <= spec.battery_low else "green"
        t = Text("battery [")
        t.append("#" * full, style=style)
        t.append("-" * (self.bar_width - full), style="dim")
        t.append(f"] {level:.0f}/{spec.battery:g}")
        t.append(f"  charges {robot.charges}")
        held = {"uxo": "UXO", "clutter": "object", None: "nothing"}[robot.holding]
        t.append(f"  holding {held}")
        t.append("  motors ok" if robot.motor_ok else "  MOTORS NEED SERVICE",
                 style=None if robot.motor_ok else "bold red")
        t.append(f"  t {w.now:.0f} s")
        return t


def render(world: World, max_rows: int = 30) -> RenderableType:
    """A rich renderable picture of the world now (see the module's documentation)."""
    return WorldMap(world, max_rows=max_rows)


def render_text(world: World, width: int = 80, max_rows: int = 30) -> str:
    """The picture as plain text, ``width`` characters wide (for tests and logs)."""
    console = Console(record=True, width=width, file=io.StringIO(), color_system=None)
    console.print(render(world, max_rows=max_rows))
    return console.export_text()
