"""msh2021 (the bundled Mount St. Helens scene, 10 m cells) with every default
comes to rest in finite time, with either closure.

Hydrostatic: a 1 cm deposit on a bench fed a 0.02 mm film sliding below it
through the HLL mass flux for ever (not at rest at 600 s); with the free face
below a held cell's bed (``docs/decisions/free-face-below-the-bed.md``) it is
at rest after 200.5 s, no outflow.

Coulomb: two thick cells (2.52 m and 1.94 m, nodes 6662 and 6986) crept for
ever (4.2e-7 m/s at 1200 s): the earth-pressure projection runs before basal
friction and shared their held neighbours' trial velocities with them through
locked faces. With the rest test of the Coulomb closure (a static state that
holds them exists, ``docs/decisions/rest-by-static-admissibility.md``) it is
at rest after 171.0 s, no outflow.
"""

import numpy as np
import pytest
from conftest import msh2021_or_skip

from landlab_coulomb import CoulombMixtureFlow

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("closure", ["hydrostatic", "coulomb"])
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
