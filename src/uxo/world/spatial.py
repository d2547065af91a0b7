"""A spatial index of the world's objects: square cells of a uniform grid, under a quadtree.

:class:`PointIndex` holds objects (anything with an ``id`` and a position ``at``) by id, as
a dict does (``index[id] = obj``, ``index.pop(id, None)``, ``id in index``, ``len``,
``values()``), and files each one in the cell of the position it had when it was put in.
An object that moves must be put in again (``index[obj.id] = obj`` moves it to its new
cell); :meth:`PointIndex.misplaced` says which objects were moved behind its back.

The cells are squares of side ``cell`` whose corner ``(0, 0)`` is at ``origin``; cell
``(i, j)`` of level 0 covers ``[x0 + i*cell, x0 + (i+1)*cell]`` (and likewise in ``y``).
Cell ``(i, j)`` of level ``k`` covers the cells ``(i << k ...)`` of level 0: each level
keeps only how many objects lie under each of its cells, so that a search skips a whole
empty region in one step. An object too far from the origin to be filed in a cell (or at a
non-finite position) is kept aside and looked at by every query.

The queries return exactly what a scan of every object would, with the same comparisons
(:meth:`nearest`: least ``(ox - x) * (ox - x) + (oy - y) * (oy - y)``, then least id;
:meth:`first_swept`: least ``(y, x, id)``; both among the objects ``area.contains``), and
visit the cells best first, stopping only when no cell left can hold anything as good.
The bounds a cell gives are widened by a margin far larger than any rounding error of the
arithmetic, so a point on a cell's border is never missed.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Iterator, ValuesView
from typing import Generic, Protocol, TypeVar

from uxo.world.geometry import EPS, Point, Rect

__all__ = ["Located", "PointIndex", "cell_size"]

_FAR = float(2**40)
"""Objects more than this many cells from the origin are kept aside, not in a cell."""

_ROUND = 1e-9
"""Relative margin by which cell bounds are widened (far above float rounding, ~1e-16)."""


class Located(Protocol):
    """What :class:`PointIndex` can hold: an object with an id and a position."""

    @property
    def id(self) -> int:
        """The object's id."""
        ...

    @property
    def at(self) -> Point:
        """The object's position."""
        ...


T = TypeVar("T", bound=Located)

Key = tuple[int, int]


def cell_size(bounds: Rect, n: int, per_cell: float = 16.0) -> float:
    """A side for cells holding about ``per_cell`` of ``n`` objects spread over ``bounds``.

    Never less than a 1/4096th of the bounds' larger side (the quadtree stays shallow).
    """
    w = bounds.x1 - bounds.x0
    h = bounds.y1 - bounds.y0
    side = max(w, h)
    if not side > 0 or not math.isfinite(side):
        return 1.0
    if n <= 0:
        return side
    return max(math.sqrt(w * h * per_cell / n), side / 4096.0)


class PointIndex(Generic[T]):
    """Objects by id, filed in square cells by position; see the module's documentation."""

    def __init__(self, origin: Point, cell: float, extent: float) -> None:
        """Cells of side ``cell`` from ``origin``; levels up to one cell covering ``extent``."""
        if not (cell > 0 and math.isfinite(cell)):
            raise ValueError(f"a cell side must be positive and finite, not {cell!r}")
        self._ox, self._oy = float(origin[0]), float(origin[1])
        self._cell = float(cell)
        levels = 0
        if extent > cell and math.isfinite(extent):
            levels = max(0, math.ceil(math.log2(extent / cell)))
        self._levels = min(levels, 40)
        self._sizes = [self._cell * 2.0**k for k in range(self._levels + 1)]
        self._items: dict[int, T] = {}
        self._key: dict[int, Key | None] = {}
        self._put_at: dict[int, Point] = {}
        self._leaves: dict[Key, dict[int, T]] = {}
        self._counts: list[dict[Key, int]] = [{} for _ in range(self._levels)]
        self._aside: dict[int, T] = {}
        self._span = abs(self._ox) + abs(self._oy) + self._cell

    @classmethod
    def over(cls, bounds: Rect, objects: list[T], per_cell: float = 16.0) -> PointIndex[T]:
        """An index with cells fit to ``bounds`` and ``objects``, holding ``objects``."""
        cell = cell_size(bounds, len(objects), per_cell)
        index: PointIndex[T] = cls((bounds.x0, bounds.y0), cell,
                                   max(bounds.x1 - bounds.x0, bounds.y1 - bounds.y0))
        for o in objects:
            index[o.id] = o
        return index

    # -- the dict's operations -------------------------------------------------------

    def __len__(self) -> int:
        """The number of objects held."""
        return len(self._items)

    def __contains__(self, oid: object) -> bool:
        """Whether the id ``oid`` is held."""
        return oid in self._items

    def __iter__(self) -> Iterator[int]:
        """The ids held, in the order they were put in."""
        return iter(self._items)

    def __getitem__(self, oid: int) -> T:
        """The object whose id is ``oid``."""
        return self._items[oid]

    def values(self) -> ValuesView[T]:
        """The objects, in the order they were put in."""
        return self._items.values()

    def __setitem__(self, oid: int, obj: T) -> None:
        """Put ``obj`` in under ``oid``, in the cell of where it is now (again if it moved)."""
        if oid in self._items:
            self.pop(oid)
        self._items[oid] = obj
        key = self._cell_of(obj.at)
        self._key[oid] = key
        self._put_at[oid] = obj.at
        if key is None:
            self._aside[oid] = obj
            return
        x, y = obj.at
        self._span = max(self._span, abs(x - self._ox) + abs(y - self._oy))
        leaf = self._leaves.get(key)
        if leaf is None:
            self._leaves[key] = {oid: obj}
        else:
            leaf[oid] = obj
        i, j = key
        for k, counts in enumerate(self._counts, 1):
            up = (i >> k, j >> k)
            counts[up] = counts.get(up, 0) + 1

    def pop(self, oid: int, default: T | None = None) -> T | None:
        """Take out the object put in under ``oid`` (``default`` if there is none)."""
        obj = self._items.pop(oid, None)
        if obj is None:
            return default
        key = self._key.pop(oid)
        del self._put_at[oid]
        if key is None:
            del self._aside[oid]
            return obj
        leaf = self._leaves[key]
        del leaf[oid]
        if not leaf:
            del self._leaves[key]
        i, j = key
        for k, counts in enumerate(self._counts, 1):
            up = (i >> k, j >> k)
            left = counts[up] - 1
            if left:
                counts[up] = left
            else:
                del counts[up]
        return obj

    def misplaced(self) -> list[int]:
        """The ids of the objects that moved since they were put in.

        The index has them in the cell of where they were.
        """
        put = self._put_at
        return [oid for oid, o in self._items.items()
                if o.at is not put[oid] and o.at != put[oid]]

    # -- queries ---------------------------------------------------------------------

    def nearest(self, p: Point, area: Rect) -> T | None:
        """The object ``area.contains`` with the least squared distance to ``p``.

        The squared distance is computed as ``(ox - x) * (ox - x) + (oy - y) * (oy - y)``; the least
        id wins among equals; ``None`` if there is none.
        """
        x, y = p
        best: T | None = None
        bd = math.inf
        bid = 0
        for o in self._aside.values():
            ox, oy = o.at
            d = (ox - x) * (ox - x) + (oy - y) * (oy - y)
            if (d < bd or (d == bd and o.id < bid)) and area.contains(o.at):
                best, bd, bid = o, d, o.id
        fz = self._fuzz(x, y)

        def lower(cx0: float, cy0: float, s: float) -> float:  # no point of the cell is nearer
            cx1, cy1 = cx0 + s, cy0 + s
            dx = (cx0 - x if x < cx0 else x - cx1 if x > cx1 else 0.0) - fz
            dy = (cy0 - y if y < cy0 else y - cy1 if y > cy1 else 0.0) - fz
            dx = dx if dx > 0.0 else 0.0
            dy = dy if dy > 0.0 else 0.0
            return dx * dx + dy * dy

        for lb, leaf in self._best_first(area, fz, lower):
            if lb * (1.0 - 1e-12) > bd:
                break
            for o in leaf:
                ox, oy = o.at
                d = (ox - x) * (ox - x) + (oy - y) * (oy - y)
                if (d < bd or (d == bd and o.id < bid)) and area.contains(o.at):
                    best, bd, bid = o, d, o.id
        return best

    def first_swept(self, area: Rect) -> T | None:
        """The object ``area.contains`` with the least ``(at[1], at[0], id)``.

        ``None`` if there is none.
        """
        best: T | None = None
        bkey = (math.inf, math.inf, 0)
        for o in self._aside.values():
            if area.contains(o.at):
                key = (o.at[1], o.at[0], o.id)
                if key < bkey:
                    best, bkey = o, key
        fz = self._fuzz(0.0, 0.0)
        for low, leaf in self._best_first(area, fz, lambda cx0, cy0, s: cy0 - fz):
            if low > bkey[0]:
                break
            for o in leaf:
                if area.contains(o.at):
                    key = (o.at[1], o.at[0], o.id)
                    if key < bkey:
                        best, bkey = o, key
        return best

    def _best_first(
        self, area: Rect, fz: float, lower: Callable[[float, float, float], float]
    ) -> Iterator[tuple[float, ValuesView[T]]]:
        """The cells that may hold an object ``area.contains`` (widened by ``fz``).

        In increasing order of ``lower(x0, y0, side)``, a lower bound of what a cell can hold (a
        cell's is never below its parent's): the leaves, with their objects. The caller stops when
        the bound passes the best it has found.
        """
        ax0, ay0 = area.x0 - EPS - fz, area.y0 - EPS - fz
        ax1, ay1 = area.x1 + EPS + fz, area.y1 + EPS + fz
        ox0, oy0 = self._ox, self._oy
        sizes = self._sizes
        leaves = self._leaves
        counts = self._counts
        heap: list[tuple[float, int, int, int]] = []
        push = heapq.heappush
        top = self._levels
        for i, j in counts[top - 1] if top else leaves:
            s = sizes[top]
            cx0 = ox0 + i * s
            cy0 = oy0 + j * s
            if cx0 + s < ax0 or cx0 > ax1 or cy0 + s < ay0 or cy0 > ay1:
                continue
            push(heap, (lower(cx0, cy0, s), top, i, j))
        pop = heapq.heappop
        while heap:
            low, k, i, j = pop(heap)
            if k == 0:
                yield low, leaves[(i, j)].values()
                continue
            k -= 1
            below = counts[k - 1] if k else leaves
            s = sizes[k]
            for ci in (2 * i, 2 * i + 1):
                cx0 = ox0 + ci * s
                if cx0 + s < ax0 or cx0 > ax1:
                    continue
                for cj in (2 * j, 2 * j + 1):
                    if (ci, cj) not in below:
                        continue
                    cy0 = oy0 + cj * s
                    if cy0 + s < ay0 or cy0 > ay1:
                        continue
                    push(heap, (lower(cx0, cy0, s), k, ci, cj))

    def around(self, p: Point, r: float) -> list[T]:
        """The objects that may lie within ``r`` of ``p``, by increasing id.

        Every one that does, and some that do not: the caller tests the distance.
        """
        x, y = p
        found = list(self._aside.values())
        fz = self._fuzz(x, y)
        c = self._cell
        fx0 = (x - r - fz - self._ox) / c
        fx1 = (x + r + fz - self._ox) / c
        fy0 = (y - r - fz - self._oy) / c
        fy1 = (y + r + fz - self._oy) / c
        leaves = self._leaves
        if not all(map(math.isfinite, (fx0, fx1, fy0, fy1))) or (
            (fx1 - fx0 + 2) * (fy1 - fy0 + 2) > len(leaves)
        ):
            found = list(self._items.values())
        else:
            i0, i1 = math.floor(fx0), math.floor(fx1)
            j0, j1 = math.floor(fy0), math.floor(fy1)
            for i in range(i0, i1 + 1):
                for j in range(j0, j1 + 1):
                    leaf = leaves.get((i, j))
                    if leaf is not None:
                        found.extend(leaf.values())
        found.sort(key=lambda o: o.id)
        return found

    # -- helpers ---------------------------------------------------------------------

    def _cell_of(self, at: Point) -> Key | None:
        fx = (at[0] - self._ox) / self._cell
        fy = (at[1] - self._oy) / self._cell
        if not (-_FAR <= fx <= _FAR and -_FAR <= fy <= _FAR):  # also NaN
            return None
        return (math.floor(fx), math.floor(fy))

    def _fuzz(self, x: float, y: float) -> float:
        """How far past a cell's bounds an object filed in it may lie.

        As computed from ``(x, y)``: a margin far wider than the rounding errors of the arithmetic.
        """
        return _ROUND * (self._span + abs(x) + abs(y))
