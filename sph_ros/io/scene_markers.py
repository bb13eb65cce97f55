"""The set-up of a scene as markers (for visualization_msgs/MarkerArray on sph/scene): the tank,
slopes, structures, gauges, probes and pistons, in sph_world. A 2D scene is drawn in its y = 0
plane, its solids two particle spacings thick."""
from ..scene.derived import tank_box
from .frames import to3

GREY, SAND, ORANGE = (0.6, 0.6, 0.6, 1.0), (0.76, 0.7, 0.5, 0.8), (0.9, 0.5, 0.1, 0.8)
BLUE, GREEN, RED, STEEL = (0.2, 0.4, 1.0, 1.0), (0.1, 0.8, 0.2, 1.0), (0.9, 0.1, 0.1, 1.0), (0.4, 0.45, 0.5, 0.9)


def _box_edges(lo, hi):
    """The 12 edges of a box as 24 points (LINE_LIST)."""
    corners = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    pairs = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]
    return [corners[k] for pair in pairs for k in pair]


def _rectangle_edges(lo, hi):
    """The 4 edges of an x-z rectangle in y = 0 (LINE_LIST)."""
    c = [(lo[0], 0.0, lo[2]), (hi[0], 0.0, lo[2]), (hi[0], 0.0, hi[2]), (lo[0], 0.0, hi[2])]
    return [p for k in range(4) for p in (c[k], c[(k + 1) % 4])]


def scene_markers(scene):
    """Marker dicts for io.messages.marker_array."""
    dim, dx = scene["dimensions"], scene["resolution"]["dx"]
    lo, hi = (to3(v) for v in tank_box(scene))
    if dim == 2:
        lo[1], hi[1] = -dx, dx
    line = (0.2 * dx, 0.0, 0.0)  # LINE_LIST: scale.x is the line width
    out = [{"ns": "tank", "id": 0, "kind": "LINE_LIST", "rgba": GREY, "size": line,
            "points": _rectangle_edges(lo, hi) if dim == 2 else _box_edges(lo, hi)}]
    for k, s in enumerate(scene["slopes"]):  # (x, z) from start to end, across the tank's width
        (x0, z0), (x1, z1) = s["start"], s["end"]
        a, b, c, d = (x0, lo[1], z0), (x1, lo[1], z1), (x1, hi[1], z1), (x0, hi[1], z0)
        out.append({"ns": "slopes", "id": k, "kind": "TRIANGLE_LIST", "rgba": SAND, "size": (1.0, 1.0, 1.0),
                    "points": [a, b, c, a, c, d]})
    for k, s in enumerate(scene["structures"]):
        smin, smax = to3(s["min"]), to3(s["max"])
        if dim == 2:
            smin[1], smax[1] = lo[1], hi[1]
        out.append({"ns": "structures", "id": k, "kind": "CUBE", "rgba": ORANGE,
                    "centre": [0.5 * (a + b) for a, b in zip(smin, smax)],
                    "size": [b - a for a, b in zip(smin, smax)]})
    m = scene["measurements"]
    gauges = [((g["x"], g["y"], lo[2]), (g["x"], g["y"], hi[2])) for g in m["gauges"]]
    if gauges:
        out.append({"ns": "gauges", "id": 0, "kind": "LINE_LIST", "rgba": BLUE, "size": line,
                    "points": [p for pair in gauges for p in pair]})
    for ns, points, rgba in (("probes", m["probes"], GREEN), ("pressure_probes", m["pressure_probes"], RED)):
        if points:
            out.append({"ns": ns, "id": 0, "kind": "SPHERE_LIST", "rgba": rgba, "size": (dx, dx, dx),
                        "points": [to3(p["point"]) for p in points]})
    for k, w in enumerate(scene["wavemakers"]):  # the paddle at rest, one spacing thick
        out.append({"ns": "wavemakers", "id": k, "kind": "CUBE", "rgba": STEEL,
                    "centre": [w["x"], 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])],
                    "size": [dx, hi[1] - lo[1], hi[2] - lo[2]]})
    return out
