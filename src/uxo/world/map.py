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
from collections.abc import Iterable
from typing import TYPE_CHECKING

from rich.console import Console, ConsoleOptions, RenderResult
from rich.text import Text

from uxo.world.geometry import Rect
from uxo.world.spec import Zone
from uxo.world.world import DESTROYED, DROP_OFF, FIELD, World, WorldObject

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
        sx = max(b.width, 1e-9) / width
        rows = max(1, min(self.max_rows, math.ceil(b.height / (2 * sx))))
        canvas = _Canvas(b, width, rows)
        canvas.zones(w.zones)
        for o in w.objects:
            mark = _object_mark(o)
            if mark is not None:
                canvas.put(*o.at, *mark)
        for charge in list(w.armed):
            canvas.put(*charge.at, "!", "bold red reverse")
        canvas.put(*w.peek().at, "@", "bold cyan")
        out = canvas.text()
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


def _object_mark(o: WorldObject) -> tuple[str, str] | None:
    """The character and style an object is drawn with where it lies, or ``None``."""
    if o.where == FIELD:
        if not o.examined:
            return "?", "bold white"
        return ("X", "bold red") if o.kind == "uxo" else ("c", "dim white")
    if o.where == DROP_OFF and o.kind == "uxo":
        return "u", "bold magenta"
    if o.where == DESTROYED:
        return "*", "red"
    return None


class _Canvas:
    """A grid of characters and styles over the rectangle ``b`` of the world."""

    def __init__(self, b: Rect, cols: int, rows: int) -> None:
        self.b, self.cols, self.rows = b, cols, rows
        self.sx = max(b.width, 1e-9) / cols
        self.sy = max(b.height, 1e-9) / rows
        self.chars = [[" "] * cols for _ in range(rows)]
        self.styles = [[""] * cols for _ in range(rows)]

    def cell(self, x: float, y: float) -> tuple[int, int]:
        """The row and column of the point ``(x, y)``."""
        c = min(max(int((x - self.b.x0) / self.sx), 0), self.cols - 1)
        r = min(max(int((self.b.y1 - y) / self.sy), 0), self.rows - 1)
        return r, c

    def put(self, x: float, y: float, ch: str, style: str) -> None:
        """Draw ``ch`` at the point ``(x, y)``."""
        r, c = self.cell(x, y)
        self.chars[r][c] = ch
        self.styles[r][c] = style

    def zones(self, zones: Iterable[Zone]) -> None:
        """Fill each zone with its role's mark, then write its name at its top left.

        The biggest zones first, so that a small one stays visible over a big one.
        """
        boxes = []
        for z in sorted(zones, key=lambda z: -z.area.width * z.area.height):
            r0, c0 = self.cell(z.area.x0, z.area.y1)
            r1, c1 = self.cell(z.area.x1, z.area.y0)
            boxes.append((z, r0, c0, c1))
            mark, style = ROLE_MARK.get(z.role, "."), ROLE_STYLE.get(z.role, "")
            for r in range(r0, r1 + 1):
                for c in range(c0, c1 + 1):
                    self.chars[r][c] = mark
                    self.styles[r][c] = f"dim {style}"
        for z, r0, c0, c1 in boxes:
            style = ROLE_STYLE.get(z.role, "")
            for i, ch in enumerate(z.name[: max(c1 - c0 + 1, len(z.name))]):
                if c0 + i < self.cols:
                    self.chars[r0][c0 + i] = ch
                    self.styles[r0][c0 + i] = f"bold {style}"

    def text(self) -> list[Text]:
        """The grid as lines of styled text, a run of one style at a time."""
        out: list[Text] = []
        for chars, styles in zip(self.chars, self.styles, strict=True):
            line = Text()
            run_style, run = styles[0], [chars[0]]
            for ch, style in zip(chars[1:], styles[1:], strict=True):
                if style == run_style:
                    run.append(ch)
                else:
                    line.append("".join(run), style=run_style or None)
                    run_style, run = style, [ch]
            line.append("".join(run), style=run_style or None)
            out.append(line)
        return out
