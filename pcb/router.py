"""A small grid maze router for a two-layer board with a ground plane on the bottom.

Hand-written because KiCad 9 ships no autorouter and the free ones (Freerouting) need Java
and a GUI-era file round trip; the board is small and sparse, so a Lee/A* router on a 0.2 mm
grid with a clearance model is enough and keeps the result deterministic.

Coordinates are board millimetres in KiCad's frame (x right, y down). Layer 0 is the top
(F.Cu), layer 1 the bottom (B.Cu). Every object keeps its net; a grid node is usable by a
net when no object of another net is closer than the clearance plus the track half-width.
Ground pads on the top layer are connected by a short track to a via into the bottom plane
(filled later by KiCad), so the router never routes the ground net itself.
"""

from __future__ import annotations

import heapq
import itertools
import math
from dataclasses import dataclass, field

import numpy as np

TOP, BOTTOM = 0, 1


@dataclass(frozen=True)
class Rules:
    """Geometry rules in mm; ``margin`` absorbs the grid's discretisation."""

    clearance: float = 0.2
    margin: float = 0.06
    grid: float = 0.2
    via_diameter: float = 0.6
    via_drill: float = 0.3
    edge_clearance: float = 0.35
    bottom_cost: float = 6.0  # cost factor of bottom-layer track (it cuts the ground plane)
    via_cost: float = 4.0  # mm of track one via is worth
    turn_cost: float = 0.3  # mm of track one change of direction is worth


@dataclass(frozen=True)
class Pad:
    """A copper pad: axis-aligned rectangle (``radius`` 0) or circle (``radius`` > 0)."""

    net: str
    x: float
    y: float
    half_w: float
    half_h: float
    layers: tuple[int, ...]
    radius: float = 0.0
    name: str = ""


@dataclass(frozen=True)
class Hole:
    """A non-plated hole: no copper may come near it on any layer."""

    x: float
    y: float
    radius: float


@dataclass(frozen=True)
class Region:
    """A top-layer rectangle (KiCad mm) reserved for ``net``'s pour: other nets keep out.

    Nets in ``admits`` may cross it (the tracks a guard pour surrounds).
    """

    net: str
    x0: float
    y0: float
    x1: float
    y1: float
    admits: tuple[str, ...] = ()


@dataclass(frozen=True)
class Track:
    """A straight track on one layer."""

    net: str
    layer: int
    x1: float
    y1: float
    x2: float
    y2: float
    width: float


@dataclass(frozen=True)
class Via:
    """A through via (both layers)."""

    net: str
    x: float
    y: float
    diameter: float
    drill: float


@dataclass
class RouteResult:
    """What :meth:`Router.route` produced."""

    tracks: list[Track] = field(default_factory=list)
    vias: list[Via] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)  # "net: pad" that could not be connected


class RoutingError(RuntimeError):
    """A connection could not be routed."""


class Router:
    """Routes nets between pads on a square board of ``side`` mm with corner ``radius``.

    Args:
        origin: board centre in KiCad coordinates (mm).
        side: board side (mm); ``corner_radius``: rounded corners (mm).
        pads, holes: the fixed copper and holes.
        rules: clearances and costs.
        regions: top-layer pour rectangles other nets keep out of.
        open_nets: nets allowed into every region (short ground stubs to plane vias).
    """

    def __init__(
        self,
        *,
        origin: tuple[float, float],
        side: float,
        corner_radius: float,
        pads: list[Pad],
        holes: list[Hole],
        rules: Rules | None = None,
        regions: list[Region] | None = None,
        open_nets: tuple[str, ...] = (),
    ):
        self.rules = rules or Rules()
        self.regions = regions or []
        self.open_nets = open_nets  # nets that may enter any region (ground-plane stubs)
        self.origin = origin
        self.side = side
        self.corner_radius = corner_radius
        self.pads = pads
        self.holes = holes
        self.tracks: list[Track] = []
        self.vias: list[Via] = []
        g = self.rules.grid
        self.n = round(side / g) + 1
        self.x0 = origin[0] - side / 2
        self.y0 = origin[1] - side / 2
        coords = self.x0 + g * np.arange(self.n)
        self.gx, self.gy = np.meshgrid(coords, self.y0 + g * np.arange(self.n))  # [row=y, col=x]
        self._edge_distance = self._distance_inside_outline()

    # ----- geometry -------------------------------------------------------------------------
    def _distance_inside_outline(self) -> np.ndarray:
        """Distance of every node from the board edge (negative outside)."""
        half = self.side / 2
        r = self.corner_radius
        dx = np.abs(self.gx - self.origin[0])
        dy = np.abs(self.gy - self.origin[1])
        qx = dx - (half - r)
        qy = dy - (half - r)
        outside = np.hypot(np.maximum(qx, 0), np.maximum(qy, 0)) + np.minimum(np.maximum(qx, qy), 0)
        return r - outside

    def _window(self, x: float, y: float, reach: float) -> tuple[slice, slice]:
        g = self.rules.grid
        c0 = max(math.floor((x - reach - self.x0) / g), 0)
        c1 = min(math.ceil((x + reach - self.x0) / g) + 1, self.n)
        r0 = max(math.floor((y - reach - self.y0) / g), 0)
        r1 = min(math.ceil((y + reach - self.y0) / g) + 1, self.n)
        return slice(r0, r1), slice(c0, c1)

    def _mark_pad(self, mask: np.ndarray, pad: Pad, reach: float) -> None:
        extent = max(pad.half_w, pad.half_h, pad.radius) + reach
        rows, cols = self._window(pad.x, pad.y, extent)
        px, py = self.gx[rows, cols], self.gy[rows, cols]
        if pad.radius > 0:
            d = np.hypot(px - pad.x, py - pad.y) - pad.radius
        else:
            d = np.hypot(
                np.maximum(np.abs(px - pad.x) - pad.half_w, 0),
                np.maximum(np.abs(py - pad.y) - pad.half_h, 0),
            )
        mask[rows, cols] |= d < reach

    def _mark_disc(self, mask: np.ndarray, x: float, y: float, radius: float) -> None:
        rows, cols = self._window(x, y, radius)
        mask[rows, cols] |= np.hypot(self.gx[rows, cols] - x, self.gy[rows, cols] - y) < radius

    def _mark_track(self, mask: np.ndarray, t: Track, reach: float) -> None:
        reach_total = t.width / 2 + reach
        xmid, ymid = (t.x1 + t.x2) / 2, (t.y1 + t.y2) / 2
        half_len = math.hypot(t.x2 - t.x1, t.y2 - t.y1) / 2
        rows, cols = self._window(xmid, ymid, half_len + reach_total)
        px, py = self.gx[rows, cols], self.gy[rows, cols]
        vx, vy = t.x2 - t.x1, t.y2 - t.y1
        length2 = vx * vx + vy * vy
        if length2 == 0:
            u = np.zeros_like(px)
        else:
            u = np.clip(((px - t.x1) * vx + (py - t.y1) * vy) / length2, 0, 1)
        d = np.hypot(px - (t.x1 + u * vx), py - (t.y1 + u * vy))
        mask[rows, cols] |= d < reach_total

    def blocked(self, net: str, half_width: float) -> np.ndarray:
        """(2, n, n) bool: nodes a track of ``net`` with ``half_width`` may not be centred on."""
        rules = self.rules
        reach = half_width + rules.clearance + rules.margin
        mask = np.zeros((2, self.n, self.n), dtype=bool)
        for layer in (TOP, BOTTOM):
            mask[layer] |= self._edge_distance < rules.edge_clearance + half_width
            for hole in self.holes:
                self._mark_disc(mask[layer], hole.x, hole.y, hole.radius + reach)
        for pad in self.pads:
            if pad.net != net:
                for layer in pad.layers:
                    self._mark_pad(mask[layer], pad, reach)
        for track in self.tracks:
            if track.net != net:
                self._mark_track(mask[track.layer], track, reach)
        for via in self.vias:
            if via.net != net:
                for layer in (TOP, BOTTOM):
                    self._mark_disc(mask[layer], via.x, via.y, via.diameter / 2 + reach)
        if net not in self.open_nets:
            for region in self.regions:
                if net != region.net and net not in region.admits:
                    edge = half_width + rules.clearance
                    mask[TOP] |= (
                        (self.gx > region.x0 - edge)
                        & (self.gx < region.x1 + edge)
                        & (self.gy > region.y0 - edge)
                        & (self.gy < region.y1 + edge)
                    )
        return mask

    def via_blocked(self, net: str) -> np.ndarray:
        """(n, n) bool: nodes where a via of ``net`` may not be placed."""
        rules = self.rules
        via_r = rules.via_diameter / 2
        both = np.asarray(self.blocked(net, via_r).any(axis=0))
        for pad in self.pads:  # no via in or against any pad, own net included
            self._mark_pad(both, pad, via_r + 0.1)
        for via in self.vias:  # keep own vias apart too (drill to drill)
            self._mark_disc(both, via.x, via.y, via.diameter / 2 + via_r + rules.clearance)
        return both

    def terminals(self, pad: Pad, blocked: np.ndarray) -> list[int]:
        """Flat indices of free nodes inside ``pad`` on its layers (shrunk 0.05 mm)."""
        shrink = 0.05
        out: list[int] = []
        rows, cols = self._window(pad.x, pad.y, max(pad.half_w, pad.half_h, pad.radius))
        px, py = self.gx[rows, cols], self.gy[rows, cols]
        if pad.radius > 0:
            inside = np.hypot(px - pad.x, py - pad.y) <= pad.radius - shrink
        else:
            inside = (np.abs(px - pad.x) <= pad.half_w - shrink) & (
                np.abs(py - pad.y) <= pad.half_h - shrink
            )
        rr, cc = np.nonzero(inside)
        for layer in pad.layers:
            for r, c in zip(rr + rows.start, cc + cols.start, strict=True):
                if not blocked[layer, r, c]:
                    out.append((layer * self.n + int(r)) * self.n + int(c))
        # nearest to the pad centre first, so ties pick a central entry
        out.sort(key=lambda i: self._dist_to(i, pad.x, pad.y))
        return out

    def _dist_to(self, index: int, x: float, y: float) -> float:
        rc = index % (self.n * self.n)
        r, c = divmod(rc, self.n)
        return math.hypot(float(self.gx[r, c]) - x, float(self.gy[r, c]) - y)

    def _xy(self, index: int) -> tuple[int, float, float]:
        layer, rc = divmod(index, self.n * self.n)
        r, c = divmod(rc, self.n)
        return layer, float(self.gx[r, c]), float(self.gy[r, c])

    # ----- search ---------------------------------------------------------------------------
    def _search(
        self,
        sources: list[int],
        is_goal: bytes,
        free: bytes,
        via_free: bytes,
        goal_box: tuple[float, float, float, float] | None,
    ) -> list[int] | None:
        """A* from ``sources`` to any node with ``is_goal``; returns the node path."""
        rules = self.rules
        n = self.n
        plane = n * n
        g = rules.grid
        steps = [
            (dr, dc, g * math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc
        ]
        layer_cost = (1.0, rules.bottom_cost)

        def heuristic(index: int) -> float:
            if goal_box is None:
                return 0.0
            rc = index % plane
            r, c = divmod(rc, n)
            x = self.x0 + c * g
            y = self.y0 + r * g
            dx = max(goal_box[0] - x, 0.0, x - goal_box[2])
            dy = max(goal_box[1] - y, 0.0, y - goal_box[3])
            return math.hypot(dx, dy)

        best: dict[int, float] = {}
        parent: dict[int, int] = {}
        heap: list[tuple[float, float, int]] = []
        for s in sources:
            best[s] = 0.0
            parent[s] = -1
            heapq.heappush(heap, (heuristic(s), 0.0, s))
        while heap:
            _, cost, u = heapq.heappop(heap)
            if cost > best.get(u, math.inf):
                continue
            if is_goal[u]:
                path = [u]
                while parent[path[-1]] != -1:
                    path.append(parent[path[-1]])
                return path[::-1]
            layer, rc = divmod(u, plane)
            r, c = divmod(rc, n)
            p = parent[u]
            incoming = (rc - (p % plane)) if p != -1 and p // plane == layer else None
            for dr, dc, length in steps:
                rr, cc = r + dr, c + dc
                if not (0 <= rr < n and 0 <= cc < n):
                    continue
                v = u + dr * n + dc
                if not free[v]:
                    continue
                step = length * layer_cost[layer]
                if incoming is not None and incoming != dr * n + dc:
                    step += rules.turn_cost
                new = cost + step
                if new < best.get(v, math.inf):
                    best[v] = new
                    parent[v] = u
                    heapq.heappush(heap, (new + heuristic(v), new, v))
            if via_free[rc]:
                v = (1 - layer) * plane + rc
                if free[v]:
                    new = cost + rules.via_cost
                    if new < best.get(v, math.inf):
                        best[v] = new
                        parent[v] = u
                        heapq.heappush(heap, (new + heuristic(v), new, v))
        return None

    def _commit(self, net: str, path: list[int], width: float, result: RouteResult) -> None:
        """Turn a node path into tracks (collinear steps merged) and vias."""
        points = [self._xy(i) for i in path]
        start = 0
        for k in range(1, len(points) + 1):
            end_of_run = k == len(points) or points[k][0] != points[start][0]
            if not end_of_run:
                continue
            run = points[start:k]
            self._add_run(net, run, width, result)
            if k < len(points):
                via = Via(
                    net, points[k][1], points[k][2], self.rules.via_diameter, self.rules.via_drill
                )
                self.vias.append(via)
                result.vias.append(via)
            start = k

    def _add_run(
        self, net: str, run: list[tuple[int, float, float]], width: float, result: RouteResult
    ) -> None:
        if len(run) < 2:
            return
        corners = [run[0]]
        for a, b, c in zip(run, run[1:], run[2:], strict=False):
            d1 = (round((b[1] - a[1]) / self.rules.grid), round((b[2] - a[2]) / self.rules.grid))
            d2 = (round((c[1] - b[1]) / self.rules.grid), round((c[2] - b[2]) / self.rules.grid))
            if d1 != d2:
                corners.append(b)
        corners.append(run[-1])
        for a, b in itertools.pairwise(corners):
            track = Track(net, a[0], a[1], a[2], b[1], b[2], width)
            self.tracks.append(track)
            result.tracks.append(track)

    # ----- public ---------------------------------------------------------------------------
    def connect_to_plane(self, pad: Pad, width: float, result: RouteResult) -> bool:
        """Join a top-layer pad of the plane's net to a new via into the bottom plane."""
        blocked = self.blocked(pad.net, width / 2)
        via_ok = ~self.via_blocked(pad.net) & ~blocked[TOP]
        sources = [i for i in self.terminals(pad, blocked) if i < self.n * self.n]
        if not sources:
            result.failed.append(f"{pad.net}: {pad.name} (no free entry)")
            return False
        free = np.zeros((2, self.n, self.n), dtype=bool)
        free[TOP] = ~blocked[TOP]
        goal = np.zeros((2, self.n, self.n), dtype=bool)
        goal[TOP] = via_ok
        path = self._search(
            sources,
            goal.tobytes(),
            free.tobytes(),
            np.zeros((self.n, self.n), dtype=bool).tobytes(),
            None,
        )
        if path is None:
            result.failed.append(f"{pad.net}: {pad.name} (no via site)")
            return False
        self._commit(pad.net, path, width, result)
        _layer, x, y = self._xy(path[-1])
        via = Via(pad.net, x, y, self.rules.via_diameter, self.rules.via_drill)
        self.vias.append(via)
        result.vias.append(via)
        return True

    def route_net(self, net: str, pads: list[Pad], width: float, result: RouteResult) -> bool:
        """Connect all ``pads`` of ``net`` as a tree, nearest pad first."""
        blocked = self.blocked(net, width / 2)
        via_free = (~self.via_blocked(net)).tobytes()
        free_mask = ~blocked
        free = free_mask.tobytes()
        tree = np.zeros((2, self.n, self.n), dtype=bool)
        first = self.terminals(pads[0], blocked)
        if not first:
            result.failed.append(f"{net}: {pads[0].name} (no free entry)")
            return False
        for i in first:
            tree.flat[i] = True
        tree_pads = [pads[0]]
        remaining = list(pads[1:])
        ok = True
        while remaining:
            remaining.sort(key=lambda p: min(math.hypot(p.x - q.x, p.y - q.y) for q in tree_pads))
            target = remaining.pop(0)
            sources = self.terminals(target, blocked)
            if not sources:
                result.failed.append(f"{net}: {target.name} (no free entry)")
                ok = False
                continue
            if any(tree.flat[s] for s in sources):
                tree_pads.append(target)
                continue
            rows, cols = np.nonzero(tree.any(axis=0))
            g = self.rules.grid
            box = (
                self.x0 + cols.min() * g,
                self.y0 + rows.min() * g,
                self.x0 + cols.max() * g,
                self.y0 + rows.max() * g,
            )
            path = self._search(sources, tree.tobytes(), free, via_free, box)
            if path is None:
                result.failed.append(f"{net}: {target.name}")
                ok = False
                continue
            self._commit(net, path, width, result)
            for i in path:
                tree.flat[i] = True
            for i in self.terminals(target, blocked):
                tree.flat[i] = True
            tree_pads.append(target)
        return ok
