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
at rest after 183.9 s, no outflow.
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


def _scene_and_speed_bound():
    """The msh2021 grid and, per node, the speed bound sqrt(2 g (eta_max -
    b)) + 2 sqrt(g H_max) of the reliability issue, from the highest initial
    free surface eta_max and the largest initial thickness."""
    scene = msh2021_or_skip()
    grid = scene[0] if isinstance(scene, tuple) else scene
    bed = grid.at_node["topographic__elevation"]
    thickness = grid.at_node["mass_flow__thickness"]
    highest = (bed + thickness)[thickness > 0.0].max()
    g = 9.80665
    bound = np.sqrt(2.0 * g * np.maximum(highest - bed, 0.0)) + 2.0 * np.sqrt(
        g * thickness.max()
    )
    return grid, bound


def _run_to_rest(dry_thickness):
    """msh2021, every default but ``dry_thickness``: ``(flow, footprint,
    speed / bound)``, the footprint the cells left thicker than 0.1 m."""
    grid, bound = _scene_and_speed_bound()
    thickness = grid.at_node["mass_flow__thickness"]
    flow = CoulombMixtureFlow(grid, dry_thickness=dry_thickness)
    flow.run_until_rest(400.0)
    ratio = grid.at_node["mass_flow__max_speed"] / bound
    return flow, thickness > 0.1, ratio


def test_msh2021_answer_does_not_depend_on_dry_thickness():
    """The real-terrain issue, item 3, with the default (Coulomb) closure:
    for dry_thickness 1e-6, 1e-5, 1e-4 and 1e-3 m msh2021 comes to rest, no
    node's running maximum speed exceeds the speed bound, and the deposit's
    footprint (cells thicker than 0.1 m) is the same to a few cells.
    Measured: at rest at 183.9, 179.4, 184.5 and 186.8 s; the same 47 cells
    each time; the largest speed 4.1-5.0 m/s, at most 9.3 % of the bound."""
    flow, reference, ratio = _run_to_rest(1e-6)
    assert flow.is_at_rest and ratio.max() <= 1.0
    for dry_thickness in (1e-5, 1e-4, 1e-3):
        flow, footprint, ratio = _run_to_rest(dry_thickness)
        assert flow.is_at_rest, dry_thickness
        assert ratio.max() <= 1.0, dry_thickness
        assert np.count_nonzero(footprint != reference) <= 3, dry_thickness


def test_msh2021_command_defaults_come_to_rest():
    """The real-terrain issue, item 1: with the defaults of ``landlab-coulomb
    msh2021`` (kappa 0.65 carried as a ratio, D = 1e-5 m2/s from the paper's
    range) the films drain by (63), regain phi_bed and stop, while the
    metre-thick body keeps its pore pressure. Measured: at rest at 369.6 s, no
    outflow, largest speed 29.9 m/s; films drained to lambda = 0, the body
    kept 93 % of kappa. With D = 0, the command's default
    before, it was not at rest at 600 s: 143 cells (2,230 m3) still moving,
    films at up to 47 m/s (``docs/sensitivity.md``; 478 m/s before thin faces
    moved their mass, ``docs/decisions/face-velocity-of-thin-cells.md``)."""
    from landlab_coulomb.cli import MSH2021_DEFAULTS

    grid, bound = _scene_and_speed_bound()
    thickness = grid.at_node["mass_flow__thickness"]
    g = 9.80665
    parameters = {k: v for k, v in MSH2021_DEFAULTS.items() if k != "max_time"}
    kappa = parameters["pore_pressure_ratio"]
    flow = CoulombMixtureFlow(grid, **parameters)
    volume = flow.volume
    elapsed = flow.run_until_rest(MSH2021_DEFAULTS["max_time"])
    assert flow.is_at_rest and elapsed < MSH2021_DEFAULTS["max_time"]
    assert flow.outflow_volume == 0.0
    assert abs(flow.volume - volume) <= 1e-9 * volume
    assert (grid.at_node["mass_flow__max_speed"] <= bound).all()
    lam = grid.at_node["mass_flow__basal_pore_pressure"] / np.where(
        thickness > 0.0, 2000.0 * g * thickness, np.inf
    )
    films = (thickness > 1e-6) & (thickness < 0.01)
    body = thickness > 1.0
    assert films.any() and body.any()
    # Measured: films (284 cells, 1 um to 1 cm) lambda <= 2.4e-13; the body
    # (73 cells over 1 m) 0.607 by volume, 0.93 kappa.
    assert lam[films].max() <= 0.01 * kappa
    assert np.average(lam[body], weights=thickness[body]) >= 0.9 * kappa
