"""Second order in time on a slope (issue 9, item 3).

A frictionless hump (0.1 m film + 0.5 m Gaussian, 5 m wide) on a 20 degree
plane, 1 m cells in a 3-row strip with closed sides, hydrostatic closure, run
for 0.6 s at CFL 0.4, 0.2 and 0.1 on the same grid; the error is the L1 mean
of the thickness along the strip against CFL 0.0125.

Measured (this set-up, ``tests/fv/test_time_order.py``): with the bed-slope
force on the post-flux mass, L1 errors 1.8e-4 / 9.1e-5 / 4.4e-5 m, observed
orders 0.98 and 1.06; with the stage's input mass in wet cells, 4.6e-5 /
1.1e-5 / 2.8e-6 m, orders 2.03 and 2.01 (3.9x less error at CFL 0.4; over
1 s on a 60-cell strip: 6.1e-4 -> 7.6e-5 m, orders 1.02/1.08 -> 2.03/2.02).
"""

import numpy as np
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow


def _hump_on_plane(cfl, theta=20.0, duration=0.6, n=50):
    grid = RasterModelGrid((3, n), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(False, True, False, True)
    x = grid.x_of_node
    grid.add_field("topographic__elevation", -x * np.tan(np.radians(theta)), at="node")
    grid.add_field(
        "mass_flow__thickness",
        0.1 + 0.5 * np.exp(-(((x - 15.0) / 5.0) ** 2)),
        at="node",
    )
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=0.0, internal_friction_angle=0.0,
        earth_pressure="hydrostatic", lateral_viscous_stress=False,
        curvature=False, cfl=cfl,
    )  # fmt: skip
    flow.run_one_step(duration)
    return grid.at_node["mass_flow__thickness"].reshape(3, n)[1].copy()


def test_second_order_in_time_on_a_20_degree_plane():
    reference = _hump_on_plane(0.0125)
    errors = [np.abs(_hump_on_plane(cfl) - reference).mean() for cfl in (0.4, 0.2, 0.1)]
    orders = [np.log2(errors[i] / errors[i + 1]) for i in range(2)]
    assert min(orders) >= 1.8, (errors, orders)
