"""Plane geometry of the ASCII world: points, axis-aligned rectangles, headings.

Coordinates are metres, ``x`` to the east and ``y`` to the north. Headings are degrees
counter-clockwise from east (0 = east, 90 = north), always kept in ``[0, 360)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

Point = tuple[float, float]

EPS = 1e-9


def distance(p: Point, q: Point) -> float:
    """The Euclidean distance between two points."""
    return math.hypot(q[0] - p[0], q[1] - p[1])


def segment_distance(c: Point, p: Point, q: Point) -> float:
    """The distance from ``c`` to the nearest point of the segment from ``p`` to ``q``."""
    dx, dy = q[0] - p[0], q[1] - p[1]
    length2 = dx * dx + dy * dy
    if length2 == 0.0:
        return distance(c, p)
    t = max(0.0, min(1.0, ((c[0] - p[0]) * dx + (c[1] - p[1]) * dy) / length2))
    return distance(c, (p[0] + t * dx, p[1] + t * dy))


def heading_to(p: Point, q: Point) -> float:
    """The heading (degrees in ``[0, 360)``) from ``p`` towards ``q``; 0 if they coincide."""
    if p == q:
        return 0.0
    return math.degrees(math.atan2(q[1] - p[1], q[0] - p[0])) % 360.0


def turn_between(h_from: float, h_to: float) -> float:
    """The signed smallest turn (degrees in ``(-180, 180]``) from one heading to another."""
    d = (h_to - h_from) % 360.0
    return d - 360.0 if d > 180.0 else d


def along(p: Point, q: Point, t: float) -> Point:
    """The point a fraction ``t`` of the way from ``p`` to ``q``."""
    return (p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t)


def short_of(p: Point, q: Point, gap: float) -> Point:
    """The point on the segment from ``p`` to ``q`` that stops ``gap`` short of ``q``.

    If ``p`` is already within ``gap`` of ``q`` it is ``p`` itself.
    """
    d = distance(p, q)
    if d <= gap:
        return p
    return along(p, q, (d - gap) / d)


def fmt2(v: float) -> str:
    """Two decimals as in Appendix A ("150.00"), never "-0.00"."""
    text = f"{v:.2f}"
    return "0.00" if text == "-0.00" else text


def fmt_point(p: Point) -> str:
    """``(150.00, 5.00)``."""
    return f"({fmt2(p[0])}, {fmt2(p[1])})"


@dataclass(frozen=True, slots=True)
class Rect:
    """A closed axis-aligned rectangle ``[x0, x1] x [y0, y1]`` with ``x0 < x1``, ``y0 < y1``."""

    x0: float
    y0: float
    x1: float
    y1: float

    def contains(self, p: Point, slack: float = EPS) -> bool:
        """Whether ``p`` lies in the rectangle (its border included, within ``slack``)."""
        return (
            self.x0 - slack <= p[0] <= self.x1 + slack
            and self.y0 - slack <= p[1] <= self.y1 + slack
        )

    def nearest(self, p: Point) -> Point:
        """The point of the rectangle nearest to ``p`` (``p`` itself when inside)."""
        return (min(max(p[0], self.x0), self.x1), min(max(p[1], self.y0), self.y1))

    def clamp(self, p: Point) -> Point:
        """The same as :meth:`nearest`: ``p`` brought inside the rectangle."""
        return self.nearest(p)

    def union(self, other: Rect) -> Rect:
        """The smallest rectangle holding both."""
        return Rect(
            min(self.x0, other.x0),
            min(self.y0, other.y0),
            max(self.x1, other.x1),
            max(self.y1, other.y1),
        )

    @property
    def width(self) -> float:
        """``x1 - x0``."""
        return self.x1 - self.x0

    @property
    def height(self) -> float:
        """``y1 - y0``."""
        return self.y1 - self.y0

    @staticmethod
    def around(points: list[Point]) -> Rect:
        """The smallest rectangle holding every point (a non-empty list)."""
        xs = [p[0] for p in points]
        ys = [p[1] for p in points]
        return Rect(min(xs), min(ys), max(xs), max(ys))
