"""Earth pressure and transverse shear cross looped seams (issue 9, item 4):
periodic grid lines are solved as cyclic chains, and a wet run across the
seam as one chain that wraps.

A hump (1.5 m, 8 m wide, on dry ground or on a 0.2 m layer) on a flat bed
looped in x and y (40 x 6 core cells, 1 m), phi_bed = 5 deg, phi_int = 35 deg,
0.6 s: the hump centred on the seam, shifted back by half a period, against
the same hump centred mid-domain. Measured (max |dH|, m; peak 1.23 m and
1.44 m): with the chains ending at the seam, 0.18 on dry ground (a run that
wraps) and 0.23 on the layer (a fully wet, cyclic line) with the Coulomb
closure, 0 with the hydrostatic one; with cyclic chains 0 with both closures
(the test allows 1e-12 m).
"""

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow

NX, NY = 40, 6


def _run(centre, base, earth_pressure, duration=0.6):
    grid = RasterModelGrid((NY + 2, NX + 2), xy_spacing=1.0)
    grid.set_looped_boundaries(True, True)
    x = grid.x_of_node
    # Periodic distance to the centre (core cells at x = 1..NX, period NX).
    d = (x - centre + 0.5 * NX) % NX - 0.5 * NX
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_field(
        "mass_flow__thickness",
        np.where(np.abs(d) < 4.0, 1.5 * np.cos(0.5 * np.pi * d / 4.0) ** 2, 0.0) + base,
        at="node",
    )
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=5.0, internal_friction_angle=35.0,
        earth_pressure=earth_pressure, lateral_viscous_stress=False,
    )  # fmt: skip
    flow.run_one_step(duration)
    assert flow.unsettled_projection_count == 0
    shape = grid.shape
    h = grid.at_node["mass_flow__thickness"].reshape(shape)[1:-1, 1:-1]
    u = grid.at_node["mass_flow__x_velocity"].reshape(shape)[1:-1, 1:-1]
    return h.copy(), u.copy()


@pytest.mark.parametrize("earth_pressure", ["coulomb", "hydrostatic"])
@pytest.mark.parametrize("base", [0.0, 0.2])
def test_hump_across_the_seam_is_the_hump_away_from_it(earth_pressure, base):
    """Translation across the seam to round-off."""
    # The seam face lies between x = NX and x = 1 (x = NX + 0.5 = 0.5).
    h_seam, u_seam = _run(0.5, base, earth_pressure)
    h_mid, u_mid = _run(0.5 + NX // 2, base, earth_pressure)
    h_back = np.roll(h_seam, NX // 2, axis=1)
    u_back = np.roll(u_seam, NX // 2, axis=1)
    assert h_mid.max() < base + 1.45
    assert np.abs(h_back - h_mid).max() < 1e-12
    assert np.abs(u_back - u_mid).max() < 1e-11
