"""PySPH peer for `sph-ros bench`: PySPH's own 2D dam break example (1 m x 2 m column, 4 m x 4 m tank,
WCSPH scheme with its defaults) at a chosen dx, with h = hdx dx and m = rho0 dx^2 taken from that dx
(the stock example keeps them from its default dx = 0.03 when --dx changes). --c0 sets the speed of
sound (the example's own is 10 sqrt(2 g H) = 62.6 m/s; `sph-ros bench` passes its scene's 10 sqrt(g H)
= 44.3 m/s, so that both codes run the same case and their simulated time per wall time compares).

Run with PySPH's interpreter, e.g.
    /tmp/pysph-venv/bin/python benchmarks/pysph_dam_break_2d.py --c0 44.29 --dx 0.005 --max-steps 200 \
        --openmp --disable-output -d /tmp/pysph_out
Prints one JSON line: particles (fluid, boundary), steps, wall time of the solver loop, simulated time,
the last time step (PySPH ramps dt up over its first n_damp = 50 steps).
"""
import json
import sys
import time

from pysph.base.utils import get_particle_array
from pysph.examples import dam_break_2d as db
from pysph.tools.geometry import get_2d_block, get_2d_tank


class DamBreakAtDx(db.DamBreak2D):
    def create_scheme(self):
        s = super().create_scheme()
        return s

    def configure_scheme(self):
        self.scheme.scheme.h0 = self.h
        super().configure_scheme()

    def create_particles(self):
        dx, h, m = self.dx, self.h, self.dx ** 2 * db.ro
        xt, yt = get_2d_tank(dx=dx, length=db.container_width, height=db.container_height, base_center=[2, 0],
                             num_layers=4)
        xf, yf = get_2d_block(dx=dx, length=db.fluid_column_width, height=db.fluid_column_height, center=[0.5, 1])
        xf += dx
        yf += dx
        fluid = get_particle_array(name="fluid", x=xf, y=yf, h=h, m=m, rho=db.ro)
        boundary = get_particle_array(name="boundary", x=xt, y=yt, h=h, m=m, rho=db.ro)
        self.scheme.setup_properties([fluid, boundary])
        self.counts = (fluid.get_number_of_particles(), boundary.get_number_of_particles())
        return [fluid, boundary]


def _take_c0(argv):
    """Remove --c0 VALUE from argv (PySPH's parser does not know it) and set the example's c0 and B."""
    if "--c0" in argv:
        k = argv.index("--c0")
        db.co = float(argv[k + 1])
        db.B = db.co * db.co * db.ro / db.gamma
        del argv[k:k + 2]


if __name__ == "__main__":
    _take_c0(sys.argv)
    app = DamBreakAtDx()
    t0 = time.perf_counter()
    app.run()
    wall = time.perf_counter() - t0
    print(json.dumps({"fluid": app.counts[0], "boundary": app.counts[1], "steps": app.solver.count,
                      "wall_s": wall, "t": app.solver.t, "dt": app.solver.dt, "c0": db.co}), file=sys.stderr)
