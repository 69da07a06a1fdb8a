"""Static piles, collapse and arrest, and the energy balance (DESIGN sections 3, 5).

Measured on the development machine (2 shared cores, numba on one thread); the
numbers quoted in the docstrings are what the bounds were set from.
"""

import math

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow

RHO = 2000.0
G = 9.80665


def _cone_scene(n, dx, slope, phi, H0=None, R0=None, tilt_deg=0.0, order=2):
    """A cone of surface slope ``slope`` (apex H0, or base radius R0) centred on
    an n x n grid, on a plane falling in +x at ``tilt_deg``."""
    grid = RasterModelGrid((n, n), xy_spacing=dx)
    x = grid.x_of_node - grid.x_of_node.mean()
    y = grid.y_of_node - grid.y_of_node.mean()
    if H0 is None:
        H0 = slope * R0
    H = np.maximum(0.0, H0 - slope * np.hypot(x, y))
    z = 10.0 - math.tan(math.radians(tilt_deg)) * x
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("mass_flow__thickness", H.copy(), at="node")
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=phi, earth_pressure="hydrostatic", order=order
    )
    return grid, flow, H


def _steepest_surface_slope(grid):
    """Largest centred |grad eta| over cells whose 4 neighbours are wet and whose
    thickness is at least 5 % of the maximum."""
    H = grid.at_node["mass_flow__thickness"].reshape(grid.shape)
    z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    eta = z + H
    wet = H > 0.0
    inner = (slice(1, -1), slice(1, -1))
    ok = (
        wet[1:-1, 2:]
        & wet[1:-1, :-2]
        & wet[2:, 1:-1]
        & wet[:-2, 1:-1]
        & (H[inner] >= 0.05 * H.max())
    )
    gx = (eta[1:-1, 2:] - eta[1:-1, :-2]) / (2.0 * grid.dx)
    gy = (eta[2:, 1:-1] - eta[:-2, 1:-1]) / (2.0 * grid.dy)
    return float(np.hypot(gx, gy)[ok].max()), int(ok.sum())


# -- 1. a stable pile stays bit-for-bit static -----------------------------------


STABLE_CONES = [
    pytest.param(0.0, id="flat"),
    # 0.6 tan(30) + tan(5) = 0.434 = 0.75 tan(30) on the downhill side.
    pytest.param(5.0, id="tilted-5deg"),
]


@pytest.mark.parametrize("tilt", STABLE_CONES)
def test_stable_cone_is_bit_for_bit_static_order2(tilt):
    """Cone slope 0.6 tan(phi), phi = 30, apex 2 m, 0.5 m cells (radius 11.5
    cells), flat or on a 5 degree plane: after 20 s simulated the thickness is
    unchanged bit for bit and every velocity is exactly 0 (measured: 0.0)."""
    phi = 30.0
    slope = 0.6 * math.tan(math.radians(phi))
    grid, flow, H = _cone_scene(41, 0.5, slope, phi, H0=2.0, tilt_deg=tilt)
    volume = flow.volume
    flow.run_one_step(20.0)
    assert flow.time == pytest.approx(20.0, rel=1e-12)
    assert np.array_equal(grid.at_node["mass_flow__thickness"], H)
    assert (grid.at_node["mass_flow__x_velocity"] == 0.0).all()
    assert (grid.at_node["mass_flow__y_velocity"] == 0.0).all()
    assert (grid.at_node["mass_flow__max_speed"] == 0.0).all()
    assert flow.is_at_rest
    assert flow.volume == volume and flow.outflow_volume == 0.0


@pytest.mark.parametrize("tilt", STABLE_CONES)
def test_stable_cone_is_bit_for_bit_static_order1(tilt):
    """DESIGN section 5 asks for a bit-for-bit static pile without naming an
    order; the same scene as above at order=1. The tilted case was a strict
    xfail ("a thin downhill rim slumps about 2 cm") whose parameter was
    wrapped twice, so it "failed" with a TypeError and hid that it holds
    (measured: H unchanged bit for bit after 20 s, 788 sub-steps)."""
    phi = 30.0
    slope = 0.6 * math.tan(math.radians(phi))
    grid, flow, H = _cone_scene(41, 0.5, slope, phi, H0=2.0, tilt_deg=tilt, order=1)
    flow.run_one_step(20.0)
    assert np.array_equal(grid.at_node["mass_flow__thickness"], H)


@pytest.mark.parametrize("tilt", STABLE_CONES)
def test_stable_cone_order1_max_speed_is_physical(tilt):
    """The hazard map of a stable cone at order=1 must not record speeds beyond
    the free-fall speed from the apex, sqrt(2 g H0) = 6.3 m/s."""
    phi = 30.0
    slope = 0.6 * math.tan(math.radians(phi))
    grid, flow, _ = _cone_scene(41, 0.5, slope, phi, H0=2.0, tilt_deg=tilt, order=1)
    flow.run_until_rest(20.0)
    assert grid.at_node["mass_flow__max_speed"].max() < math.sqrt(2.0 * G * 2.0)


@pytest.mark.parametrize("order", [1, 2])
def test_frictionless_single_cell_column_collapses(order):
    """phi_bed = 0 (shallow water): a 1 m column one cell wide on flat ground
    must spread. Measured: bit-for-bit unchanged after 1 s, is_at_rest True
    (a 1 x 2 column does collapse)."""
    grid = RasterModelGrid((9, 9), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[4 * 9 + 4] = 1.0
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=0.0, earth_pressure="hydrostatic", order=order
    )
    flow.run_one_step(1.0)
    assert h.max() < 0.5


# -- 2. an unstable pile collapses and stops at the friction angle ----------------


@pytest.mark.parametrize("order", [2, 1])
@pytest.mark.parametrize("phi", [25.0, 30.0])
def test_steep_cone_collapses_and_stops_at_friction_angle(phi, order):
    """Cone slope 2.5 tan(phi), base radius 5 m (20 cells of 0.25 m), flat open
    grid of 30 m.

    It comes to rest exactly (run_until_rest returns before max_time = 60 s,
    is_at_rest, every velocity exactly 0), conserves volume, and the steepest
    deposit slope lies in [0.85, 1.15] tan(phi). Measured slope / tan(phi):
    0.957 (order 2) and 0.992 (order 1) for both 25 and 30 degrees; rest after
    2.0-2.3 s; no outflow.
    """
    tan_phi = math.tan(math.radians(phi))
    grid, flow, H = _cone_scene(121, 0.25, 2.5 * tan_phi, phi, R0=5.0, order=order)
    initial_slope, _ = _steepest_surface_slope(grid)
    assert initial_slope > 2.0 * tan_phi  # the release really is unstable
    volume = flow.volume
    elapsed = flow.run_until_rest(60.0)
    assert elapsed < 60.0
    assert flow.is_at_rest
    assert (grid.at_node["mass_flow__x_velocity"] == 0.0).all()
    assert (grid.at_node["mass_flow__y_velocity"] == 0.0).all()
    assert flow.outflow_volume == 0.0
    assert abs(flow.volume - volume) <= 1e-12 * volume
    assert grid.at_node["mass_flow__thickness"].max() < 0.5 * H.max()
    slope, cells = _steepest_surface_slope(grid)
    assert cells > 1000
    assert 0.85 * tan_phi <= slope <= 1.15 * tan_phi, slope / tan_phi
    # A deposit stays put: another 5 s change nothing.
    deposit = grid.at_node["mass_flow__thickness"].copy()
    flow.run_one_step(5.0)
    assert np.array_equal(grid.at_node["mass_flow__thickness"], deposit)


# -- 3. energy --------------------------------------------------------------------


def _energy(grid):
    """Kinetic (rho H |V|^2 / 2) plus potential (rho g H (b + H/2)) energy on the
    core cells (J). |V| is the along-bed speed, V_z = u . grad b."""
    core = grid.core_nodes
    z = grid.at_node["topographic__elevation"]
    zz = z.reshape(grid.shape)
    bx = np.zeros(grid.shape)
    by = np.zeros(grid.shape)
    bx[:, 1:-1] = (zz[:, 2:] - zz[:, :-2]) / (2.0 * grid.dx)
    by[1:-1, :] = (zz[2:, :] - zz[:-2, :]) / (2.0 * grid.dy)
    H = grid.at_node["mass_flow__thickness"][core]
    u = grid.at_node["mass_flow__x_velocity"][core]
    v = grid.at_node["mass_flow__y_velocity"][core]
    w = u * bx.reshape(-1)[core] + v * by.reshape(-1)[core]
    kinetic = 0.5 * RHO * H * (u * u + v * v + w * w)
    potential = RHO * G * H * (z[core] + 0.5 * H)
    area = grid.dx * grid.dy
    return float(kinetic.sum() * area), float(potential.sum() * area)


@pytest.mark.parametrize("order", [2, 1])
def test_energy_falls_with_bounded_step_rise(order):
    """Collapse of a steep cone (slope 2.5 tan 25, R0 = 4 m) on a 10 degree
    plane with bumps 0.2 sin(2 pi x/6) cos(2 pi y/6) (steepest bed 0.38 <
    tan 25 = 0.47), closed walls, 0.5 m cells; one run_one_step per
    calc_time_step() until rest.

    Measured: order 2 rests after 160 steps (4.0 s), order 1 after 92 (2.3 s);
    peak kinetic energy 2.6 % / 1.4 % of E0; no step raised the energy at all
    (largest step change exactly 0, from the final at-rest step). Asserted:
    every step-to-step rise is below 1e-9 of the energy dissipated over the run
    (a datum-independent scale), total energy falls, KE ends at exactly 0.
    """
    phi, n, dx = 25.0, 49, 0.5
    grid = RasterModelGrid((n, n), xy_spacing=dx)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    x = grid.x_of_node - grid.x_of_node.mean()
    y = grid.y_of_node - grid.y_of_node.mean()
    z = (
        5.0
        - math.tan(math.radians(10.0)) * x
        + 0.2 * np.sin(2 * np.pi * x / 6.0) * np.cos(2 * np.pi * y / 6.0)
    )
    slope = 2.5 * math.tan(math.radians(phi))
    H = np.maximum(0.0, slope * (4.0 - np.hypot(x + 5.0, y)))
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("mass_flow__thickness", H, at="node")
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=phi, earth_pressure="hydrostatic", order=order
    )
    volume = flow.volume
    energies = [sum(_energy(grid))]
    peak_kinetic = 0.0
    for _ in range(2000):
        dt = flow.calc_time_step()
        assert math.isfinite(dt) and dt > 0.0
        flow.run_one_step(dt)
        kinetic, potential = _energy(grid)
        peak_kinetic = max(peak_kinetic, kinetic)
        energies.append(kinetic + potential)
        if flow.is_at_rest:
            break
    assert flow.is_at_rest, "did not come to rest within 2000 steps"
    energies = np.array(energies)
    dissipated = energies[0] - energies[-1]
    assert dissipated > peak_kinetic > 0.0, (dissipated, peak_kinetic)
    rises = np.diff(energies)
    assert rises.max() <= 1e-9 * dissipated, rises.max() / dissipated
    assert _energy(grid)[0] == 0.0
    assert flow.outflow_volume == 0.0
    assert abs(flow.volume - volume) <= 1e-12 * volume


# -- spurious speeds and over-stable cliffs (regressions of fixed defects) --------


@pytest.mark.parametrize("order", [1, 2])
def test_step_reproducer_speed_is_physical(order):
    """Minimal reproducer, one row of three core cells behind walls:
    A (bed 0, H 0.1, phi 0) | B (bed 0.05, dry) | C (bed 1, H 2, phi 30).
    C is held by friction, A's surface is above B's bed, so A trickles into B
    while C's Riemann pressure pushes on B. Measured after one CFL step
    (0.051 s): H_B = 5.6e-4 m and u_B = -530 m/s; the next step's dt falls
    60-fold (0.051 -> 0.00085 s). Physical bound: free fall from C's surface,
    sqrt(2 g 2.95) = 7.6 m/s."""
    grid = RasterModelGrid((3, 5), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    z = grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    phi = np.full(grid.number_of_nodes, 30.0)
    z[6], h[6], phi[6] = 0.0, 0.1, 0.0
    z[7] = 0.05
    z[8], h[8] = 1.0, 2.0
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=phi, earth_pressure="hydrostatic", order=order
    )
    flow.run_one_step(flow.calc_time_step())
    assert h[7] > 0.0
    assert abs(grid.at_node["mass_flow__x_velocity"][7]) < math.sqrt(2 * G * 2.95)


@pytest.mark.parametrize("order", [1, 2])
def test_block_collapse_max_speed_is_physical(order):
    """The component docstring's scene (a 1 m block, 4 x 4 cells of 1 m, flat,
    phi = 10, open edges), 0.5 s: mass_flow__max_speed must stay below the
    frictionless dam-break front speed 2 sqrt(g H0) = 6.3 m/s. Measured:
    78.3 m/s at node 14 (row 1), where a cell received 2.7e-5 m next to a
    static neighbour; the largest current speed is 1.8-4.6 m/s."""
    grid = RasterModelGrid((10, 10), xy_spacing=1.0)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[(np.abs(grid.x_of_node - 4.5) < 2) & (np.abs(grid.y_of_node - 4.5) < 2)] = 1.0
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=10.0, earth_pressure="hydrostatic", order=order
    )
    flow.run_one_step(0.5)
    assert grid.at_node["mass_flow__max_speed"].max() < 2.0 * math.sqrt(G * 1.0)


@pytest.mark.parametrize(
    "order",
    [
        pytest.param(1, id="order1"),
        pytest.param(
            2,
            id="order2",
        ),
    ],
)
def test_steep_cone_max_speed_is_physical(order):
    """The steep-cone collapse above (phi = 30, apex 7.2 m): the hazard map
    mass_flow__max_speed must stay below 2 sqrt(g H0) = 16.8 m/s. Measured:
    order 1 3.5 m/s; order 2 367 m/s, set at t = 0.0067 s in a rim cell that got
    2.4e-6 m from a moving neighbour beside a static 0.28 m rim cell."""
    phi = 30.0
    tan_phi = math.tan(math.radians(phi))
    grid, flow, H = _cone_scene(121, 0.25, 2.5 * tan_phi, phi, R0=5.0, order=order)
    flow.run_until_rest(60.0)
    assert grid.at_node["mass_flow__max_speed"].max() < 2.0 * math.sqrt(G * H.max())


@pytest.mark.parametrize("order", [1, 2])
def test_vertical_walled_block_steeper_than_phi_collapses(order):
    """A 4 x 4-cell block 1.5 m high with vertical sides on 1 m cells, phi = 20:
    even the centred slope across its edge cells, H / (2 dx) = 0.75, is twice
    tan(20) = 0.36, so it must slump within 5 s."""
    grid = RasterModelGrid((14, 14), xy_spacing=1.0)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[(np.abs(grid.x_of_node - 6.5) < 2) & (np.abs(grid.y_of_node - 6.5) < 2)] = 1.5
    before = h.copy()
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=20.0, earth_pressure="hydrostatic", order=order
    )
    flow.run_one_step(5.0)
    assert not np.array_equal(h, before)


def test_slow_coulomb_layer_comes_to_rest():
    """The transverse shear adds no kinetic energy: a fully wet 1-1.5 m layer
    on a wavy bed (mean slope 0.05, bumps of 2 m) with phi_bed = 5 deg, whose
    fall lines lie off the grid axes, comes to rest under the Coulomb closure.
    With the fall-line frame's extension as an unclamped target the shear
    drove it: its kinetic energy grew from 9e-7 to 2.7e-6 m4/s2 per unit
    density over 6 s, 60-75 cells creeping at up to 4.6e-4 m/s (measured on
    this scene); with the target clamped to the trial strain it is at rest
    after 0.5 s."""
    n = 128
    grid = RasterModelGrid((n, n), xy_spacing=1.0)
    x, y = grid.x_of_node, grid.y_of_node
    centre = 0.5 * (n - 1)
    bump = np.exp(-((x - centre) ** 2 + (y - centre) ** 2) / (0.03 * n * n))
    grid.add_field(
        "topographic__elevation",
        0.05 * x + 2.0 * np.sin(x / 20.0) * np.cos(y / 15.0),
        at="node",
    )
    grid.add_field("mass_flow__thickness", 1.0 + 0.5 * bump, at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    flow = CoulombMixtureFlow(grid, bed_friction_angle=5.0, earth_pressure="coulomb")
    assert flow.run_until_rest(6.0) < 6.0
    assert flow.is_at_rest


def test_weak_cell_in_a_held_slab_stops():
    """A 0.5 m slab on a 30 deg plane (2 m cells, looped across, dry beyond
    its ends), phi_bed 34 deg except one column of 29 deg, phi_int 35 deg,
    Coulomb: the weak column cannot hold itself, its held neighbours can hold
    it (a static state exists), so the slab is at rest after its first step,
    in which its neighbours' thickness changed by 0.39 mm. Before the rest
    test of the Coulomb closure the weak column still moved at 0.009 m/s
    after 20 s and 2e-4 m/s after 80 s, and had thinned its upslope
    neighbour by 9 cm (docs/decisions/rest-by-static-admissibility.md)."""
    grid = RasterModelGrid((3, 14), xy_spacing=2.0)
    grid.set_looped_boundaries(True, False)
    column = np.round(grid.x_of_node / 2.0).astype(int)
    grid.add_field(
        "topographic__elevation",
        -math.tan(math.radians(30.0)) * grid.x_of_node,
        at="node",
    )
    thickness = grid.add_zeros("mass_flow__thickness", at="node")
    thickness[(column >= 3) & (column <= 10)] = 0.5
    before = thickness.copy()
    phi = np.where(column == 7, 29.0, 34.0)
    flow = CoulombMixtureFlow(
        grid,
        bed_friction_angle=phi,
        internal_friction_angle=35.0,
        earth_pressure="coulomb",
    )
    assert flow.run_until_rest(20.0) < 1.0
    assert flow.is_at_rest and flow.substep_count == 1
    assert np.abs(thickness - before).max() < 1e-3
    for name in ("mass_flow__x_velocity", "mass_flow__y_velocity"):
        assert (grid.at_node[name] == 0.0).all()
