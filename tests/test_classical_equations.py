"""The classical shallow-water equations, ``terrain_metric=False``
(speed-against-accuracy issue): Thacker's bowl to its exact solution, which the
terrain formulation does not have, and the metric's own effect beside it."""

import math

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb.analytic import G, thacker_planar_bowl
from landlab_coulomb.scenes import thacker_bowl


def _bowl_error(cells, terrain_metric):
    """Thacker's planar bowl (a = 1, h0 = 0.1, sigma = 0.5) on [-2, 2]^2 over
    one period: ``(relative L1 error of H, relative volume error)``, the L1
    error ``sum |H - H_exact| / sum H_exact`` over the core cells."""
    grid = thacker_bowl(cells)
    x, y = grid.x_of_node, grid.y_of_node
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=0.0, earth_pressure="hydrostatic",
        curvature=False, lateral_viscous_stress=False,
        terrain_metric=terrain_metric,
    )  # fmt: skip
    volume = flow.volume
    flow.run_one_step(2.0 * math.pi / math.sqrt(2.0 * G * 0.1))
    exact, *_ = thacker_planar_bowl(x, y, flow.time)
    core = grid.core_nodes
    error = np.abs(grid.at_node["mass_flow__thickness"][core] - exact[core]).sum()
    drift = abs(flow.volume + flow.outflow_volume - volume) / volume
    return error / exact[core].sum(), drift


def test_thacker_bowl_converges_with_the_classical_equations():
    """Measured, relative L1 after one period, 50^2 / 100^2 / 200^2 cells:
    classical 0.0517 / 0.0178 / 0.0062 (order 1.5), volume exact; with the
    terrain metric (g_0 = g / (1 + grad(b) . grad(eta)), 3-4 % from g on this
    bowl, which Thacker's solution does not have) 0.0676 / 0.0388 / 0.0307,
    levelling off. 200^2 is run by ``benchmarks/thacker_bowl.py``."""
    coarse, drift_coarse = _bowl_error(50, False)
    fine, drift_fine = _bowl_error(100, False)
    metric, drift_metric = _bowl_error(100, True)
    assert max(drift_coarse, drift_fine, drift_metric) < 1e-12
    assert fine < 0.02
    assert math.log2(coarse / fine) > 1.4
    # The metric's own effect: over twice the classical error at 100^2.
    assert metric > 2.0 * fine


def test_classical_slab_accelerates_at_g_tan_theta():
    """Without the metric a slab on a 30 degree plane with phi_bed = 20
    degrees gains horizontal speed at g (tan(theta) - tan(phi_bed)) exactly
    (the terrain formulation: g cos(theta)^2 (tan(theta) - tan(phi_bed)))."""
    theta, phi = math.radians(30.0), math.radians(20.0)
    grid = RasterModelGrid((40, 40), xy_spacing=1.0)
    grid.add_field(
        "topographic__elevation", -math.tan(theta) * grid.x_of_node, at="node"
    )
    h = grid.add_zeros("mass_flow__thickness", at="node")
    interior = (np.abs(grid.x_of_node - 19.5) < 15) & (
        np.abs(grid.y_of_node - 19.5) < 15
    )
    h[interior] = 1.0
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=20.0, earth_pressure="hydrostatic",
        curvature=False, lateral_viscous_stress=False, terrain_metric=False,
    )  # fmt: skip
    flow.run_one_step(0.5)
    centre = (np.abs(grid.x_of_node - 19.5) < 2) & (np.abs(grid.y_of_node - 19.5) < 2)
    u = grid.at_node["mass_flow__x_velocity"][centre]
    expected = G * (math.tan(theta) - math.tan(phi)) * flow.time
    # Measured: within 1.4e-12 (round-off of the sub-steps' sum); the
    # terrain formulation would give cos(theta)^2 = 0.75 of it.
    assert u == pytest.approx(expected, rel=1e-11)
    assert np.all(np.abs(grid.at_node["mass_flow__y_velocity"][centre]) < 1e-12)
