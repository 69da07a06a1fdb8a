"""The wave speed of the time step: sqrt(k_eff g_0 H) with k = max(1, k_act).

The HLL flux carries k = 1, the explicit part (k_act - 1) P of the earth
pressure adds to it where k_act > 1, and the rest up to k_pass is the implicit
projection, which needs no step limit
(docs/decisions/wave-speed-of-the-explicit-stress.md). The study with k_pass in
the wave speed is ``benchmarks/cfl_wave_speed.py``; the study-only kernel set
``KPassWaveSpeed`` (``benchmarks/k_pass_wave_speed.py``) keeps that rule.
"""

import math

import numpy as np
import pytest
from cfl_wave_speed import collision, extrema, profile, total_variation
from k_pass_wave_speed import KPassWaveSpeed

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb import analytic as an
from landlab_coulomb.scenes import looped_strip

G = 9.80665


def _block(phi_int, phi_bed, kappa, earth_pressure="coulomb"):
    """A 1 m block, 2 m long, at rest on a flat strip of 1/8 m cells."""
    grid = looped_strip(34, 0.125)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    core = grid.core_nodes
    h[core[(grid.x_of_node[core] > 1.0) & (grid.x_of_node[core] < 3.0)]] = 1.0
    return CoulombMixtureFlow(
        grid,
        internal_friction_angle=phi_int,
        bed_friction_angle=phi_bed,
        pore_pressure_ratio=kappa,
        earth_pressure=earth_pressure,
    )


@pytest.mark.parametrize(
    "phi_int, phi_bed, kappa, earth_pressure",
    [
        (40.0, 10.0, 0.0, "coulomb"),  # k_act 0.27, k_pass 4.55: k = 1
        (30.0, 29.0, 0.0, "coulomb"),  # k_act 1.29 > 1: the explicit part
        (30.0, 29.0, 0.5, "coulomb"),  # blended with the pore fluid
        (40.0, 10.0, 0.0, "hydrostatic"),
    ],
)
def test_time_step_has_the_wave_speed_of_the_explicit_stress(
    phi_int, phi_bed, kappa, earth_pressure
):
    """On a flat bed g_0 = g, so the first step of a block at rest is cfl /
    (2 a / dx) with a = sqrt(k_eff g H), k_eff = 1 + (max(1, k_act) - 1)(1 -
    lambda): 2.13 times the step of the k_pass rule at 40/10 deg, 1.13 times at
    30/29 deg."""
    flow = _block(phi_int, phi_bed, kappa, earth_pressure)
    k_act, k_pass = an.earth_pressure_coefficients(phi_int, phi_bed)
    k = max(1.0, float(k_act)) if earth_pressure == "coulomb" else 1.0
    k_eff = 1.0 + (k - 1.0) * (1.0 - kappa)
    expected = 0.45 / (2.0 * math.sqrt(k_eff * G * 1.0) / 0.125)
    assert flow.calc_time_step() == pytest.approx(expected, rel=1e-12)
    if earth_pressure == "coulomb":
        assert k_pass > k_eff + 0.5  # the old rule would fail the line above


def test_head_on_collision_takes_fewer_steps_and_stays_stable():
    """Two 1 m blocks meeting head-on at +-3 m/s on a flat strip (phi_int 40,
    phi_bed 10 deg: k_pass 4.55, the faces between them passive), 1/16 m
    cells, 0.4 s through the collision. The k_pass rule of the time step takes
    1.81 times the sub-steps (measured 226 against 125); with the new rule the
    volume is exact, every projection settles, the speed stays below the
    initial 3 m/s plus 2 sqrt(g H0) (measured 4.82 m/s against 4.89), the total
    variation of H is within 0.3 % of the k_pass rule's (measured +0.28 %;
    the k_pass rule itself at cfl 0.9: +0.28 %), with no extra extrema (11
    both), and the final H differs by 0.47 % of the volume in L1 (the k_pass
    rule at cfl 0.9 against 0.45: 0.56 %)."""
    runs = {}
    for name, backend in (("new", None), ("k_pass", KPassWaveSpeed())):
        kw = {} if backend is None else {"backend": backend}
        grid, flow, _ = collision(10.0, dx=1.0 / 16, **kw)
        volume = flow.volume
        flow.run_one_step(0.4)
        runs[name] = (grid, flow)
        assert flow.volume == pytest.approx(volume, rel=1e-14, abs=0.0)
        assert flow.unsettled_projection_count == 0
        assert all(np.all(np.isfinite(grid.at_node[n])) for n in grid.at_node)
        assert grid.at_node["mass_flow__max_speed"].max() < 3.0 + 2.0 * math.sqrt(G)
    (grid, flow), (old_grid, old_flow) = runs["new"], runs["k_pass"]
    assert old_flow.substep_count >= 1.3 * flow.substep_count
    speed = grid.at_node["mass_flow__max_speed"].max()
    assert speed <= old_grid.at_node["mass_flow__max_speed"].max()
    assert total_variation(grid, True) <= 1.004 * total_variation(old_grid, True)
    assert extrema(grid, True) <= extrema(old_grid, True)
    h, old_h = profile(grid), profile(old_grid)
    assert np.abs(h - old_h).sum() < 0.007 * old_h.sum()
