"""The frames of a scene (REP 103 / REP 105) and the static transforms between them.

`sph_world` is the scene's own frame (z up; a 2D scene is its y = 0 plane). A static transform puts
it in a common `world` frame, and every structure has a frame named after it whose origin is its
reference point, so that its wrench (the moment taken about that point) is stamped where ROS expects.
A prefix (e.g. `tank1/`) keeps the frames of several solvers in one TF tree apart."""
from dataclasses import dataclass

WORLD = "world"
SPH_WORLD = "sph_world"


@dataclass(frozen=True)
class Frames:
    world: str = WORLD
    sph_world: str = SPH_WORLD
    prefix: str = ""
    origin: tuple = (0.0, 0.0, 0.0)  # sph_world's origin in world (m)

    @property
    def sim(self):
        """The frame of the particles, gauges, probes and markers."""
        return self.prefix + self.sph_world

    def structure(self, name):
        """The frame of a structure: its reference point, axes parallel to sph_world."""
        return self.prefix + name


def to3(v):
    """A scene point (x, z in 2D) as x, y, z."""
    v = [float(c) for c in v]
    return v if len(v) == 3 else [v[0], 0.0, v[1]]


def reference_point(structure):
    """The point a structure's moment is taken about: its reference_point, else its box's centre."""
    ref = structure["reference_point"]
    return to3(ref if ref is not None else [0.5 * (a + b) for a, b in zip(structure["min"], structure["max"])])


def static_transforms(scene, frames):
    """[(parent, child, translation)]: world -> sph_world, then sph_world -> each structure."""
    out = [(frames.world, frames.sim, [float(c) for c in frames.origin])]
    out += [(frames.sim, frames.structure(s["name"]), reference_point(s)) for s in scene["structures"]]
    return out
