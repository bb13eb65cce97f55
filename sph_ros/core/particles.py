"""Particle kinds and the structure-of-arrays particle set."""
from dataclasses import dataclass

import numpy as np

FLUID = 0
WALL = 1  # fixed dynamic boundary (tank, slopes)
PISTON = 2  # moving dynamic boundary driven by a wavemaker
STRUCTURE = 3  # fixed dynamic boundary whose force is measured
REMOVED = -1  # left the domain; excluded from the computation

KIND_NAMES = {FLUID: "fluid", WALL: "wall", PISTON: "piston", STRUCTURE: "structure", REMOVED: "removed"}


@dataclass
class ParticleSet:
    """Particles as parallel arrays; boundary particles keep their base position pos0.

    body: index of the wavemaker (PISTON) or structure (STRUCTURE) a particle belongs to, else -1.
    normal: unit normal of a boundary particle pointing into the fluid; area: its tributary area
    (length in 2D, per unit width) on the wetted face, zero for inner layers; depth: its distance
    behind the face along the normal (half a spacing for the wetted row), where mDBC puts its ghost
    node at twice that distance in front (core/mdbc.py).
    """

    pos: np.ndarray
    vel: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    h: np.ndarray
    kind: np.ndarray
    body: np.ndarray
    normal: np.ndarray
    area: np.ndarray
    depth: np.ndarray
    relax: np.ndarray  # 1 where the boundary density is relaxed (seed eq. 18), else 0
    pos0: np.ndarray
    pid: np.ndarray

    FIELDS = ("pos", "vel", "rho", "mass", "h", "kind", "body", "normal", "area", "depth", "relax", "pos0", "pid")

    @property
    def n(self):
        return self.rho.shape[0]

    @property
    def dim(self):
        return self.pos.shape[1]

    def permute(self, perm):
        for name in self.FIELDS:
            setattr(self, name, np.ascontiguousarray(getattr(self, name)[perm]))

    @staticmethod
    def concat(parts):
        return ParticleSet(**{f: np.concatenate([getattr(p, f) for p in parts]) for f in ParticleSet.FIELDS})
