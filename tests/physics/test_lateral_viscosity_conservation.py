"""The lateral viscous stress is the divergence of a depth-integrated stress
(issue 9, item 4): it conserves momentum to round-off and dissipates energy.

Measured on the looped flat box of :func:`_looped_grid` (22 x 18 core cells,
dx = 1 m, dy = 0.5 m, random smooth H in [0.2, 1.8] m and velocities up to
1 m/s, nu = 0.05 m2/s): with the non-divergence form ``H G^-1 : grad grad u``
the cell forces summed to 0.5-1.2 % of sum |F| (seeds 0-2), and a
frictionless, hydrostatic, drag-free run changed sum(H u) by 3.2e-4 of
sum(H |u|) in 0.05 s; with the divergence form the sums are <= 7e-18 of
sum |F| and the change of sum(H u) is 0.0. The power sum(u . F) is negative
with both forms on these fields (-23 to -25 m4/s3 per unit area).
"""

import numpy as np
import pytest
from conftest import smooth_noise
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb.parameters import Parameters
from landlab_coulomb.physics.basal_rheology import COULOMB
from landlab_coulomb.physics.lateral_viscosity import lateral_viscous_force, stable_step
from landlab_coulomb.raster.neighbours import (
    CORE,
    copy_planes_to_ghosts,
    looped_twins,
    node_kinds,
)
from landlab_coulomb.state import FlowState, zeros_bed_geometry

NU = 0.05


def _looped_grid(shape=(20, 24)):
    grid = RasterModelGrid(shape, xy_spacing=(1.0, 0.5))
    grid.set_looped_boundaries(True, True)
    return grid


def _fields(shape, seed):
    rng = np.random.default_rng(seed)
    core = shape[0] - 2, shape[1] - 2
    h = np.zeros(shape)
    u = np.zeros(shape)
    v = np.zeros(shape)
    h[1:-1, 1:-1] = 1.0 + 0.8 * smooth_noise(rng, core, 1.0)
    u[1:-1, 1:-1] = smooth_noise(rng, core, 1.0, passes=1)
    v[1:-1, 1:-1] = smooth_noise(rng, core, 1.0, passes=1)
    return h, u, v


def _parameters():
    return Parameters(
        order=2, curvature=False, pressure_mode=False, first_term=False,
        density=2000.0, gravity=9.80665, dry_thickness=1e-6, dx=1.0, dy=0.5,
        diffusivity=0.0, drag_coefficient=0.0, viscosity=NU,
        denominator_floor=0.5, rheology=COULOMB,
    )  # fmt: skip


@pytest.mark.parametrize("thin", [1e-5, 1e-3, 0.5])
def test_a_thin_cell_beside_a_thick_one_stays_within_its_neighbours(thin):
    """One explicit viscous step at the stable limit keeps every velocity
    between its neighbours' (a discrete maximum principle), however thin the
    cell: the face carries the thinner cell's H, so no cell diffuses velocity
    faster than nu. With the mean of the two H the 1e-5 m cell here went from
    0 to 4,500 m/s (1 mm: 45 m/s; 0.5 m, the control, passes with both), and
    in a property-test scene a 2e-12 m cell took 3,000 m/s in one stage, so
    that the step fell to 1e-4 s and the run stalled."""
    grid = RasterModelGrid((3, 5), xy_spacing=(1.0, 0.5))
    shape = grid.shape
    kinds = node_kinds(grid.status_at_node, shape)
    h = np.zeros(shape)
    h[1, 1:-1] = [1.0, 1.0, thin]
    u = np.zeros(shape)
    u[1, 1:-1] = [1.0, 1.0, 0.0]
    state = FlowState(h, u, np.zeros(shape), np.zeros((0, *shape)))
    geometry = zeros_bed_geometry(shape)
    dt = stable_step(NU, 1.0, 0.5)
    after = []
    for c in (1, 2, 3):
        force = lateral_viscous_force(state, kinds, geometry, _parameters(), 1, c)[0]
        after.append(u[1, c] + dt * force / h[1, c])
    assert after[2] > 0.0
    assert 0.0 <= min(after) and max(after) <= 1.0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_viscous_forces_sum_to_zero_and_dissipate(seed):
    """On a looped flat box the cell forces sum to zero (each face flux enters
    its two cells with opposite signs) and their power sum(u . F) is < 0."""
    grid = _looped_grid()
    shape = grid.shape
    kinds = node_kinds(grid.status_at_node, shape)
    ghost, twin = looped_twins(kinds)
    h, u, v = _fields(shape, seed)
    copy_planes_to_ghosts((h, u, v), ghost, twin, shape)
    state = FlowState(h, u, v, np.zeros((0, *shape)))
    geometry = zeros_bed_geometry(shape)
    fx = np.zeros(shape)
    fy = np.zeros(shape)
    for r, c in zip(*np.nonzero(kinds == CORE), strict=True):
        fx[r, c], fy[r, c] = lateral_viscous_force(
            state, kinds, geometry, _parameters(), r, c
        )
    scale = np.abs(fx).sum() + np.abs(fy).sum()
    assert scale > 1.0
    assert abs(fx.sum()) <= 1e-13 * scale
    assert abs(fy.sum()) <= 1e-13 * scale
    assert (u * fx + v * fy).sum() < 0.0


def test_looped_box_conserves_momentum_with_viscosity():
    """A frictionless looped flat box, hydrostatic closure, drag off: sum(H u)
    is kept to round-off over 0.05 s with the lateral viscous stress on, and
    the kinetic plus potential energy does not rise."""
    grid = _looped_grid()
    shape = grid.shape
    h, u, v = _fields(shape, 3)
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_field("mass_flow__thickness", h.reshape(-1).copy(), at="node")
    grid.add_field("mass_flow__x_velocity", u.reshape(-1).copy(), at="node")
    grid.add_field("mass_flow__y_velocity", v.reshape(-1).copy(), at="node")
    # A large viscosity, so that the term matters in 0.05 s.
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=0.0, internal_friction_angle=0.0,
        earth_pressure="hydrostatic", fluid_viscosity=NU * 2000.0 / 0.4,
        fluid_volume_fraction=0.4, lateral_viscous_stress=True, curvature=False,
    )  # fmt: skip
    stepper = flow._stepper
    assert stepper.parameters.viscosity == pytest.approx(NU)
    stepper.parameters = stepper.parameters._replace(drag_coefficient=0.0)
    core = grid.core_nodes

    def totals():
        h = grid.at_node["mass_flow__thickness"][core]
        u = grid.at_node["mass_flow__x_velocity"][core]
        v = grid.at_node["mass_flow__y_velocity"][core]
        energy = 0.5 * (h * (u * u + v * v) + 9.80665 * h * h).sum()
        return (h * u).sum(), (h * v).sum(), np.abs(h * u).sum(), energy

    px0, py0, scale, e0 = totals()
    flow.run_one_step(0.05)
    px1, py1, _, e1 = totals()
    assert abs(px1 - px0) <= 1e-13 * scale
    assert abs(py1 - py0) <= 1e-13 * scale
    assert e1 <= e0
