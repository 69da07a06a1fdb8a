"""msh2021 (the bundled Mount St. Helens scene, 10 m cells) with every default
comes to rest in finite time, with either closure.

Hydrostatic: a 1 cm deposit on a bench fed a 0.02 mm film sliding below it
through the HLL mass flux for ever (not at rest at 600 s); with the free face
below a held cell's bed (``docs/decisions/free-face-below-the-bed.md``) it is
at rest after 200.5 s, no outflow.

Coulomb: two thick cells (2.52 m and 1.94 m, nodes 6662 and 6986) still creep
after 150 s at 1e-3 to 1e-5 m/s, decaying by e every 60-170 s (node 6662 alone
at 4.2e-7 m/s at 1200 s). In each stage the explicit update leaves them nearly at rest
(1.8e-4 m/s), the earth-pressure projection then gives them 0.4-0.8 m/s,
shared through locked faces from their held neighbours' trial velocities
(which have not yet met friction), and basal friction takes all but 1e-3 of
it: the splitting of internal stresses before friction, not a face rule.
Letting held cells enter the projection at rest (trial set aside and added
back) stops msh2021 at 883 s but makes the L0/64 column collapse
(test_earth_pressure_and_shear) creep until 11 s; alternating block sweeps of
the two projections did not converge. A strict xfail until the joint
projection is decided.
"""

import numpy as np
import pytest
from conftest import msh2021_or_skip

from landlab_coulomb import CoulombMixtureFlow

pytestmark = pytest.mark.slow


@pytest.mark.parametrize(
    "closure",
    [
        "hydrostatic",
        pytest.param(
            "coulomb",
            marks=pytest.mark.xfail(
                strict=True,
                reason="two thick cells creep under the earth-pressure "
                "projection before friction (module docstring)",
            ),
        ),
    ],
)
def test_msh2021_comes_to_rest(closure):
    scene = msh2021_or_skip()
    grid = scene[0] if isinstance(scene, tuple) else scene
    flow = CoulombMixtureFlow(grid, earth_pressure=closure)
    volume = flow.volume
    elapsed = flow.run_until_rest(400.0)
    assert flow.is_at_rest, np.flatnonzero(
        np.hypot(grid.at_node["mass_flow__x_velocity"],
                 grid.at_node["mass_flow__y_velocity"]) > 0.0
    )  # fmt: skip
    assert elapsed < 400.0
    assert (grid.at_node["mass_flow__x_velocity"] == 0.0).all()
    assert (grid.at_node["mass_flow__y_velocity"] == 0.0).all()
    assert abs(flow.volume + flow.outflow_volume - volume) <= 1e-9 * volume
