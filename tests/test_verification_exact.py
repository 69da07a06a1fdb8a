"""Verification of CoulombMixtureFlow against exact solutions (DESIGN section 5).

Every check compares the solver with a closed-form solution from
``landlab_coulomb.analytic`` (written and tested independently), or with a finer
run of the solver itself (self-convergence). Thresholds are stated with the error
measured when the test was written, so that a regression of the solver shows up as
a failure rather than as a silently looser answer.

1. Sliding slab, (46): finite uniform slabs on planes of 0, 20, 35 and 50 degrees
   at slope azimuths 0, 30 and 90 degrees, read in the interior before the edge
   waves arrive: inviscid acceleration, viscous approach, terminal velocity and
   Coulomb arrest; with Voellmy's turbulent resistance (an option), the tanh
   approach to its terminal speed and rest below yield.
2. Mangeney et al. (2000) dam break on an inclined plane (``k = 1``) in slope
   coordinates, with self-convergence.
3. Ritter's frictionless dam break, with its convergence order, and a lake at rest
   over rough random topography.

Conventions (DESIGN section 2): ``mass_flow__thickness`` is the vertical thickness
H; the bed-normal thickness is h = H cos(theta); the velocity fields are the
horizontal components u of the bed-tangent velocity, so on a plane the slope-
parallel speed along the fall line is |u| / cos(theta).
"""

import functools
import math

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb import analytic as an
from landlab_coulomb.scenes import mangeney_strip, plane_slab

G = 9.80665
RHO = 2000.0
VF = 0.4

SLOPES = [0.0, 20.0, 35.0, 50.0]
AZIMUTHS = [0.0, 30.0, 90.0]


# ---------------------------------------------------------------------------
# 1. Sliding slab on a plane, (46)
# ---------------------------------------------------------------------------

# The slab is a square of 2 * HALF + 1 cells of uniform thickness; the grid has
# MARGIN dry cells around it. The read region is the central 3 x 3 cells, so it
# starts HALF - 1 = 30 cells from the slab edge. The largest displacement in these
# tests (inviscid, 50 degrees, phi = 40, 1.5 s) is 4.4 m, so at least 25 cells
# remain between the read region and the (upslope) edge over every run.
# Numerical tails from the edges decay by about 1e-4 per 5 cells: on 35 degrees
# (phi = 20, H = 2 m, 1.5 s) the relative speed errors at the centre were 2e-8,
# 1e-12 and 4e-16 with 20, 25 and 30 cells between centre and edge.
HALF = 31
MARGIN = 3
SLAB_H = 1.0  # bed-normal slab thickness h (m)
# Viscosity giving tau = rho h^2 / (3 v_f mu) = 1 s for h = 1 m.
MU_TAU1 = RHO * SLAB_H**2 / (3.0 * VF * 1.0)


def _tau(mu, h=SLAB_H):
    return RHO * h**2 / (3.0 * VF * mu)


def _plane_slab(theta, azimuth, phi, v0=0.0, mu=0.0, h=SLAB_H, **options):
    """A square slab of bed-normal thickness h on b = -tan(theta) (x cos a + y sin a).

    With v0 > 0 the slab starts with slope-parallel speed v0 down the fall line:
    horizontal velocity v0 cos(theta) (cos a, sin a). ``options`` go to the
    component.

    Returns ``(grid, flow, centre, cos_theta, direction)``.
    """
    grid, centre, direction, _ = plane_slab(theta, azimuth, h, HALF, MARGIN, v0=v0)
    cos_t = math.cos(math.radians(theta))
    kwargs = {
        "bed_friction_angle": phi,
        "internal_friction_angle": phi,
        "earth_pressure": "hydrostatic",
        "order": 2,
    }
    if mu > 0.0:
        kwargs.update(fluid_viscosity=mu, lateral_viscous_stress=False)
    flow = CoulombMixtureFlow(grid, **kwargs, **options)
    return grid, flow, centre, cos_t, direction


def _slab_state(grid, centre, cos_t, direction):
    """Slope-parallel speeds, cross-fall-line velocity and bed-normal h at centre."""
    u = grid.at_node["mass_flow__x_velocity"][centre]
    v = grid.at_node["mass_flow__y_velocity"][centre]
    speed = np.hypot(u, v) / cos_t
    cross = (-u * direction[1] + v * direction[0]) / cos_t
    along = (u * direction[0] + v * direction[1]) / cos_t
    h = grid.at_node["mass_flow__thickness"][centre] * cos_t
    return speed, along, cross, h


def _slab_id(theta, azimuth):
    return f"theta{theta:g}-az{azimuth:g}"


SLAB_CASES = [(t, a) for t in SLOPES for a in AZIMUTHS]
SLAB_IDS = [_slab_id(t, a) for t, a in SLAB_CASES]


@pytest.mark.parametrize(("theta", "azimuth"), SLAB_CASES, ids=SLAB_IDS)
def test_slab_inviscid_acceleration_46(theta, azimuth):
    """Inviscid slab, phi_bed = theta - 10 deg, 1.5 s: (46) to round-off.

    Speed grows linearly, v = g cos(theta) (tan(theta) - tan(phi)) t, which the
    SSP-RK2 step integrates exactly. Measured: relative speed error <= 1.1e-15,
    cross-fall-line velocity <= 2.1e-16 of the speed, |dh| <= 2.2e-16 m.
    Bound: 1e-9 relative (any error in the frame, the friction normal stress,
    or the direction of gravity is far larger; e.g. slope-normal friction
    g cos(theta) applied to a vertical-frame drive is off by tens of percent).

    On 0 deg (phi = 20 deg) the slab starts at rest and must stay exactly at rest
    in its interior: speed exactly 0 and thickness bit-for-bit unchanged.
    """
    phi = max(theta - 10.0, 0.0) if theta > 0.0 else 20.0
    grid, flow, centre, cos_t, direction = _plane_slab(theta, azimuth, phi)
    h_before = grid.at_node["mass_flow__thickness"][centre].copy()
    flow.run_one_step(1.5)
    assert flow.time == pytest.approx(1.5, abs=1e-12)
    speed, along, cross, h = _slab_state(grid, centre, cos_t, direction)
    if theta == 0.0:
        assert np.all(speed == 0.0)
        assert np.array_equal(grid.at_node["mass_flow__thickness"][centre], h_before)
        return
    exact = float(an.translational_velocity(flow.time, SLAB_H, theta, phi))
    assert exact > 1.0
    assert np.max(np.abs(along - exact)) < 1e-9 * exact
    assert np.max(np.abs(cross)) < 1e-9 * exact
    assert np.max(np.abs(h - SLAB_H)) < 1e-12


def _viscous_run(theta, azimuth, phi, v0, mu, chunk, duration):
    grid, flow, centre, cos_t, direction = _plane_slab(
        theta, azimuth, phi, v0=v0, mu=mu
    )
    for _ in range(int(round(duration / chunk))):
        flow.run_one_step(chunk)
    speed, along, cross, h = _slab_state(grid, centre, cos_t, direction)
    exact = float(
        an.translational_velocity(
            flow.time,
            SLAB_H,
            theta,
            phi,
            fluid_viscosity=mu,
            fluid_volume_fraction=VF,
            mixture_density=RHO,
            initial_velocity=v0,
        )
    )
    err = np.max(np.abs(along - exact)) / exact
    return err, exact, np.max(np.abs(cross)), np.max(np.abs(h - SLAB_H)), flow.time


@pytest.mark.parametrize(("theta", "azimuth"), SLAB_CASES, ids=SLAB_IDS)
def test_slab_viscous_approach_46(theta, azimuth):
    """Viscous slab, tau = rho h^2 / (3 v_f mu) = 1 s, 1.5 s: (46) to round-off.

    phi_bed = theta - 10 deg from rest; on 0 deg, phi = 0 and v0 = 2 m/s (pure
    exponential decay v0 exp(-t/tau)). Steps are fixed by ``run_one_step(dt)``
    chunks of dt = 0.03 s and, at azimuth 30 deg, 0.015 s.

    The basal drag is integrated exponentially over each step,
    u <- exp(-b dt) u_old + phi(b dt) (u_step - u_old), which is exact for a
    constant forcing, so (46) holds to round-off at any step. Measured relative
    speed error at t = 1.5 s: <= 4e-15 (all cases, both steps). Asserted:
    < 1e-12, the motion stays on the fall line and h is unchanged. Backward-Euler
    drag inside the RK stages (|u| <- |u*|/(1 + dt b)) gave 6.4e-3 here and Strang
    splitting of an exact decay 3.7e-5; a drag with a wrong coefficient (v_f mu
    for 3 v_f mu) is off by more than 10 %.
    """
    phi = max(theta - 10.0, 0.0)
    v0 = 2.0 if theta == 0.0 else 0.0
    tau = _tau(MU_TAU1)
    assert tau == pytest.approx(1.0)
    duration = 1.5
    for chunk in (0.03, 0.015) if azimuth == 30.0 else (0.03,):
        err, exact, cross, dh, t = _viscous_run(
            theta, azimuth, phi, v0, MU_TAU1, chunk, duration
        )
        assert t == pytest.approx(duration, abs=1e-9)
        assert exact > 0.3
        assert err < 1e-12, err
        assert cross < 1e-9 * exact
        assert dh < 1e-12


VISCOUS_STEADY_CASES = [(t, a) for t in SLOPES[1:] for a in AZIMUTHS]


@pytest.mark.parametrize(
    ("theta", "azimuth"),
    VISCOUS_STEADY_CASES,
    ids=[_slab_id(t, a) for t, a in VISCOUS_STEADY_CASES],
)
def test_slab_viscous_terminal_velocity_46(theta, azimuth):
    """Viscous slab already at its terminal speed stays there: (46) with v0 = v_inf.

    tau = 1 s, phi_bed = theta - 10 deg, v0 = v_inf = g cos(theta) Theta tau
    (1.73, 1.88 and 2.22 m/s at 20, 35 and 50 deg); default (CFL) steps, 1.5 s.
    Gravity, Coulomb friction and drag balance exactly, so the interior must keep
    v_inf to round-off: a drag or friction term off by any factor shows up at
    once. Measured: relative error <= 1.3e-15. Bound: 1e-9.
    """
    phi = theta - 10.0
    tau = _tau(MU_TAU1)
    v_inf = G * math.cos(math.radians(theta)) * float(an.theta_parameter(theta, phi))
    v_inf *= tau
    grid, flow, centre, cos_t, direction = _plane_slab(
        theta, azimuth, phi, v0=v_inf, mu=MU_TAU1
    )
    flow.run_one_step(1.5)
    speed, along, cross, h = _slab_state(grid, centre, cos_t, direction)
    exact = float(
        an.translational_velocity(
            flow.time,
            SLAB_H,
            theta,
            phi,
            fluid_viscosity=MU_TAU1,
            fluid_volume_fraction=VF,
            mixture_density=RHO,
            initial_velocity=v_inf,
        )
    )
    assert exact == pytest.approx(v_inf, rel=1e-12)
    assert np.max(np.abs(along - exact)) < 1e-9 * exact
    assert np.max(np.abs(cross)) < 1e-9 * exact
    assert np.max(np.abs(h - SLAB_H)) < 1e-12


@pytest.mark.parametrize(("theta", "azimuth"), SLAB_CASES, ids=SLAB_IDS)
def test_slab_coulomb_arrest_time_46(theta, azimuth):
    """Inviscid slab with v0 = 2 m/s and tan(phi) > tan(theta) stops at t* exactly.

    phi_bed = theta + 10 deg (20 deg on the flat). The slab decelerates linearly
    and stops at t* = v0 / (g cos(theta) (tan(phi) - tan(theta))): 0.560, 1.017,
    0.831 and 0.587 s on 0, 20, 35 and 50 deg. With ``run_one_step(0.01)`` chunks
    (one sub-step each), the interior speed must (i) follow (46) to 1e-9 v0 at
    every chunk before the stop, (ii) first be exactly 0.0 at the end of the
    chunk that contains t*: t* <= t_stop < t* + 0.01, and (iii) stay exactly
    0.0, with h bit-for-bit unchanged, for 0.2 s afterwards. Measured:
    t_stop - t* = 0.0097, 0.0029, 0.0095, 0.0028 s (inside the chunk at every
    azimuth); speed error before the stop <= 8e-15 m/s.
    """
    phi = theta + 10.0 if theta > 0.0 else 20.0
    v0 = 2.0
    chunk = 0.01
    grid, flow, centre, cos_t, direction = _plane_slab(theta, azimuth, phi, v0=v0)
    t_star = float(an.arrest_time(v0, SLAB_H, theta, phi))
    assert 0.5 < t_star < 1.1

    t_stop = None
    h_stop = None
    while flow.time < t_star + 0.2:
        flow.run_one_step(chunk)
        speed, along, cross, h = _slab_state(grid, centre, cos_t, direction)
        if t_stop is None:
            if np.all(speed == 0.0):
                t_stop = flow.time
                h_stop = grid.at_node["mass_flow__thickness"][centre].copy()
            else:
                exact = float(
                    an.translational_velocity(
                        flow.time, SLAB_H, theta, phi, initial_velocity=v0
                    )
                )
                assert np.max(np.abs(along - exact)) < 1e-9 * v0, flow.time
                assert np.max(np.abs(cross)) < 1e-9 * v0
        else:
            assert np.all(speed == 0.0), f"moving again at t = {flow.time}"
            assert np.array_equal(grid.at_node["mass_flow__thickness"][centre], h_stop)
    assert t_stop is not None, "the slab never stopped"
    assert t_star - 1e-9 <= t_stop < t_star + chunk + 1e-9
    assert np.max(np.abs(h_stop * cos_t - SLAB_H)) < 1e-12


# Voellmy's turbulent resistance (an option, not a term of (39)): the slab of
# (46) with the drag replaced by g v^2 / (xi h). xi = 20 m/s2 is small for a
# 1 m layer (v_inf = 2.35 m/s, T = 0.87 s on 35 deg with phi_bed = 20 deg),
# so that the slab nears v_inf within 2 s, before the edge waves arrive.
VOELLMY_XI = 20.0


def _voellmy_error(theta, azimuth, phi, chunk, duration):
    """Largest |along - exact| / v_inf at the slab centre over the chunk ends,
    the largest cross-fall-line speed and |dh|, and the final along speed."""
    grid, flow, centre, cos_t, direction = _plane_slab(
        theta, azimuth, phi, basal_rheology="voellmy",
        turbulence_coefficient=VOELLMY_XI,
    )  # fmt: skip
    v_inf = float(an.voellmy_slab_velocity(1e6, SLAB_H, theta, phi, VOELLMY_XI))
    error = cross_max = dh_max = 0.0
    chunks = round(duration / chunk)
    for _ in range(chunks):
        flow.run_one_step(chunk)
        _, along, cross, h = _slab_state(grid, centre, cos_t, direction)
        exact = float(
            an.voellmy_slab_velocity(flow.time, SLAB_H, theta, phi, VOELLMY_XI)
        )
        error = max(error, np.max(np.abs(along - exact)) / v_inf)
        cross_max = max(cross_max, np.max(np.abs(cross)) / v_inf)
        dh_max = max(dh_max, np.max(np.abs(h - SLAB_H)))
    assert flow.substep_count == chunks  # one sub-step of dt = chunk each
    return error, cross_max, dh_max, float(np.mean(along)) / v_inf


def test_slab_voellmy_approaches_its_terminal_speed():
    """Coulomb + Voellmy slab from rest on 35 deg (azimuth 30 deg, off the
    grid's axes), phi_bed = 20 deg, xi = 20 m/s2, 2 s.

    Along the bed dv/dt = g cos(theta) Theta - g v^2 / (xi h), so v = v_inf
    tanh(t / T), v_inf = sqrt(xi h g cos(theta) Theta) = 2.35 m/s, T = 0.87 s
    (``analytic.voellmy_slab_velocity``). The turbulent term is implicit with
    the Coulomb projection, a first-order step, so the error is the scheme's
    and halves with dt. Measured, the largest |v - exact| / v_inf over the
    chunk ends: 4.2e-3 with dt = 0.02 s and 2.1e-3 with dt = 0.01 s (ratio
    1.99; a scalar model of the two stages gives the same to 1e-16); the
    speed at 2 s is 0.98 v_inf; the cross-fall-line speed 9e-16 v_inf. Bounds:
    1e-2 and a ratio in [1.8, 2.2]. A beta without the bed's cos(theta)
    (the force per unit horizontal area taken as tau, not tau / cos(theta),
    or |u|^2 for |V| |u|) raises v_inf by 10 % and the error to 8.9e-2.
    """
    theta, azimuth, phi = 35.0, 30.0, 20.0
    coarse, cross, dh, final = _voellmy_error(theta, azimuth, phi, 0.02, 2.0)
    fine, *_ = _voellmy_error(theta, azimuth, phi, 0.01, 2.0)
    assert coarse < 1e-2, coarse
    assert 1.8 <= coarse / fine <= 2.2, (coarse, fine)
    assert 0.95 < final < 1.0
    assert cross < 1e-9
    assert dh < 1e-12


def test_slab_below_yield_stays_at_rest_with_voellmy():
    """A slab below its Coulomb yield (20 deg, phi_bed = 30 deg), released
    with basal_rheology="voellmy", is at rest after its first step and stays
    so: every velocity exactly 0 and every thickness bit-for-bit unchanged
    after 1.5 s (the turbulent term holds nothing and moves nothing at rest)."""
    grid, flow, *_ = _plane_slab(
        20.0, 30.0, 30.0, basal_rheology="voellmy", turbulence_coefficient=VOELLMY_XI
    )
    before = grid.at_node["mass_flow__thickness"].copy()
    flow.run_one_step(1.5)
    assert flow.is_at_rest
    assert np.array_equal(grid.at_node["mass_flow__thickness"], before)
    for name in ("mass_flow__x_velocity", "mass_flow__y_velocity"):
        assert np.all(grid.at_node[name] == 0.0)


# ---------------------------------------------------------------------------
# 2 and 3. Dam breaks on a 1-D strip in slope coordinates
# ---------------------------------------------------------------------------


@functools.cache
def _dam_break(theta, delta, h0, t_end, dxi, coarse=2.0):
    """Dam break on a plane of theta degrees, bed friction delta, in slope coordinates.

    A strip of 3 rows (one core row, closed top and bottom edges: 1-D), open
    ends, from :func:`landlab_coulomb.scenes.mangeney_strip`: cells dxi long
    along the slope, aligned for every dxi = coarse / 2^j so that pairs of
    fine cells restrict exactly onto a coarse cell, and a reservoir long
    enough that the fan window sees an infinite one.

    Returns ``(xi, h)``: cell centres and bed-normal thickness along the strip.
    """
    cos_t = math.cos(math.radians(theta))
    grid, xi = mangeney_strip(theta, delta, h0, t_end, dxi, coarse)
    rows, ncols = grid.shape
    flow = CoulombMixtureFlow(
        grid,
        bed_friction_angle=delta,
        internal_friction_angle=delta,
        earth_pressure="hydrostatic",
        order=2,
    )
    flow.run_one_step(t_end)
    assert flow.time == pytest.approx(t_end, abs=1e-9)
    h = grid.at_node["mass_flow__thickness"].reshape(rows, ncols)[1] * cos_t
    xi.flags.writeable = False
    h.flags.writeable = False
    return xi, h


def _mangeney_l1(theta, delta, h0, t_end, dxi):
    xi, h = _dam_break(theta, delta, h0, t_end, dxi)
    x_rear, x_front = an.mangeney_front_positions(t_end, h0, theta, delta, G)

    def exact(s):
        return an.mangeney_dam_break(s, t_end, h0, theta, delta, G)[0]

    l1, window, denominator = an.window_l1(h, xi, dxi, exact, x_rear, x_front)
    return l1, window, denominator


def _restricted_l1(theta, delta, h0, t_end, dxi, fine):
    """L1 between the run at dxi and the run at ``fine`` restricted onto it.

    Restriction averages the dxi / fine fine cells inside each coarse cell. The
    result is normalised and windowed as the exact-solution norm at dxi.
    """
    xi_c, h_c = _dam_break(theta, delta, h0, t_end, dxi)
    xi_f, h_f = _dam_break(theta, delta, h0, t_end, fine)
    ratio = int(round(dxi / fine))
    assert xi_f.size == ratio * xi_c.size
    assert np.allclose(xi_f.reshape(-1, ratio).mean(axis=1), xi_c, atol=1e-9)
    h_r = h_f.reshape(-1, ratio).mean(axis=1)
    _, window, denominator = _mangeney_l1(theta, delta, h0, t_end, dxi)
    return float(np.sum(np.abs(h_c[window] - h_r[window])) * dxi / denominator)


@pytest.mark.slow
def test_mangeney_gentle_slope_10_5():
    """Mangeney dam break, theta = 10, delta = 5 deg, h0 = 4 m, t = 15 s, 1 m cells.

    Window [x_A - 5, x_B + 5] = [-1.7, 288.0] m (the whole fan has slid past
    the dam: m = 0.857 m/s2). On this gentle plane the
    lake-balanced closure and Savage-Hutter nearly coincide (DESIGN 2).
    Measured L1: 0.59 % at 1 m cells (0.30 % at 0.5 m). Bound: 1.5 %.
    """
    l1, _, _ = _mangeney_l1(10.0, 5.0, 4.0, 15.0, 1.0)
    assert l1 <= 0.015


@pytest.mark.slow
def test_mangeney_gentle_slope_self_convergence():
    """Self-convergence of the 10/5 deg dam break: 2, 1, 0.5 and 0.25 m cells.

    Same closure at every resolution, so the runs must converge to each other.
    d(a, b) is the L1 between the run at a and the run at b restricted onto it
    (fine cells averaged inside each coarse cell), normalised and windowed as
    the exact norm at a.

    Measured L1 against the exact solution: 1.17, 0.59 and 0.30 % at 2, 1
    and 0.5 m (``benchmarks/steep_terrain.py``): first order, now that g_0
    follows Savage-Hutter at fronts (docs/decisions/g0-at-fronts.md; before,
    it levelled off near 0.42 % below 0.5 m).

    Asserted: d(a, a/2) decreases with refinement at an order > 0.4 at each
    level; the 0.5 m run is closer to the exact solution than the 1 m run,
    which is closer than the 2 m run; d(1 m, 0.25 m) < 0.5 %; every
    resolution is within the 1.5 % of the 1 m test.
    """
    args = (10.0, 5.0, 4.0, 15.0)
    d = [_restricted_l1(*args, dxi, 0.5 * dxi) for dxi in (2.0, 1.0, 0.5)]
    e = [_mangeney_l1(*args, dxi)[0] for dxi in (2.0, 1.0, 0.5, 0.25)]
    orders = [math.log2(d[0] / d[1]), math.log2(d[1] / d[2])]
    assert min(orders) > 0.4, (d, orders)
    assert e[2] < e[1] < e[0], e
    assert _restricted_l1(*args, 1.0, 0.25) < 0.005
    assert max(e) <= 0.015


@pytest.mark.slow
@pytest.mark.parametrize(
    ("theta", "l1_before", "l1_now"), [(30.0, 2.59, 0.505), (35.0, 3.08, 0.534)]
)
def test_mangeney_steep_slope(theta, l1_before, l1_now):
    """Mangeney dam break, theta = 30 and 35, delta = 20 deg, h0 = 20 m,
    t = 10 s, 1 m cells; window [x_A - 5, x_B + 5] ([-44.7, 356.3] m at 30).

    Measured L1: ``l1_now`` % (before g_0 followed Savage-Hutter at fronts,
    docs/decisions/g0-at-fronts.md: ``l1_before`` %, and the frictionless
    dam break at 30 deg got worse under refinement). Bound: 1 %.
    """
    l1, _, _ = _mangeney_l1(theta, 20.0, 20.0, 10.0, 1.0)
    assert l1 <= 0.01


@pytest.mark.slow
def test_frictionless_dam_break_on_a_slope_converges():
    """The frictionless dam break on a 30 deg plane (h0 = 20 m, 10 s) converges
    at first order like the flat one. Measured L1: 0.83, 0.44, 0.24 % at 2, 1
    and 0.5 m cells (before docs/decisions/g0-at-fronts.md: 4.24, 5.13,
    5.78 %, the front 60 m behind). Asserted: each refinement lowers L1 by a
    factor above 1.6, and L1(0.5 m) < 0.3 %."""
    e = [_mangeney_l1(30.0, 0.0, 20.0, 10.0, dxi)[0] for dxi in (2.0, 1.0, 0.5)]
    assert e[0] > 1.6 * e[1] > 1.6 * 1.6 * e[2], e
    assert e[2] < 0.003


def _ritter_l1(dxi, h0=1.0, t_end=5.0):
    xi, h = _dam_break(0.0, 0.0, h0, t_end, dxi, coarse=0.5)
    c0 = math.sqrt(G * h0)

    def exact(s):
        return an.ritter_dam_break(s, t_end, h0, G)[0]

    l1, _, _ = an.window_l1(h, xi, dxi, exact, -c0 * t_end, 2.0 * c0 * t_end)
    return l1


def test_ritter_dam_break_quarter_metre():
    """Frictionless dam break (phi_bed = phi_int = 0), h0 = 1 m, 0.25 m cells, 5 s.

    Window [-c0 t - 5 dx, 2 c0 t + 5 dx] = [-16.9, 32.6] m. Measured L1: 0.709 %
    (``order=1`` gives 2.47 %). Bound: 1 %.
    """
    assert _ritter_l1(0.25) < 0.01


@pytest.mark.slow
def test_ritter_dam_break_convergence_order():
    """Ritter dam break: convergence order of L1(h), 0.5 to 0.0625 m cells.

    Measured L1: 1.356 %, 0.709 %, 0.366 %, 0.186 % at 0.5, 0.25, 0.125 and
    0.0625 m -> orders 0.94, 0.95, 0.98 (first order: the dry front and the
    kinks at the rarefaction ends limit a second-order scheme to first order in
    L1; a first-order scheme gives 2.47 % at 0.25 m). Asserted: every order
    > 0.8, and L1(0.0625 m) < 0.25 %.
    """
    e = [_ritter_l1(dx) for dx in (0.5, 0.25, 0.125, 0.0625)]
    orders = [math.log2(e[k] / e[k + 1]) for k in range(3)]
    assert min(orders) > 0.8, (e, orders)
    assert e[3] < 0.0025


@pytest.mark.parametrize("walls", [True, False], ids=["walls", "open"])
def test_lake_at_rest_rough_topography(walls):
    """Lake at rest on a rough random bed (40 x 40, 1 m cells, bed U(0, 6) m).

    Water level 4 m, H = max(0, 4 - z): about 66 % of the core is wet, with
    shorelines and islands at grid scale. lambda = 1 (pore_pressure_ratio = 1)
    and zero friction: frictionless shallow water. After 5 s: max |u|, |v| <
    1e-10 m/s and H unchanged to 1e-12 m, with walls and with the open
    perimeter (which the lake touches). Measured in both: |u|, |v| <= 1.4e-14
    m/s, |dH| <= 1.8e-15 m; outflow 0 with walls, 1.8e-13 m3 when open.
    """
    grid = RasterModelGrid((40, 40), xy_spacing=1.0)
    if walls:
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    rng = np.random.default_rng(20010101)
    z = rng.uniform(0.0, 6.0, grid.number_of_nodes)
    grid.add_field("topographic__elevation", z, at="node")
    h0 = np.maximum(0.0, 4.0 - z)
    grid.add_field("mass_flow__thickness", h0.copy(), at="node")
    flow = CoulombMixtureFlow(
        grid,
        bed_friction_angle=0.0,
        internal_friction_angle=0.0,
        pore_pressure_ratio=1.0,
        earth_pressure="hydrostatic",
    )
    core = grid.core_nodes
    assert 0.5 < np.mean(h0[core] > 0.0) < 0.8
    flow.run_one_step(5.0)
    assert flow.time == pytest.approx(5.0)
    assert np.max(np.abs(grid.at_node["mass_flow__x_velocity"][core])) < 1e-10
    assert np.max(np.abs(grid.at_node["mass_flow__y_velocity"][core])) < 1e-10
    h = grid.at_node["mass_flow__thickness"]
    assert np.max(np.abs(h[core] - h0[core])) < 1e-12
