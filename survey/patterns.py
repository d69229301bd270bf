"""Survey pattern generators (thesis §5.3). Each returns a relative `Mission` (metres north/east of
the boat at mission start, thesis §2.6); `Mission.anchored(lat, lon)` pins it to a place.

Headings are degrees clockwise from north. "Right" of a heading is its starboard side.
"""
from __future__ import annotations

import math
from typing import Sequence

from survey import geodesy
from survey.model import Mission, MissionError, mission_from_offsets

# Line spacing of the thesis' two survey styles (§5.3): the dense Algal Bloom patch and the
# sparse Front Detection transits.
DENSITY_SPACING_M = {"dense": 100.0, "sparse": 500.0}


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise MissionError(f"{name} must be a positive number of metres, got {value!r}")
    return value


def _finite(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value):
        raise MissionError(f"{name} must be a finite number, got {value!r}")
    return value


def _axes(heading_deg: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Unit vectors (north, east) along the heading and to its right."""
    h = math.radians(heading_deg)
    return (math.cos(h), math.sin(h)), (-math.sin(h), math.cos(h))


def spacing_for(density: str) -> float:
    if density not in DENSITY_SPACING_M:
        raise MissionError(f"density must be one of {', '.join(DENSITY_SPACING_M)}, got {density!r}")
    return DENSITY_SPACING_M[density]


def lawnmower_polygon(
    vertices_ne: Sequence[tuple[float, float]], spacing_m: float, heading_deg: float = 0.0, name: str = "lawnmower"
) -> Mission:
    """Boustrophedon lines parallel to `heading_deg` across a polygon given as (north, east) vertices.

    Lines sit half a spacing in from the polygon's edges and one spacing apart, so a sensor that
    sees half a spacing either side covers the polygon. The first line runs along the heading on
    the polygon's left-most side; lines then step to the right and alternate direction. For a
    non-convex polygon a line spans from its first to its last crossing of the boundary.
    """
    spacing_m = _positive("spacing_m", spacing_m)
    heading_deg = _finite("heading_deg", heading_deg)
    if len(vertices_ne) < 3:
        raise MissionError(f"a survey polygon needs at least 3 vertices, got {len(vertices_ne)}")
    along, right = _axes(heading_deg)
    uv = []
    for n, e in vertices_ne:
        n, e = _finite("vertex north", n), _finite("vertex east", e)
        uv.append((n * along[0] + e * along[1], n * right[0] + e * right[1]))
    v_min, v_max = min(v for _, v in uv), max(v for _, v in uv)
    if v_max - v_min < spacing_m:
        raise MissionError(
            f"the polygon is {v_max - v_min:.1f} m across the lines, narrower than the {spacing_m:g} m line spacing"
        )
    lines = []
    count = int(math.floor((v_max - v_min) / spacing_m + 1e-9))
    for k in range(count):
        v = v_min + spacing_m * (k + 0.5)
        crossings = []
        for (u1, v1), (u2, v2) in zip(uv, uv[1:] + uv[:1]):
            if (v1 <= v < v2) or (v2 <= v < v1):
                crossings.append(u1 + (v - v1) * (u2 - u1) / (v2 - v1))
        if len(crossings) < 2:
            continue
        start, end = min(crossings), max(crossings)
        if len(lines) % 2:
            start, end = end, start
        lines.append(((start, v), (end, v)))
    points = [p for line in lines for p in line]
    offsets = [(u * along[0] + v * right[0], u * along[1] + v * right[1]) for u, v in points]
    return mission_from_offsets(offsets, name)


def lawnmower_rectangle(
    length_m: float,
    width_m: float,
    spacing_m: float,
    heading_deg: float = 0.0,
    origin_ne: tuple[float, float] = (0.0, 0.0),
    name: str = "lawnmower",
) -> Mission:
    """Lawnmower over a rectangle with one corner at `origin_ne`: `length_m` along the heading,
    `width_m` to its right. Lines run the full length; the first starts at the origin corner's side."""
    length_m = _positive("length_m", length_m)
    width_m = _positive("width_m", width_m)
    along, right = _axes(_finite("heading_deg", heading_deg))
    n0, e0 = origin_ne
    corners = [(0.0, 0.0), (length_m, 0.0), (length_m, width_m), (0.0, width_m)]
    vertices = [(n0 + u * along[0] + v * right[0], e0 + u * along[1] + v * right[1]) for u, v in corners]
    return lawnmower_polygon(vertices, spacing_m, heading_deg, name)


def triangle_dispersion(
    length_m: float,
    spread_deg: float,
    crossings: int,
    heading_deg: float = 0.0,
    double_back: bool = False,
    name: str = "triangle",
) -> Mission:
    """Zig-zag across a widening plume (§5.3, Fig. 5.11): the apex is at the origin, just up-current
    of the source, the axis points down-current along `heading_deg`, and the sides open at
    `spread_deg` in total. Each of `crossings` legs crosses from one side to the other, further
    down-current each time. `double_back` returns along the same path to sample the same places later."""
    length_m = _positive("length_m", length_m)
    spread_deg = _finite("spread_deg", spread_deg)
    if not 0.0 < spread_deg < 180.0:
        raise MissionError(f"spread_deg must be between 0 and 180 degrees, got {spread_deg!r}")
    if int(crossings) != crossings or crossings < 1:
        raise MissionError(f"crossings must be a whole number of at least 1, got {crossings!r}")
    along, right = _axes(_finite("heading_deg", heading_deg))
    half_tan = math.tan(math.radians(spread_deg / 2.0))
    points = [(0.0, 0.0)]
    for k in range(1, int(crossings) + 1):
        u = length_m * k / crossings
        side = -1.0 if k % 2 else 1.0
        points.append((u, side * u * half_tan))
    if double_back:
        points += points[-2::-1]
    offsets = [(u * along[0] + v * right[0], u * along[1] + v * right[1]) for u, v in points]
    return mission_from_offsets(offsets, name)


def out_and_back(length_m: float, heading_deg: float = 0.0, repeats: int = 1, name: str = "out-and-back") -> Mission:
    """A line out along `heading_deg` and back to the start, `repeats` times."""
    length_m = _positive("length_m", length_m)
    if int(repeats) != repeats or repeats < 1:
        raise MissionError(f"repeats must be a whole number of at least 1, got {repeats!r}")
    along, _ = _axes(_finite("heading_deg", heading_deg))
    far = (length_m * along[0], length_m * along[1])
    offsets = [(0.0, 0.0)]
    for _ in range(int(repeats)):
        offsets += [far, (0.0, 0.0)]
    return mission_from_offsets(offsets, name)


def lawnmower_over(area: Mission, spacing_m: float, heading_deg: float = 0.0, name: str = "lawnmower") -> Mission:
    """Lawnmower over a polygon given as the positions of a mission (e.g. a lat,lon CSV of its
    vertices). A global polygon gives a global mission, a relative one a relative mission."""
    area.check_single_frame()
    vertices = area.positions
    if area.is_relative:
        return lawnmower_polygon([(v.x, v.y) for v in vertices], spacing_m, heading_deg, name)
    lat0, lon0 = vertices[0].x, vertices[0].y
    local = [geodesy.local_ne(lat0, lon0, v.x, v.y) for v in vertices]
    return lawnmower_polygon(local, spacing_m, heading_deg, name).anchored(lat0, lon0)
