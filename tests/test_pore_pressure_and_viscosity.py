"""Pore pressure, viscosity, curvature and their shortcuts in CoulombMixtureFlow.

DESIGN sections 1-3 and 5. Each test compares the solver with an independent
reference (``landlab_coulomb.analytic``: (46), (49), (63), an independent finite-
difference solution of the bed-normal diffusion, Mangeney and Ritter dam breaks),
with a kernel evaluated by hand, or with another run of the solver that must give
the same answer (bit for bit or to round-off). The numbers quoted in the
docstrings were measured when the test was written and set the bounds.

1. Drainage of a static layer, (63): series against finite differences, the
   first-term approximation, splitting into steps, no motion, both transport
   modes; drainage with the bed-normal thickness in a sliding slab; a thin
   drained film does not drain the thick material it mixes into.
2. Uniform lambda, D = 0: (46) with tan(phi_bed) -> (1 - kappa) tan(phi_bed).
3. Mangeney dam break with kappa = 0.3: "pressure" transport carries p_bed with
   the material, (59); "ratio" transport carries lambda.
4. Bounds: 0 <= p_bed <= sigma_0 on rough terrain; a lambda step advected
   through a uniform flow stays within its two values.
5. Limits: lambda = 1 is frictionless (Ritter); kappa = 0 is the one-phase
   model.
6. Steady viscous channel flow, (49), with and without the lateral viscous term.
7. Curvature (31b): no effect on planes, more friction in a valley, the kernel.
8. Shortcuts: skipping the scalar transport and the drainage changes nothing.
9. Frame invariance and volume with every term switched on.

Conventions (DESIGN section 2): ``mass_flow__thickness`` is the vertical thickness
H; the bed-normal thickness is h = H cos(theta); the velocity fields are the
horizontal components of the bed-tangent velocity, so on a plane the slope-
parallel speed along the fall line is |u| / cos(theta). lambda = p_bed / sigma_0
with sigma_0 = rho g_0 H, g_0 = g / (1 + grad(b).grad(eta)); sigma_0 is
rho g cos(theta) h on a uniform slab on a plane and rho g H on flat ground. Where
sigma_0 is needed on a non-uniform state it is read from the solver's own
definition: a fresh component built on a copy of the state with
``pore_pressure_ratio=1`` writes p_bed = sigma_0 (``_sigma0``).
"""

import functools
import math

import numpy as np
import pytest
from conftest import smooth_noise
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb import analytic as an
from landlab_coulomb.physics.coulomb_friction import coulomb_deceleration
from landlab_coulomb.scenes import (
    dam_break_strip,
    flat_layer,
    plane_slab,
    viscous_channel,
)

G = 9.80665
RHO = 2000.0
VF = 0.4

FRICTIONLESS = {"bed_friction_angle": 0.0, "internal_friction_angle": 0.0}

FIELDS = (
    "mass_flow__thickness",
    "mass_flow__x_velocity",
    "mass_flow__y_velocity",
    "mass_flow__basal_pore_pressure",
)


def _flow(grid, **kwargs):
    """CoulombMixtureFlow with this module's defaults (k = 1 always explicit)."""
    options = {
        "mixture_density": RHO,
        "fluid_volume_fraction": VF,
        "earth_pressure": "hydrostatic",
    }
    options.update(kwargs)
    return CoulombMixtureFlow(grid, **options)


def _sigma0(grid):
    """sigma_0 = rho g_0 H (Pa) on every node, by the solver's own definition.

    A fresh component on a copy of the grid's state with pore_pressure_ratio = 1
    and no pore-pressure field writes p_bed = 1 * sigma_0.
    """
    copy = RasterModelGrid(grid.shape, xy_spacing=(grid.dx, grid.dy))
    copy.status_at_node[:] = grid.status_at_node
    for name in FIELDS[:3] + ("topographic__elevation",):
        if name in grid.at_node:
            copy.add_field(name, grid.at_node[name].copy(), at="node")
    _flow(copy, pore_pressure_ratio=1.0)
    return copy.at_node["mass_flow__basal_pore_pressure"].copy()


def _advance_to(flow, t_end, chunk):
    """run_one_step(chunk) until flow.time reaches t_end exactly (last one shorter)."""
    while t_end - flow.time > 1e-9 * t_end:
        flow.run_one_step(min(chunk, t_end - flow.time))


def _state(grid):
    return tuple(grid.at_node[name].copy() for name in FIELDS)


# ---------------------------------------------------------------------------
# 1. Drainage of a static layer on flat ground, (63)
# ---------------------------------------------------------------------------

LAYER_H = 1.0  # m; flat ground, so h = H and sigma_0 = rho g H
LAYER_D = 0.01  # m2/s
LAYER_KAPPA = 0.6
MODES = ["pressure", "ratio"]


def _layer_time(xi):
    """t at which h / sqrt(4 D t) = xi."""
    return LAYER_H**2 / (4.0 * LAYER_D * xi**2)


SERIES_XI = (2.0, 1.0, 0.5, 0.25)  # t = 6.25, 25, 100, 400 s


@functools.cache
def _fd_uniform():
    """Bed lambda of the uniform initial excess by finite differences (nz = 400)."""
    times = np.array([_layer_time(xi) for xi in SERIES_XI])
    return tuple(
        float(r)
        for r in an.basal_pore_pressure_ratio_fd(
            LAYER_H, times, LAYER_D, LAYER_KAPPA, initial_profile="uniform"
        )
    )


def _flat_layer(method="series", mode="pressure", kappa=LAYER_KAPPA, n=6):
    """A uniform layer over the whole core of an n x n grid (closed walls)."""
    grid = flat_layer(n, LAYER_H)
    flow = _flow(
        grid,
        bed_friction_angle=20.0,
        pore_pressure_ratio=kappa,
        hydraulic_diffusivity=LAYER_D,
        pore_pressure_diffusion=method,
        pore_pressure_transport=mode,
    )
    return grid, flow


def _layer_ratio(grid):
    """lambda = p_bed / (rho g H) on the core (flat ground)."""
    core = grid.core_nodes
    p = grid.at_node["mass_flow__basal_pore_pressure"][core]
    return p / (RHO * G * grid.at_node["mass_flow__thickness"][core])


@pytest.mark.parametrize("mode", MODES)
def test_static_layer_series_follows_finite_differences(mode):
    """Static layer, kappa = 0.6, D = 0.01 m2/s, h = 1 m, run_one_step(1 s)
    repeatedly: lambda at h/sqrt(4Dt) = 2, 1, 0.5, 0.25 (t = 6.25, 25, 100, 400 s).

    Against the independent Crank-Nicolson solution (uniform initial excess,
    nz = 400). Measured |lambda - lambda_FD| / kappa: 2.5e-6, 2.4e-7, 2.2e-7,
    7.4e-10 (the FD's own error); against the series (63) itself: <= 9e-15.
    Bounds: 0.5 % of kappa against FD, 1e-12 kappa against (63). lambda is the
    same on every cell (spread 0). Drainage is not motion: thickness and
    velocities stay bit-for-bit unchanged (velocity exactly 0), is_at_rest is
    True after every call. Both transport modes give the same lambda.
    """
    grid, flow = _flat_layer("series", mode)
    h0 = grid.at_node["mass_flow__thickness"].copy()
    fd = _fd_uniform()
    for xi, lam_fd in zip(SERIES_XI, fd, strict=True):
        t = _layer_time(xi)
        while t - flow.time > 1e-9 * t:
            flow.run_one_step(min(1.0, t - flow.time))
            assert flow.is_at_rest
        assert flow.time == pytest.approx(t, rel=1e-12)
        lam = _layer_ratio(grid)
        assert np.ptp(lam) == 0.0
        series = float(
            an.basal_pore_pressure_ratio(LAYER_H, flow.time, LAYER_D, LAYER_KAPPA)
        )
        assert abs(lam[0] - lam_fd) <= 5e-3 * LAYER_KAPPA, (xi, lam[0], lam_fd)
        assert abs(lam[0] - series) <= 1e-12 * LAYER_KAPPA, (xi, lam[0], series)
        assert np.array_equal(grid.at_node["mass_flow__thickness"], h0)
        for name in FIELDS[1:3]:
            assert np.all(grid.at_node[name] == 0.0)
    # The layer has really drained: lambda fell from 0.6 to 4e-5.
    assert lam[0] < 1e-4 * LAYER_KAPPA


# h/sqrt(4Dt) for the first-term check: above 1, between 0.5 and 1 and below 0.5
# (0.5 itself is the jump of the approximation, where round-off picks the side).
FIRST_TERM_XI = (2.0, 1.0, 0.75, 0.55, 0.45, 0.25)
# Measured |first term - series| / kappa at those xi (the approximation's error).
FIRST_TERM_ERROR = (1.2e-16, 4.42e-5, 2.93e-3, 3.90e-2, 6.05e-2, 6.59e-5)


@pytest.mark.parametrize("mode", MODES)
def test_static_layer_first_term(mode):
    """pore_pressure_diffusion="first_term": the paper's approximation of (63),
    kappa (1 - 2 erfc(xi)) for xi = h/sqrt(4Dt) > 0.5, and 0 below.

    The solver reproduces the analytic first term to round-off at every xi
    (measured <= 1.2e-14 kappa; asserted 1e-12), so its error against the full
    series is the approximation's own. Where xi >= 1 it is at most 4.4e-5 kappa
    (at xi = 1; asserted 0.1 % of kappa). Below, measured (first term - series,
    per kappa): -2.9e-3 at xi = 0.75, -3.9e-2 at 0.55, -6.1e-2 at 0.45 (lambda
    is set to 0 where the series still has 0.061 kappa) and -6.6e-5 at 0.25;
    the largest error is at the jump, 0.067 kappa just above xi = 0.5 and 0.108
    kappa just below. Asserted: within 1.1x of these values; below 0.5 lambda
    is exactly 0.
    """
    grid, flow = _flat_layer("first_term", mode)
    for xi, measured in zip(FIRST_TERM_XI, FIRST_TERM_ERROR, strict=True):
        _advance_to(flow, _layer_time(xi), 1.0)
        assert flow.is_at_rest
        lam = _layer_ratio(grid)[0]
        first = float(
            an.basal_pore_pressure_ratio(
                LAYER_H, flow.time, LAYER_D, LAYER_KAPPA, method="first_term"
            )
        )
        series = float(
            an.basal_pore_pressure_ratio(LAYER_H, flow.time, LAYER_D, LAYER_KAPPA)
        )
        assert abs(lam - first) <= 1e-12 * LAYER_KAPPA, (xi, lam, first)
        error = abs(lam - series) / LAYER_KAPPA
        if xi >= 1.0:
            assert error <= 1e-3, (xi, error)
        assert error <= 1.1 * measured + 1e-15, (xi, error)
        if xi < 0.5:
            assert lam == 0.0


@pytest.mark.parametrize("mode", MODES)
def test_static_layer_drainage_splits_exactly(mode):
    """The same 400 s of drainage in one run_one_step(400) call and in 400 calls
    of 1 s (h/sqrt(4Dt) = 0.25 at the end, lambda = 4e-5) or 37 uneven calls.

    The drainage age D dt / h^2 adds up, so the splitting does not matter.
    Measured |difference| / kappa: <= 3.1e-17 at 400 s (lambda = 4e-5) and
    <= 3.5e-16 at 100 s (lambda = 0.065). Bound: 1e-12.
    """
    results = {}
    for label in ("one", "many", "uneven"):
        grid, flow = _flat_layer("series", mode)
        for t_end in (100.0, 400.0):
            if label == "one":
                flow.run_one_step(t_end - flow.time)
            elif label == "many":
                _advance_to(flow, t_end, 1.0)
            else:
                _advance_to(flow, t_end, 10.7)
            results[label, t_end] = _layer_ratio(grid)
    for t_end in (100.0, 400.0):
        one = results["one", t_end]
        for label in ("many", "uneven"):
            assert np.max(np.abs(results[label, t_end] - one)) <= 1e-12 * LAYER_KAPPA


FILM_D = 1e-4  # m2/s
FILM_KAPPA = 0.8


def _film_and_body(mode):
    """A 0.1 mm film trailing a 0.5 m body, both at 2 m/s (issue 9): a 3 x 160
    strip of 0.1 m cells on flat ground, film over 0.2-2.2 m, body over
    2.2-4.2 m, phi_bed = 10 deg, D = 1e-4 m2/s, kappa = 0.8; 1.5 s.

    Returns ``(h, lam, exact)`` along the middle row: the thickness, lambda and
    (63) for each cell's own thickness and the elapsed time.
    """
    grid = RasterModelGrid((3, 160), xy_spacing=0.1)
    grid.set_closed_boundaries_at_grid_edges(False, True, False, True)
    grid.add_zeros("topographic__elevation", at="node")
    x = grid.x_of_node
    h = np.where((x > 0.2) & (x <= 2.2), 1e-4, 0.0)
    h = np.where((x > 2.2) & (x < 4.2), 0.5, h)
    h[grid.status_at_node != grid.BC_NODE_IS_CORE] = 0.0
    grid.add_field("mass_flow__thickness", h, at="node")
    grid.add_field("mass_flow__x_velocity", np.where(h > 0.0, 2.0, 0.0), at="node")
    flow = _flow(
        grid,
        bed_friction_angle=10.0,
        internal_friction_angle=10.0,
        pore_pressure_ratio=FILM_KAPPA,
        hydraulic_diffusivity=FILM_D,
        pore_pressure_transport=mode,
    )
    flow.run_one_step(1.5)
    row = grid.nodes[1]
    h = grid.at_node["mass_flow__thickness"][row]
    p = grid.at_node["mass_flow__basal_pore_pressure"][row]
    lam = p / (RHO * G * np.where(h > 0.0, h, 1.0))
    exact = an.basal_pore_pressure_ratio(h, flow.time, FILM_D, FILM_KAPPA)
    return h, lam, exact


def test_thin_drained_film_does_not_drain_thick_material():
    """A 0.1 mm film trailing a 0.5 m body at 2 m/s (``_film_and_body``).

    The film drains within a step (h / sqrt(4 D t) = 0.005 at 1 s); the body's
    tail runs back over it and its front over the dry bed, so cells mix a
    little drained material into much undrained material. Mixed like pressure
    (59), that lowers lambda by about the drained mass fraction; with the
    drainage age D t / h^2 (1e4 per second in the film) mass-averaged, the
    mixture was as old as the film: lambda = 0 in a 0.114 m cell of the front
    and 0.20 in a 0.076 m cell of the tail, where (63) gives kappa
    (``docs/decisions/drainage-age-mixing.md``). Every cell thicker than 7 cm
    (h / sqrt(4 D t) > 2.8, (63) within 5e-5 of kappa) is within 1 % of (63)
    for its own thickness and elapsed time. Measured (77 cells): 0.57 % at
    most (a 0.073 m cell of the front), <= 1.8e-5 in the 0.11-0.12 m cells;
    before, 1.0 (lambda = 0) in 22 of them. With "pressure" transport lambda
    >= 0.9995 there (before: 0 at the front, 0.019 in a 0.074 m tail cell).
    """
    h, lam, exact = _film_and_body("ratio")
    thick = h > 0.07
    assert np.count_nonzero(thick) > 20
    assert np.any(np.abs(h[thick] - 0.115) < 0.005)
    error = np.abs(lam[thick] - exact[thick]) / exact[thick]
    assert error.max() <= 0.01, (h[thick][error.argmax()], error.max())
    # "pressure" carries p_bed, and the body thins four- to sevenfold, which
    # lifts lambda_ref to liquefaction: only the bound from below holds.
    h, lam, exact = _film_and_body("pressure")
    thick = h > 0.07
    assert np.all(lam[thick] >= 0.99 * exact[thick])


# ---------------------------------------------------------------------------
# Slabs on planes (used by sections 1, 2 and 4)
# ---------------------------------------------------------------------------

# As in test_verification_exact: a square slab of 2 HALF + 1 cells, read in its
# central 3 x 3 cells, 30 cells from the edges (the edge tails decay by ~1e-4 per
# 5 cells; at 20 cells the centre errors were 1e-9).
HALF = 31
MARGIN = 3
SLAB_H = 1.0  # bed-normal h (m)


def _plane_slab(theta, azimuth, phi, v0=0.0, pressure=None, **kwargs):
    """A square slab of bed-normal thickness h on b = -tan(theta) (x cos a + y sin a).

    ``pressure``: a function ``(grid, x_along, sigma0) -> p_bed`` that sets the
    pore-pressure field before the component is made (``x_along`` is the
    horizontal coordinate along the fall line from the slab centre).

    Returns ``(grid, flow, centre, cos_theta, direction, x_along)``.
    """
    grid, centre, direction, along = plane_slab(
        theta, azimuth, SLAB_H, HALF, MARGIN, v0=v0
    )
    cos_t = math.cos(math.radians(theta))
    if pressure is not None:
        sigma0 = _sigma0(grid)
        grid.add_field(
            "mass_flow__basal_pore_pressure", pressure(grid, along, sigma0), at="node"
        )
    flow = _flow(grid, bed_friction_angle=phi, internal_friction_angle=phi, **kwargs)
    return grid, flow, centre, cos_t, direction, along


def _slab_speed(grid, centre, cos_t, direction):
    """Slope-parallel speed along and across the fall line at the centre cells."""
    u = grid.at_node["mass_flow__x_velocity"][centre]
    v = grid.at_node["mass_flow__y_velocity"][centre]
    along = (u * direction[0] + v * direction[1]) / cos_t
    cross = (-u * direction[1] + v * direction[0]) / cos_t
    return along, cross


def _slab_ratio(grid, mask, cos_t):
    """lambda = p_bed / (rho g cos^2(theta) H) on a uniform slab on a plane."""
    p = grid.at_node["mass_flow__basal_pore_pressure"][mask]
    H = grid.at_node["mass_flow__thickness"][mask]
    return p / (RHO * G * cos_t**2 * H)


@pytest.mark.parametrize("mode", MODES)
def test_sliding_slab_drains_with_bed_normal_thickness(mode):
    """A slab sliding on 35 deg (phi_bed = 30, kappa = 0.5, D = 0.1667 m2/s,
    h = 1 m bed-normal, H = 1.22 m vertical) for 1.5 s: h/sqrt(4Dt) = 1.0 at the
    end.

    (63) uses the bed-normal h: the interior lambda must be
    kappa r(h/sqrt(4Dt)) with h = H cos(theta), not with H. Measured:
    |lambda - (63)| <= 5e-16 (bound 1e-12); with H instead of h (63) would
    give 0.405 instead of 0.343.

    The speed follows (44) with that lambda(t):
    v = int g cos(theta) (tan(theta) - (1 - lambda) tan(phi)) dt (quadrature of
    the analytic lambda). Measured relative error (both modes, 8bcb55a and
    5891abe): 4.3e-3 with the solver's own steps (26-27 sub-steps, dt ~ 0.056
    s), 1.6e-3 with run_one_step(0.02) chunks and 8.0e-4 with 0.01 s chunks:
    first order in the step, because the drainage age advances once per step,
    in the last RK stage, so both stages' friction uses lambda(t_n). Bounds:
    1e-2 (own steps) and 1.5e-3 (0.01 s chunks). Holding lambda at kappa would
    be off by 8.7 %.
    """
    theta, phi, kappa, t_end = 35.0, 30.0, 0.5, 1.5
    D = SLAB_H**2 / (4.0 * t_end)  # xi = 1 at t_end
    tan_t, tan_p = math.tan(math.radians(theta)), math.tan(math.radians(phi))
    for chunk, bound in ((None, 1e-2), (0.01, 1.5e-3)):
        grid, flow, centre, cos_t, direction, _ = _plane_slab(
            theta,
            0.0,
            phi,
            pore_pressure_ratio=kappa,
            hydraulic_diffusivity=D,
            pore_pressure_transport=mode,
        )
        if chunk is None:
            flow.run_one_step(t_end)
        else:
            _advance_to(flow, t_end, chunk)
        lam = _slab_ratio(grid, centre, cos_t)
        exact = float(an.basal_pore_pressure_ratio(SLAB_H, flow.time, D, kappa))
        assert np.max(np.abs(lam - exact)) <= 1e-12
        with_H = float(
            an.basal_pore_pressure_ratio(SLAB_H / cos_t, flow.time, D, kappa)
        )
        assert abs(with_H - exact) > 0.05

        s = np.linspace(0.0, flow.time, 20001)
        lam_s = an.basal_pore_pressure_ratio(SLAB_H, s, D, kappa)
        v_exact = float(np.trapezoid(G * cos_t * (tan_t - (1.0 - lam_s) * tan_p), s))
        along, cross = _slab_speed(grid, centre, cos_t, direction)
        error = np.max(np.abs(along - v_exact)) / v_exact
        assert error < bound, (chunk, error)
        assert np.max(np.abs(cross)) < 1e-9 * v_exact
    v_kappa = float(
        an.translational_velocity(
            flow.time, SLAB_H, theta, phi, pore_pressure_ratio=kappa
        )
    )
    assert abs(v_kappa - v_exact) / v_exact > 0.05


# ---------------------------------------------------------------------------
# 2. Uniform lambda, D = 0: (46) with the effective friction
# ---------------------------------------------------------------------------

UNIFORM_CASES = [(35.0, 30.0, 30.0), (50.0, 90.0, 45.0), (20.0, 0.0, 25.0)]
UNIFORM_IDS = [f"theta{t:g}-az{a:g}-phi{p:g}" for t, a, p in UNIFORM_CASES]
UNIFORM_KAPPA = 0.3


@functools.cache
def _uniform_slab(theta, azimuth, phi, mode):
    """The slab of (46) with lambda = kappa = 0.3, D = 0, after 1.5 s from rest.

    Returns ``(along, cross, lam, max_speed)``: the centre's speeds and lambda,
    and the largest mass_flow__max_speed on the grid.
    """
    grid, flow, centre, cos_t, direction, _ = _plane_slab(
        theta,
        azimuth,
        phi,
        pore_pressure_ratio=UNIFORM_KAPPA,
        pore_pressure_transport=mode,
    )
    flow.run_one_step(1.5)
    assert flow.time == pytest.approx(1.5, abs=1e-12)
    along, cross = _slab_speed(grid, centre, cos_t, direction)
    lam = _slab_ratio(grid, centre, cos_t)
    return along, cross, lam, float(grid.at_node["mass_flow__max_speed"].max())


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize(("theta", "azimuth", "phi"), UNIFORM_CASES, ids=UNIFORM_IDS)
def test_slab_uniform_lambda_follows_46(theta, azimuth, phi, mode):
    """Inviscid slab with lambda = kappa = 0.3, D = 0, 1.5 s from rest.

    (46) with tan(phi_bed) -> (1 - kappa) tan(phi_bed). Measured at the centre:
    relative speed error <= 5.6e-15 (bound 1e-9), cross-fall-line speed
    <= 4.9e-15 m/s, and lambda = p_bed / (rho g cos^2(theta) H) = kappa to
    <= 2.2e-16 (bound 1e-12) in both transport modes. Without the pore
    pressure the speeds would be 1.48, 1.81 and 0 m/s instead of 3.57, 4.65 and
    0.52 m/s: on 20 deg with phi_bed = 25 deg the slab slides only because
    lambda = 0.3.
    """
    along, cross, lam, _ = _uniform_slab(theta, azimuth, phi, mode)
    exact = float(
        an.translational_velocity(
            1.5, SLAB_H, theta, phi, pore_pressure_ratio=UNIFORM_KAPPA
        )
    )
    dry = float(an.translational_velocity(1.5, SLAB_H, theta, phi))
    assert exact - dry > 0.3
    assert np.max(np.abs(along - exact)) < 1e-9 * exact
    assert np.max(np.abs(cross)) < 1e-9 * exact
    assert np.max(np.abs(lam - UNIFORM_KAPPA)) < 1e-12


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize(("theta", "azimuth", "phi"), UNIFORM_CASES, ids=UNIFORM_IDS)
def test_slab_uniform_lambda_max_speed_is_physical(theta, azimuth, phi, mode):
    """The hazard map of the slabs above: nothing may move faster than a
    frictionless mass released on the plane plus the dam-break front speed of
    its edges, g sin(theta) t + 2 sqrt(g cos(theta) h) (14.1, 16.3 and
    11.1 m/s). Measured at 8bcb55a: 5.4-7.3 m/s (35 deg), 5.9-9.5 m/s
    (50 deg) and 2.4e3 m/s on 20 deg: the static-interface rule passed the HLL
    momentum flux, without mass, to a dry cell beside the slab's upslope edge
    (held at rest while the interior slides), and a trickle of mass from a
    moving neighbour then got -54 m/s, later 2.4e3 m/s (552 sub-steps, 514
    redone, for 1.5 s). 5891abe's fluxes.py gives a dry side that
    receives no mass no momentum: 2.7-9.6 m/s in all cases, 22-29 sub-steps.
    """
    *_, max_speed = _uniform_slab(theta, azimuth, phi, mode)
    th = math.radians(theta)
    bound = G * math.sin(th) * 1.5 + 2.0 * math.sqrt(G * math.cos(th) * SLAB_H)
    assert max_speed < bound, (max_speed, bound)


# ---------------------------------------------------------------------------
# 3. Mangeney dam break with pore pressure, (59)
# ---------------------------------------------------------------------------

DAM_KAPPA = 0.3
DAM_CASES = [(30.0, 20.0, 20.0, 10.0), (10.0, 5.0, 4.0, 15.0)]


def _effective_angle(delta, kappa):
    return math.degrees(math.atan((1.0 - kappa) * math.tan(math.radians(delta))))


@functools.cache
def _pore_dam_break(theta, delta, h0, t_end, mode, kappa=DAM_KAPPA, dxi=1.0):
    """Dam break on a plane in slope coordinates (as in test_verification_exact):
    one core row, open ends, dxi = 1 m along the slope, b = -xi sin(theta),
    reservoir -L < xi < 0 of bed-normal h0 with lambda = kappa, D = 0.

    Returns ``(xi, h, p, sigma0, clips)`` along the core row at t_end.
    """
    th = math.radians(theta)
    cos_t = math.cos(th)
    c0 = math.sqrt(G * cos_t * h0)
    length = 2.0 * c0 * t_end + 25.0
    # The fan runs further than the effective-friction fan: use the frictionless
    # front, 2 c0 t + g sin(theta) t^2 / 2, plus 20 m.
    front = 2.0 * c0 * t_end + 0.5 * G * math.sin(th) * t_end**2
    n_up = int(math.ceil((length + 6.0) / dxi))
    n_dn = int(math.ceil((front + 20.0) / dxi))
    ncols = n_up + n_dn
    grid, xi = dam_break_strip(theta, h0, length, n_up, n_dn, dxi)
    flow = _flow(
        grid,
        bed_friction_angle=delta,
        internal_friction_angle=delta,
        pore_pressure_ratio=kappa,
        pore_pressure_transport=mode,
    )
    flow.run_one_step(t_end)
    row = slice(ncols, 2 * ncols)
    h = grid.at_node["mass_flow__thickness"][row] * cos_t
    p = grid.at_node["mass_flow__basal_pore_pressure"][row].copy()
    sigma0 = _sigma0(grid)[row]
    return xi, h, p, sigma0, flow.pore_pressure_clip_count


def _quantile(xi, h, q=0.99):
    """Slope position enclosing the fraction q of the volume."""
    cumulative = np.cumsum(h) / h.sum()
    return float(xi[np.searchsorted(cumulative, q)])


@pytest.mark.parametrize(
    "case", DAM_CASES, ids=[f"{c[0]:g}-{c[1]:g}" for c in DAM_CASES]
)
def test_mangeney_pressure_mode_carries_reservoir_pressure(case):
    """kappa = 0.3, D = 0, "pressure" transport (carry H p_bed, (59)).

    p_bed moves with the material, so the fan keeps the reservoir's
    p_res = kappa rho g cos(theta) h0 wherever the fan is thick enough to
    carry it (sigma_0 >= p_res, i.e. h >~ kappa h0), and lambda = 1 (p_bed
    clipped at sigma_0) where it is thinner. Wet fan cells: xi > 0, h > 1e-3 h0.

    Measured (30/20 and 10/5 deg):

    - thick fan (sigma_0 > 1.02 p_res; 163 and 144 cells): p/p_res in
      [0.99997, 1 + 1.3e-15] and [0.99987, 1 + 2.2e-15] (the lowest are
      beside the clipped part); bound |p/p_res - 1| < 1e-3;
    - thin fan (sigma_0 < 0.98 p_res; 274 and 217 cells): lambda = p/sigma_0
      in [1 - 1.3e-7, 1]; bound lambda > 1 - 1e-4 (merging columns of
      different thickness, which H p_bed transport does, lowers lambda:
      (H1^2 + H2^2) / (H1 + H2)^2 < 1; it stays near 1 here);
    - nowhere p_bed > p_res (1 + 1e-12), and lambda <= 1 (1 + 1e-12);
    - the reservoir (xi < -30 m, h > h0/2) keeps p_res to 2.2e-15 (bound
      1e-12); clipping happened (3.6e5 and 2.5e5 clips).

    Not asserted, reported: profile L1 against the Mangeney solution with the
    effective friction (1 - kappa) tan(delta): 11.7 % and 11.0 % (the thin,
    liquefied front runs out further), while "ratio" transport gives 2.40 %
    and 0.43 % (the closure's difference, as with kappa = 0).
    """
    theta, delta, h0, t_end = case
    xi, h, p, sigma0, clips = _pore_dam_break(theta, delta, h0, t_end, "pressure")
    cos_t = math.cos(math.radians(theta))
    p_res = DAM_KAPPA * RHO * G * cos_t * h0
    fan = (xi > 0.0) & (h > 1e-3 * h0)
    thick = fan & (sigma0 > 1.02 * p_res)
    thin = fan & (sigma0 < 0.98 * p_res)
    assert thick.sum() > 50 and thin.sum() > 50
    assert np.max(np.abs(p[thick] / p_res - 1.0)) < 1e-3
    lam_thin = p[thin] / sigma0[thin]
    assert lam_thin.min() > 1.0 - 1e-4
    wet = h > 0.0
    assert np.max(p[wet]) <= p_res * (1.0 + 1e-12)
    assert np.max(p[wet] / sigma0[wet]) <= 1.0 + 1e-12
    reservoir = (xi < -30.0) & (h > 0.5 * h0)
    assert reservoir.sum() > 10
    assert np.max(np.abs(p[reservoir] / p_res - 1.0)) < 1e-12
    assert clips > 0


@pytest.mark.parametrize(
    "case", DAM_CASES, ids=[f"{c[0]:g}-{c[1]:g}" for c in DAM_CASES]
)
def test_mangeney_ratio_mode_keeps_lambda(case):
    """kappa = 0.3, D = 0, "ratio" transport (carry H lambda): lambda stays kappa.

    Measured on every wet cell: |p/sigma_0 - kappa| <= 1.8e-15 (bound 1e-12);
    no clipping. The profile is the Mangeney solution with the effective
    friction (1 - kappa) tan(delta) (L1 2.40 % at 30/20 and 0.43 % at 10/5, as
    in the kappa = 0 tests: bounds 4 % and 1.5 %). "pressure" transport runs
    further: the 99 % volume quantile lies at 350.5 vs 276.5 m (30/20) and
    281.5 vs 231.5 m (10/5) (asserted: beyond).
    """
    theta, delta, h0, t_end = case
    xi, h, p, sigma0, clips = _pore_dam_break(theta, delta, h0, t_end, "ratio")
    wet = h > 0.0
    assert np.max(np.abs(p[wet] / sigma0[wet] - DAM_KAPPA)) < 1e-12
    assert clips == 0

    d_eff = _effective_angle(delta, DAM_KAPPA)
    x_rear, x_front = an.mangeney_front_positions(t_end, h0, theta, d_eff, G)
    window = (xi > x_rear - 5.0) & (xi < x_front + 5.0)
    exact = an.mangeney_dam_break(xi[window], t_end, h0, theta, d_eff, G)[0]
    l1 = np.sum(np.abs(h[window] - exact)) / np.sum(exact)
    assert l1 < (0.04 if theta > 20.0 else 0.015), l1

    xi_p, h_p, *_ = _pore_dam_break(theta, delta, h0, t_end, "pressure")
    assert _quantile(xi_p, h_p) > _quantile(xi, h)


# ---------------------------------------------------------------------------
# 4. Bounds
# ---------------------------------------------------------------------------


def _rough_scene(seed, boundary, mode, diffusivity, shape=(18, 20)):
    """Random rough terrain, random wet patches (0-3 m), random lambda U(0.05,
    0.95) cell by cell; closed walls or open edges."""
    rng = np.random.default_rng(seed)
    nr, nc = shape
    grid = RasterModelGrid(shape, xy_spacing=1.0)
    if boundary == "closed":
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    x = grid.x_of_node
    z = (
        smooth_noise(rng, shape, 2.0).reshape(-1)
        + 0.3 * rng.standard_normal(nr * nc)
        - 0.15 * x
    )
    patches = smooth_noise(rng, shape, 1.0).reshape(-1) > 0.0
    H = np.where(rng.random(nr * nc) < 0.6, rng.uniform(0.0, 3.0, nr * nc), 0.0)
    H *= patches
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("mass_flow__thickness", H, at="node")
    lam0 = rng.uniform(0.05, 0.95, nr * nc)
    grid.add_field("mass_flow__basal_pore_pressure", lam0 * _sigma0(grid), at="node")
    flow = _flow(
        grid,
        bed_friction_angle=rng.uniform(10.0, 25.0),
        fluid_viscosity=5.0,
        hydraulic_diffusivity=diffusivity,
        pore_pressure_transport=mode,
    )
    return grid, flow, lam0


@pytest.mark.slow
@pytest.mark.parametrize("diffusivity", [0.0, 0.05], ids=["D0", "D0.05"])
@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize(("seed", "boundary"), [(0, "closed"), (1, "open")])
def test_lambda_bounded_on_rough_terrain(seed, boundary, mode, diffusivity):
    """0 <= p_bed <= sigma_0 (lambda in [0, 1]) on every core node after each of
    three 0.5 s calls, on rough random terrain with a random lambda per cell
    (U(0.05, 0.95)), mu = 5 Pa s, both transport modes, with and without
    drainage; p_bed = 0 where H = 0; finite everywhere.

    sigma_0 is recomputed on the current state (``_sigma0``). Measured: lambda
    in [0, 1] to round-off in every case ("pressure" transport clips at 1
    where the flow thins: 1e4-1e5 clips). Not asserted here (see
    test_ratio_transport_front_has_no_new_minimum): "ratio" transport without
    drainage should keep lambda inside its initial range, and at 8bcb55a
    seed 0 reaches 0.058 below the initial minimum 0.078.
    """
    grid, flow, lam0 = _rough_scene(seed, boundary, mode, diffusivity)
    core = grid.core_nodes
    for _ in range(3):
        flow.run_one_step(0.5)
        p = grid.at_node["mass_flow__basal_pore_pressure"][core]
        H = grid.at_node["mass_flow__thickness"][core]
        sigma0 = _sigma0(grid)[core]
        assert np.all(np.isfinite(p))
        assert p.min() >= 0.0
        assert np.all(p <= sigma0 * (1.0 + 1e-12))
        assert np.all(p[H == 0.0] == 0.0)
        wet = H > 1e-6
        lam = p[wet] / sigma0[wet]
        assert lam.min() >= 0.0 and lam.max() <= 1.0 + 1e-12


def test_ratio_transport_front_has_no_new_minimum():
    """Minimal reproducer, one row behind walls on flat ground, phi = 0, "ratio"
    transport: W (H 1 m, lambda 0.6, at rest) | C (H 1 m, lambda 0.2, u = -1
    m/s) | dry | dry. One CFL step (0.1 s) spreads C into the dry cells; every
    wet cell must keep lambda in [0.2, 0.6] (the carried lambda has no sources).
    Measured: lambda = 0.592, 0.204, 0.115, 0.050 on the four cells."""
    grid = RasterModelGrid((3, 6), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    H = grid.add_zeros("mass_flow__thickness", at="node")
    u = grid.add_zeros("mass_flow__x_velocity", at="node")
    west, centre = 7, 8
    H[west] = H[centre] = 1.0
    u[centre] = -1.0
    lam = np.zeros(grid.number_of_nodes)
    lam[west], lam[centre] = 0.6, 0.2
    grid.add_field("mass_flow__basal_pore_pressure", lam * RHO * G * H, at="node")
    flow = _flow(grid, **FRICTIONLESS, pore_pressure_transport="ratio")
    flow.run_one_step(flow.calc_time_step())
    wet = grid.core_nodes[H[grid.core_nodes] > 1e-6]
    assert wet.size == 4
    ratio = grid.at_node["mass_flow__basal_pore_pressure"][wet] / (RHO * G * H[wet])
    assert ratio.min() >= 0.2 - 1e-12 and ratio.max() <= 0.6 + 1e-12, ratio


def _step_slab(mode, theta=20.0, v0=2.0, t_end=1.5):
    """A 60 x 31 m slab (h = 1 m) sliding frictionlessly down the fall line (+x)
    of a 20 deg plane, 100 x 41 cells of 1 m, open edges, with lambda = 0.2 on
    its upslope half (columns < 40) and 0.6 on its downslope half; v0 = 2 m/s.

    Returns ``(grid, x, row, shift, cos_theta)`` after t_end: ``shift`` is the
    horizontal displacement of the material, (v0 t + g sin(theta) t^2 / 2)
    cos(theta).
    """
    nrows, ncols = 41, 100
    grid = RasterModelGrid((nrows, ncols), xy_spacing=1.0)
    cos_t = math.cos(math.radians(theta))
    x, row = grid.x_of_node, np.arange(grid.number_of_nodes) // ncols
    grid.add_field(
        "topographic__elevation", -math.tan(math.radians(theta)) * x, at="node"
    )
    slab = (x >= 10.0) & (x <= 69.0) & (row >= 5) & (row <= 35)
    grid.add_field(
        "mass_flow__thickness", np.where(slab, SLAB_H / cos_t, 0.0), at="node"
    )
    grid.add_field("mass_flow__x_velocity", np.where(slab, v0 * cos_t, 0.0), at="node")
    lam = np.where(x < 40.0, 0.2, 0.6)
    grid.add_field("mass_flow__basal_pore_pressure", lam * _sigma0(grid), at="node")
    flow = _flow(
        grid,
        bed_friction_angle=0.0,
        internal_friction_angle=0.0,
        pore_pressure_transport=mode,
    )
    flow.run_one_step(t_end)
    shift = (v0 * t_end + 0.5 * G * math.sin(math.radians(theta)) * t_end**2) * cos_t
    return grid, x, row, shift, cos_t


@pytest.mark.parametrize("mode", MODES)
def test_lambda_step_advected_without_new_extrema(mode):
    """A lambda step (0.2 upslope, 0.6 downslope) carried by a uniform flow: a
    slab sliding frictionlessly (phi_bed = 0, so lambda is passive) down 20 deg
    at 2 m/s, 1.5 s: the material moves 6.8 m along the slope (6.4 m, i.e. 6.4
    cells, horizontally).

    The carried quantity q is lambda ("ratio") or p_bed / (rho g cos(theta) h0)
    ("pressure", where lambda itself changes with the thickness: p_bed is
    carried, (59), and the slab's tail thickens by 0.1 %, so lambda falls to
    0.1998 there). On the slab interior (10 cells from every initial edge,
    moved with the material, h > 0.5 h0): q stays within [0.2, 0.6] (to 1e-12
    for lambda, 1e-9 for p_bed), is monotone along the fall line (no new
    extrema), and the q = 0.4 crossing sits within 0.1 cell of its initial
    position + 6.4 m. In "ratio" transport lambda is within [0.2, 0.6] on every
    wet cell (edges included). Measured: lambda in [0.2 - 4e-16, 0.6 + 6e-16]
    on every wet cell; p_bed / (rho g cos(theta) h0) in [0.2 - 5.9e-11,
    0.6 - 2e-15] on the interior (the tail's numerical diffusion reaches it at
    1e-10); steps along the rows >= -1.4e-16; the crossing 0.028 cells ahead.
    """
    grid, x, row, shift, cos_t = _step_slab(mode)
    H = grid.at_node["mass_flow__thickness"]
    p = grid.at_node["mass_flow__basal_pore_pressure"]
    wet = H > 1e-6
    if mode == "ratio":
        q = np.where(wet, p / np.where(wet, _sigma0(grid), 1.0), np.nan)
        assert np.nanmin(q[wet]) >= 0.2 - 1e-12 and np.nanmax(q[wet]) <= 0.6 + 1e-12
    else:
        q = np.where(wet, p / (RHO * G * cos_t * SLAB_H), np.nan)
    interior = (
        (row >= 15)
        & (row <= 25)
        & (x >= 20.0 + shift)
        & (x <= 59.0 + shift)
        & (H * cos_t > 0.5 * SLAB_H)
    )
    assert interior.sum() > 11 * 35
    tol = 1e-12 if mode == "ratio" else 1e-9
    assert q[interior].min() >= 0.2 - tol and q[interior].max() <= 0.6 + tol
    q = np.where(interior, q, np.nan).reshape(grid.shape)
    x2 = x.reshape(grid.shape)
    for r in range(15, 26):
        cols = np.isfinite(q[r])
        values = q[r][cols]
        assert np.all(np.diff(values) >= -1e-12)
        crossing = np.interp(0.4, values, x2[r][cols])
        assert abs(crossing - (39.5 + shift)) <= 0.1, (crossing, shift)


# ---------------------------------------------------------------------------
# 5. Limits: lambda = 1 (frictionless) and no fluid
# ---------------------------------------------------------------------------


def _ritter_l1(h, xi, dxi, h0, t_end):
    c0 = math.sqrt(G * h0)

    def exact(s):
        return an.ritter_dam_break(s, t_end, h0, G)[0]

    return an.window_l1(h, xi, dxi, exact, -c0 * t_end, 2.0 * c0 * t_end)[0]


@functools.cache
def _ritter(dxi=0.25, h0=1.0, t_end=5.0, zero_field=False, bed=0.0, **kwargs):
    """Dam break on flat ground: one core row; open ends unless ``bed`` > 0 (a
    wet bed of that thickness downstream, closed ends). Returns (H, u, L1)."""
    c0 = math.sqrt(G * h0)
    length = 2.0 * c0 * t_end + 25.0
    n_up = int(math.ceil((length + 6.0) / dxi))
    n_dn = int(math.ceil((2.0 * c0 * t_end + 20.0) / dxi))
    ncols = n_up + n_dn
    grid = RasterModelGrid((3, ncols), xy_spacing=dxi)
    grid.set_closed_boundaries_at_grid_edges(bed > 0.0, True, bed > 0.0, True)
    xi = (np.arange(ncols) - n_up + 0.5) * dxi
    xi_node = np.tile(xi, 3)
    grid.add_zeros("topographic__elevation", at="node")
    H0 = np.where(xi_node < 0.0, h0, bed)
    if bed == 0.0:
        H0[xi_node <= -length] = 0.0
    grid.add_field("mass_flow__thickness", H0, at="node")
    if zero_field:
        grid.add_zeros("mass_flow__basal_pore_pressure", at="node")
    flow = _flow(grid, **dict(kwargs))
    flow.run_one_step(t_end)
    row = slice(ncols, 2 * ncols)
    H = grid.at_node["mass_flow__thickness"][row].copy()
    u = grid.at_node["mass_flow__x_velocity"][row].copy()
    l1 = _ritter_l1(H, xi, dxi, h0, t_end) if bed == 0.0 else math.nan
    return H, u, l1


@pytest.mark.parametrize("mode", MODES)
def test_liquefied_limit_is_ritter(mode):
    """lambda = 1 (kappa = 1), mu = 0, phi_bed = 30 deg: Ritter's frictionless
    dam break (h0 = 1 m, 0.25 m cells, 5 s), to the L1 of the phi = 0 run.

    Measured L1 at 8bcb55a: phi = 0: 0.7275 %; kappa = 1, phi = 30:
    0.7347 % ("pressure") and 0.7277 % ("ratio") (the same at
    5891abe). Bounds: L1 < 1 % and within 0.05 percentage points of the phi = 0
    run. The runs are not bit-identical: in "pressure"
    transport a front cell that fills from a thicker neighbour gets lambda < 1
    (p_bed is carried, (59), and a merged column has
    (H1^2 + H2^2)/(H1 + H2)^2 < 1; measured down to 0.975), and in both modes a
    newly wetted cell is braked with the dry cell's lambda = 0 (see
    test_liquefied_limit_bit_identical_to_frictionless).
    """
    _, _, l1_free = _ritter(**FRICTIONLESS)
    _, _, l1 = _ritter(
        bed_friction_angle=30.0, pore_pressure_ratio=1.0, pore_pressure_transport=mode
    )
    assert l1_free < 0.01
    assert l1 < 0.01
    assert abs(l1 - l1_free) < 5e-4, (l1, l1_free)


@pytest.mark.parametrize(
    "bed",
    [
        pytest.param(0.1, id="wet-bed"),
        pytest.param(
            0.0,
            id="dry-bed",
        ),
    ],
)
def test_liquefied_limit_bit_identical_to_frictionless(bed):
    """ "ratio" transport carries lambda = 1 exactly (a uniform scalar over a
    conservative update), so (1 - lambda) tan(phi_bed) = 0 and phi_bed = 30 deg
    must not change anything: the run must be bit-identical to phi_bed = 0.

    Holds for a dam break into a wet bed (0.1 m, closed ends), where no cell is
    ever newly wetted. Fails into a dry bed (strict xfail, see the reason), at
    8bcb55a and at 5891abe. Mangeney 30/20 with kappa = 0.3 in
    ratio transport differs by 3e-6 in L1 from a kappa = 0 run with the
    effective friction angle: small, but the liquefied limit is not exact.
    (An intermediate, uncommitted fluxes.py that gave newly wetted cells no
    momentum made this pass for the wrong reason; see
    test_mass_entering_a_dry_cell_brings_its_momentum.)
    """
    free = _ritter(bed=bed, **FRICTIONLESS)
    liquefied = _ritter(
        bed=bed,
        bed_friction_angle=30.0,
        pore_pressure_ratio=1.0,
        pore_pressure_transport="ratio",
    )
    assert np.array_equal(free[0], liquefied[0])
    assert np.array_equal(free[1], liquefied[1])


@pytest.mark.parametrize("order", [1, 2])
def test_mass_entering_a_dry_cell_brings_its_momentum(order):
    """A frictionless layer (H = 0.5 m, u = 2 m/s, flat ground, one row behind
    walls) running onto dry ground: after one CFL step (0.07 s) the two newly
    wetted cells ahead of it must move at least as fast as the layer (the tip
    of a wetting front is faster still: 2 + 2 sqrt(g H) = 6.4 m/s). This is
    what makes the liquefied limit above meaningful at a dry front.

    Measured: 3.07 and 3.17 m/s at order 2 (3.07 and 3.23 at order 1). An
    intermediate, uncommitted fluxes.py gave 1.50 and 0.0 m/s at
    order 2: it counted a dry cell as "held at rest", so the moving side saw a
    wall and the dry side its own (zero) pressure while mass still crossed,
    i.e. mass arrived without its momentum (Ritter L1 0.7275 % -> 0.7418 %).
    """
    grid = RasterModelGrid((3, 12), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    H = grid.add_zeros("mass_flow__thickness", at="node")
    u = grid.add_zeros("mass_flow__x_velocity", at="node")
    row = np.arange(12, 24)
    H[row[1:6]] = 0.5
    u[row[1:6]] = 2.0
    flow = _flow(grid, **FRICTIONLESS, order=order)
    flow.run_one_step(flow.calc_time_step())
    new = row[6:8]
    assert np.all(H[new] > 1e-4), H[new]
    assert np.all(u[new] >= 2.0), u[new]


@pytest.mark.parametrize("phi", [0.0, 30.0])
def test_no_fluid_limit_identical_to_no_pore_pressure_field(phi):
    """kappa = 0, mu = 0 with a pore-pressure field of zeros is bit-identical
    (np.array_equal) to the run without any pore-pressure field (and default
    kappa, mu): the one-phase Coulomb model (phi = 30 deg, a collapsing dam
    break on flat ground) and shallow water (phi = 0, the Ritter run of the
    liquefied test, L1 0.73 %)."""
    base = _ritter(bed_friction_angle=phi, internal_friction_angle=phi)
    zeros = _ritter(
        zero_field=True,
        bed_friction_angle=phi,
        internal_friction_angle=phi,
        pore_pressure_ratio=0.0,
        fluid_viscosity=0.0,
    )
    assert np.array_equal(base[0], zeros[0])
    assert np.array_equal(base[1], zeros[1])
    if phi == 0.0:
        assert base[2] < 0.01


# ---------------------------------------------------------------------------
# 6. Steady viscous channel flow, (49)
# ---------------------------------------------------------------------------

CHANNEL_THETA = 10.0
CHANNEL_H = 0.1  # bed-normal h (m)
CHANNEL_MU = 100.0  # Pa s: rho h^2 / (3 v_f mu) = 0.17 s


@functools.cache
def _channel(
    ncross,
    aspect,
    lateral,
    length=8.0,
    dxi=0.1,
    t_end=1.2,
    kappa=1.0,
    bed_friction_angle=30.0,
    earth_pressure="hydrostatic",
    closed_boundaries="free_slip",
):
    """A slab of bed-normal h = 0.1 m and ``length`` m in a channel along the fall
    line of a 10 deg plane, width 2Y = aspect * h over ``ncross`` cells, closed
    walls all round, lambda = 1 (kappa = 1, D = 0), mu = 100 Pa s.

    Returns ``(y, speed, exact, centre_exact, H_spread, v_max, unsettled)`` at
    the middle column of the slab after t_end (``unsettled``: the component's
    unsettled_projection_count): y from one wall, the slope-parallel speed
    |u| / cos(theta), (49) with Theta = tan(theta).
    """
    cos_t = math.cos(math.radians(CHANNEL_THETA))
    width = aspect * CHANNEL_H
    grid, mid, y = viscous_channel(ncross, width, CHANNEL_H, CHANNEL_THETA, length, dxi)
    nrows, ncols = grid.shape
    flow = _flow(
        grid,
        bed_friction_angle=bed_friction_angle,
        internal_friction_angle=30.0,
        pore_pressure_ratio=kappa,
        fluid_viscosity=CHANNEL_MU,
        lateral_viscous_stress=lateral,
        earth_pressure=earth_pressure,
        closed_boundaries=closed_boundaries,
    )
    flow.run_one_step(t_end)
    u = grid.at_node["mass_flow__x_velocity"].reshape(nrows, ncols)
    v = grid.at_node["mass_flow__y_velocity"].reshape(nrows, ncols)
    H = grid.at_node["mass_flow__thickness"].reshape(nrows, ncols)
    speed = u[1:-1, mid] / cos_t
    kwargs = {
        "pore_pressure_ratio": kappa,
        "fluid_viscosity": CHANNEL_MU,
        "fluid_volume_fraction": VF,
        "mixture_density": RHO,
    }
    exact = an.channel_velocity_profile(
        y, CHANNEL_H, 0.5 * width, CHANNEL_THETA, bed_friction_angle, **kwargs
    )
    centre = float(
        an.channel_velocity_profile(
            0.5 * width, CHANNEL_H, 0.5 * width, CHANNEL_THETA, bed_friction_angle,
            **kwargs,
        )
    )  # fmt: skip
    block = H[1:-1, mid - 5 : mid + 6] * cos_t
    return (
        y,
        speed,
        exact,
        centre,
        float(np.max(np.abs(block - CHANNEL_H))),
        float(np.max(np.abs(v[:, mid]))),
        flow.unsettled_projection_count,
    )


CHANNEL_CASES = [(20, 2.0), (100, 20.0)]


@pytest.mark.parametrize("earth_pressure", ["hydrostatic", "coulomb"])
@pytest.mark.parametrize(("ncross", "aspect"), CHANNEL_CASES, ids=["2Y/H=2", "2Y/H=20"])
def test_channel_flow_49(ncross, aspect, earth_pressure):
    """Steady flow in a rectangular channel, (49): 10 deg, lambda = 1 (no
    Coulomb friction, so no Coulomb wall shear either), mu = 100 Pa s,
    v_f = 0.4, rho = 2000, h = 0.1 m, Theta = tan(theta); an 8 m slab along the
    fall line (0.1 m cells along the slope), closed side walls (no-slip for the
    lateral viscous term), read at mid-slab after 1.2 s = 7 time scales
    rho h^2 / (3 v_f mu).

    Cross-stream profile of the slope-parallel speed against (49), relative to
    its centre-line value (0.186 and 0.284 m/s). Measured: 0.46 % (2Y/H = 2, 20
    cells across) and 0.97 % (2Y/H = 20, 100 cells). Bound: 2 %. The mid-slab
    thickness stays h to 1.1e-12 m and the cross-stream velocity there is 0
    (< 1e-10 m/s).

    With lambda = 1 the solid carries no stress, so earth_pressure="coulomb"
    (the default) gives the same profile. Not bit for bit: (59) lowers lambda
    below 1 where the slab's ends thicken, and the implicit projection couples
    each grid row (measured: 7e-5 and 6e-6 of the centre-line speed;
    cross-stream speed 3e-18 and 2e-12 of it).
    """
    y, speed, exact, centre, h_error, v_max, unsettled = _channel(
        ncross, aspect, True, earth_pressure=earth_pressure
    )
    error = np.max(np.abs(speed - exact)) / centre
    assert error < 0.02, error
    assert h_error < 1e-9
    if earth_pressure == "hydrostatic":
        assert v_max < 1e-10
    else:
        hydrostatic = _channel(ncross, aspect, True)[1]
        assert np.max(np.abs(speed - hydrostatic)) < 1e-3 * centre
        assert v_max < 1e-4 * centre
        assert unsettled == 0


@pytest.mark.parametrize(("ncross", "aspect"), CHANNEL_CASES, ids=["2Y/H=2", "2Y/H=20"])
def test_channel_coulomb_wall_shear_at_lambda_half(ncross, aspect):
    """lambda = 0.5, phi_bed = 5 deg (Theta = tan(10) - 0.5 tan(5) = 0.132),
    phi_int = 30 deg, otherwise the channel of (49). (49) has no Coulomb wall
    shear; earth_pressure="coulomb" adds it at the closed walls, with
    tau <= (1/2) k (1 - lambda) rho g_0 H^2 sin(phi_int) per unit length, and
    between the columns. Hydrostatic earth pressure follows (49) with this
    Theta (within 2 % of the centre-line speed); the wall shear slows the
    whole profile.

    At k = 1 the two walls' Coulomb capacity, k (1 - lambda) h sin(phi_int) /
    (2Y Theta) of the net driving force, is 0.94 of it for 2Y/H = 2 and 0.094
    for 2Y/H = 20. Measured deviation from (49) at 1.2 s, max over the profile
    / centre-line speed: hydrostatic 0.46 % and 0.97 %; coulomb 98.7 % (the
    narrow channel barely moves) and 11.4 %, all of it a slow-down. Asserted:
    hydrostatic < 2 %, coulomb nowhere faster than (49) by more than 2 % and
    slower by more than 2 % on the centre line.
    """
    options = {"kappa": 0.5, "bed_friction_angle": 5.0}
    y, plain, exact, centre, _, _, _ = _channel(ncross, aspect, True, **options)
    assert np.max(np.abs(plain - exact)) / centre < 0.02
    _, rough, _, _, _, v_max, unsettled = _channel(
        ncross, aspect, True, earth_pressure="coulomb", closed_boundaries="rough",
        **options,
    )  # fmt: skip
    middle = ncross // 2
    assert np.all(rough <= exact + 0.02 * centre)
    assert exact[middle] - rough[middle] > 0.02 * centre
    assert v_max < 1e-3 * centre
    assert unsettled == 0


@pytest.mark.parametrize(("ncross", "aspect"), CHANNEL_CASES, ids=["2Y/H=2", "2Y/H=20"])
def test_channel_flow_without_lateral_viscosity_is_a_plug(ncross, aspect):
    """lateral_viscous_stress=False: no wall drag, so every column is a slab of
    (46) (lambda = 1, mu = 100 Pa s): uniform across the channel and equal to
    (46) at t = 1.2 s, 0.2836 m/s (99.9 % of the plug speed
    rho g cos(theta) h^2 Theta / (3 v_f mu) = 0.2838 m/s); measured to
    3.9e-16 and 2.2e-15 relative, bound 1e-9. It fails the 2 % bound of (49):
    measured 140 % (2Y/H = 2) and 84 % (2Y/H = 20) of the centre-line speed.
    """
    y, speed, exact, centre, _, _, _ = _channel(ncross, aspect, False)
    slab = float(
        an.translational_velocity(
            1.2,
            CHANNEL_H,
            CHANNEL_THETA,
            30.0,
            pore_pressure_ratio=1.0,
            fluid_viscosity=CHANNEL_MU,
            fluid_volume_fraction=VF,
            mixture_density=RHO,
        )
    )
    assert np.max(np.abs(speed - slab)) < 1e-9 * slab
    error = np.max(np.abs(speed - exact)) / centre
    assert error > 0.02, error


# ---------------------------------------------------------------------------
# 7. Curvature, (31b)
# ---------------------------------------------------------------------------


def _plane_run(sx, sy, curvature):
    """A 12 x 12 m block (H = 1 m, lambda = 0.3, phi = 15) on the plane
    b = -(sx x + sy y), 30 x 30 cells of 1 m, 2 s."""
    grid = RasterModelGrid((30, 30), xy_spacing=1.0)
    x, y = grid.x_of_node, grid.y_of_node
    grid.add_field("topographic__elevation", -(sx * x + sy * y), at="node")
    block = (np.abs(x - 12.0) < 6.0) & (np.abs(y - 14.0) < 6.0)
    grid.add_field("mass_flow__thickness", np.where(block, 1.0, 0.0), at="node")
    flow = _flow(
        grid, bed_friction_angle=15.0, pore_pressure_ratio=0.3, curvature=curvature
    )
    flow.run_one_step(2.0)
    return _state(grid)


@pytest.mark.parametrize(("sx", "sy"), [(0.5, 0.0), (0.0, 0.25), (0.5, 0.25)], ids=str)
def test_curvature_has_no_effect_on_an_exact_plane(sx, sy):
    """On a plane whose elevations are exact binary fractions (gradients 0.5
    and 0.25, 1 m cells) the discrete Hessian is exactly 0, and curvature=True
    and False give bit-identical fields."""
    off = _plane_run(sx, sy, False)
    on = _plane_run(sx, sy, True)
    for a, b in zip(off, on, strict=True):
        assert np.array_equal(a, b)


@pytest.mark.parametrize(
    ("theta", "azimuth"), [(20.0, 0.0), (25.0, 30.0)], ids=["20-az0", "25-az30"]
)
def test_curvature_has_no_effect_on_a_plane(theta, azimuth):
    """On any plane the bed has no curvature, so curvature=True and False must
    give bit-identical fields (the brief's np.array_equal). Fails at round-off:
    see the xfail reason."""
    slope = math.tan(math.radians(theta))
    a = math.radians(azimuth)
    sx, sy = slope * math.cos(a), slope * math.sin(a)
    off = _plane_run(sx, sy, False)
    on = _plane_run(sx, sy, True)
    for a, b in zip(off, on, strict=True):
        assert np.array_equal(a, b)


def _valley_run(curvature, radius=40.0, t_end=6.0):
    """A 10 m block (H = 1 m, phi = 15, lambda = 0.2) released at x - x0 =
    -32...-22 m on the cylindrical valley b = (x - x0)^2 / (2 R), R = 40 m; one
    core row of 0.5 m cells, closed walls. Returns (x - x0, H, u, KE)."""
    dx = 0.5
    ncols = int(round(100.0 / dx)) + 2
    grid = RasterModelGrid((3, ncols), xy_spacing=dx)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    s = grid.x_of_node - 0.5 * (ncols - 1) * dx
    grid.add_field("topographic__elevation", s**2 / (2.0 * radius), at="node")
    grid.add_field(
        "mass_flow__thickness",
        np.where((s > -32.0) & (s < -22.0), 1.0, 0.0),
        at="node",
    )
    flow = _flow(
        grid, bed_friction_angle=15.0, pore_pressure_ratio=0.2, curvature=curvature
    )
    flow.run_one_step(t_end)
    row = slice(ncols, 2 * ncols)
    H = grid.at_node["mass_flow__thickness"][row]
    u = grid.at_node["mass_flow__x_velocity"][row]
    slope = s[row] / radius
    kinetic = 0.5 * np.sum(H * u**2 * (1.0 + slope**2)) * dx
    return s[row], H, u, kinetic


def test_curvature_brakes_a_mass_in_a_valley():
    """A mass sliding through the bottom of a concave valley (R = 40 m) feels
    the centripetal normal stress rho H u^T (grad grad b) u: more friction with
    curvature=True. After 6 s (the mass has passed the bottom at up to 13 m/s,
    v^2/(R g) up to 0.43): measured kinetic energy (per unit width and
    density) 75.1 vs 90.0 m^4/s^2 (-16.5 %), centroid 7.06 vs 8.44 m (1.4 m
    behind). Asserted: KE at least 10 % lower, centroid behind, and the same
    mass."""
    s, H_on, u_on, ke_on = _valley_run(True)
    _, H_off, u_off, ke_off = _valley_run(False)
    assert ke_on < 0.9 * ke_off, (ke_on, ke_off)
    centroid_on = np.sum(s * H_on) / np.sum(H_on)
    centroid_off = np.sum(s * H_off) / np.sum(H_off)
    assert centroid_on < centroid_off
    assert np.sum(H_on) == pytest.approx(np.sum(H_off), rel=1e-12)


@pytest.mark.parametrize("speed", [2.0, 10.0, 25.0])
@pytest.mark.parametrize("radius", [20.0, 100.0])
def test_coulomb_deceleration_concave_valley_bottom_31b(speed, radius):
    """At the bottom of a valley (bed_dx = 0, cos(theta) = 1, g_0 = g) moving at
    v along x with curvature term b_xx v^2 = v^2 / R, the kernel's deceleration
    is coulomb g (1 + v^2/(R g)) (31b), for coulomb = (1 - lambda) tan(phi)
    (lambda = 0.4, phi = 30 deg). Measured: exact to 1 ulp; bound 1e-14
    relative. The direction of the velocity does not matter."""
    coulomb = 0.6 * math.tan(math.radians(30.0))
    expected = coulomb * G * (1.0 + speed**2 / (radius * G))
    for u, v in ((speed, 0.0), (-speed, 0.0)):
        a = coulomb_deceleration(u, v, 0.0, 0.0, 1.0, coulomb, G, speed**2 / radius, G)
        assert a == pytest.approx(expected, rel=1e-14)
    # Along y, with the curvature term b_yy v^2.
    a = coulomb_deceleration(
        0.0, speed, 0.0, 0.0, 1.0, coulomb, G, speed**2 / radius, G
    )
    assert a == pytest.approx(expected, rel=1e-14)
    # Without the curvature term: plain Coulomb.
    a = coulomb_deceleration(speed, 0.0, 0.0, 0.0, 1.0, coulomb, G, 0.0, G)
    assert a == pytest.approx(coulomb * G, rel=1e-14)


def test_coulomb_deceleration_convex_crest_is_clipped_31b():
    """On a convex crest (b_xx = -1/R) the normal stress factor is
    1 - v^2/(R g): reduced below R g, exactly 0 (the mass leaves the bed, no
    friction) at and above it, never negative."""
    coulomb, radius = 0.5, 30.0
    critical = math.sqrt(radius * G)
    for speed in (0.5 * critical, 0.9 * critical):
        a = coulomb_deceleration(
            speed, 0.0, 0.0, 0.0, 1.0, coulomb, G, -(speed**2) / radius, G
        )
        expected = coulomb * G * (1.0 - speed**2 / (radius * G))
        assert a == pytest.approx(expected, rel=1e-12)
    for speed in (critical * (1.0 + 1e-9), 1.5 * critical, 10.0 * critical):
        a = coulomb_deceleration(
            speed, 0.0, 0.0, 0.0, 1.0, coulomb, G, -(speed**2) / radius, G
        )
        assert a == 0.0


# ---------------------------------------------------------------------------
# 8. Shortcuts: skipping the scalar transport and the drainage
# ---------------------------------------------------------------------------

ISOLATED = (35, 35)  # (row, col) of the isolated static wet cell
ISOLATED_H = 0.01  # m: held by friction, H/dx << 2 (1 - lambda) tan(phi)


def _shortcut_scene(pressure_field, diffusivity=0.0, lam_isolated=0.1, mode="pressure"):
    """A collapsing 3 m block on flat ground (40 x 40 cells of 1 m, closed
    walls, phi = 20, mu = 20 Pa s, lateral viscosity on, kappa = 0) and a
    0.01 m wet cell far away, at (35, 35): in the 2 s run the block spreads
    over rows and columns 1-21 (to the walls), 14 cells short of it.
    ``pressure_field``: False, no pore-pressure field at all; True, a field of
    zeros except lambda = ``lam_isolated`` on the isolated cell.
    Returns the state after 2 s (in four calls) and the component."""
    grid = RasterModelGrid((40, 40), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    H = np.zeros(grid.shape)
    H[7:13, 7:13] = 3.0
    H[ISOLATED] = ISOLATED_H
    grid.add_field("mass_flow__thickness", H.reshape(-1), at="node")
    if pressure_field:
        p = np.zeros(grid.shape)
        p[ISOLATED] = lam_isolated * RHO * G * ISOLATED_H  # flat: sigma_0 = rho g H
        grid.add_field("mass_flow__basal_pore_pressure", p.reshape(-1), at="node")
    flow = _flow(
        grid,
        bed_friction_angle=20.0,
        fluid_viscosity=20.0,
        hydraulic_diffusivity=diffusivity,
        pore_pressure_transport=mode,
    )
    for _ in range(4):
        flow.run_one_step(0.5)
    return _state(grid), flow


def _flow_part(state, shape=(40, 40)):
    """Thickness and velocities with the isolated cell masked out."""
    node = ISOLATED[0] * shape[1] + ISOLATED[1]
    out = []
    for field in state[:3]:
        field = field.copy()
        field[node] = 0.0
        out.append(field)
    return out


@pytest.mark.parametrize("mode", MODES)
def test_skipping_scalar_transport_changes_nothing(mode):
    """No pore pressure anywhere (kappa = 0, no field: the scalar transport is
    skipped) vs the same scene with the transport forced on by lambda = 0.1 on
    the isolated static cell (zeros on the flow): thickness and velocities of
    the flow are bit-identical (np.array_equal), and the isolated cell stays
    bit-for-bit at rest with its lambda (D = 0). Measured: identical.
    """
    plain, flow_plain = _shortcut_scene(False, mode=mode)
    forced, flow_forced = _shortcut_scene(True, mode=mode)
    assert (
        flow_plain._stepper.scalar_count == 0 and flow_forced._stepper.scalar_count == 1
    )
    for a, b in zip(_flow_part(plain), _flow_part(forced), strict=True):
        assert np.array_equal(a, b)
    node = ISOLATED[0] * 40 + ISOLATED[1]
    assert forced[0][node] == ISOLATED_H
    assert forced[1][node] == 0.0 and forced[2][node] == 0.0
    assert forced[3][node] == pytest.approx(0.1 * RHO * G * ISOLATED_H, rel=1e-12)
    # The flow really moved (so the comparison means something).
    assert np.max(plain[0]) < 2.0
    assert flow_plain.grid.at_node["mass_flow__max_speed"].max() > 1.0


@pytest.mark.parametrize("mode", MODES)
def test_skipping_drainage_changes_nothing(mode):
    """kappa = 0 on the flow and lambda = 0.1 on the isolated static cell: D = 0
    (one transported scalar) vs D = 0.01 m2/s (two: the drainage age as well).
    The flow is bit-identical; only the isolated cell's lambda differs (it
    drains: h/sqrt(4Dt) = 0.035 after 2 s, lambda = 6e-216 vs 0.1)."""
    still, flow_still = _shortcut_scene(True, diffusivity=0.0, mode=mode)
    drained, flow_drained = _shortcut_scene(True, diffusivity=0.01, mode=mode)
    assert (
        flow_still._stepper.scalar_count == 1
        and flow_drained._stepper.scalar_count == 3
    )
    for a, b in zip(_flow_part(still), _flow_part(drained), strict=True):
        assert np.array_equal(a, b)
    node = ISOLATED[0] * 40 + ISOLATED[1]
    lam_drained = drained[3][node] / (RHO * G * ISOLATED_H)
    expected = float(an.basal_pore_pressure_ratio(ISOLATED_H, 2.0, 0.01, 0.1))
    assert lam_drained == pytest.approx(expected, abs=1e-12)
    assert still[3][node] == pytest.approx(0.1 * RHO * G * ISOLATED_H, rel=1e-12)
    assert np.all(still[3][np.arange(still[3].size) != node] == 0.0)


# ---------------------------------------------------------------------------
# 9. Frame invariance and volume with every term on
# ---------------------------------------------------------------------------


def _full_scene(z, H, u, v, lam, mode, curvature, earth_pressure="coulomb"):
    n = z.shape[0]
    grid = RasterModelGrid((n, n), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_field("topographic__elevation", z.reshape(-1).copy(), at="node")
    grid.add_field("mass_flow__thickness", H.reshape(-1).copy(), at="node")
    grid.add_field("mass_flow__x_velocity", u.reshape(-1).copy(), at="node")
    grid.add_field("mass_flow__y_velocity", v.reshape(-1).copy(), at="node")
    sigma0 = _sigma0(grid)
    grid.add_field(
        "mass_flow__basal_pore_pressure", lam.reshape(-1) * sigma0, at="node"
    )
    flow = _flow(
        grid,
        bed_friction_angle=20.0,
        fluid_viscosity=20.0,
        hydraulic_diffusivity=0.01,
        pore_pressure_transport=mode,
        curvature=curvature,
        lateral_viscous_stress=True,
        earth_pressure=earth_pressure,
        internal_friction_angle=30.0,
    )
    return grid, flow


@pytest.mark.parametrize("earth_pressure", ["hydrostatic", "coulomb"])
@pytest.mark.parametrize("curvature", [False, True])
@pytest.mark.parametrize("mode", MODES)
def test_transposed_scene_with_pore_pressure_and_viscosity(
    mode, curvature, earth_pressure
):
    """D = 0.01 m2/s, a random lambda field in [0.2, 0.8], mu = 20 Pa s with
    the lateral viscous term, a smooth random bed tilted along a diagonal, a
    mound with a random initial velocity; 24 x 24 cells, closed walls, 2 s in
    four calls. The scene transposed (z.T, H.T, p.T, u <-> v) gives the
    transposed answer.

    Measured: curvature=False bit-identical (max difference 0 in H, u, v and
    p_bed: asserted np.array_equal); curvature=True max |dH| = 8.9e-16 m,
    |du|, |dv| <= 7.5e-15 m/s, |dp| <= 1.1e-15 rho g H_max (the Hessian's
    cross term is summed in another order; DESIGN 7), bounds 1e-12 m, 1e-12
    m/s, 1e-12 rho g H_max. Volume conserved to <= 1.7e-16 relative (bound
    1e-12) in both runs. The mound moves (max |dH| 2.3 m, |u| up to 5.2 m/s).
    earth_pressure="coulomb" adds k_act/pass and the transverse shear, with
    rough walls: the same bounds hold (measured: bit-identical without
    curvature, like the hydrostatic runs).
    """
    rng = np.random.default_rng(7)
    n = 24
    shape = (n, n)
    yy, xx = np.mgrid[0:n, 0:n].astype(float)
    z = smooth_noise(rng, shape, 1.5) - 0.3 * xx - 0.15 * yy
    H = np.maximum(0.0, 2.5 - 0.12 * ((xx - 8.0) ** 2 + (yy - 13.0) ** 2))
    H[[0, -1], :] = 0.0
    H[:, [0, -1]] = 0.0
    u = np.where(H > 0.0, smooth_noise(rng, shape, 1.0), 0.0)
    v = np.where(H > 0.0, smooth_noise(rng, shape, 1.0), 0.0)
    lam = rng.uniform(0.2, 0.8, shape)
    g1, f1 = _full_scene(z, H, u, v, lam, mode, curvature, earth_pressure)
    g2, f2 = _full_scene(z.T, H.T, v.T, u.T, lam.T, mode, curvature, earth_pressure)
    volume = f1.volume
    assert f2.volume == pytest.approx(volume, rel=1e-14)
    for _ in range(4):
        f1.run_one_step(0.5)
        f2.run_one_step(0.5)
    assert abs(f1.volume - volume) <= 1e-12 * volume
    assert abs(f2.volume - volume) <= 1e-12 * volume

    def field(grid, name):
        return grid.at_node[name].reshape(shape)

    H1, H2 = field(g1, FIELDS[0]), field(g2, FIELDS[0])
    pairs = [
        (H1, H2.T, 1e-12),
        (field(g1, FIELDS[1]), field(g2, FIELDS[2]).T, 1e-12),
        (field(g1, FIELDS[2]), field(g2, FIELDS[1]).T, 1e-12),
        (field(g1, FIELDS[3]), field(g2, FIELDS[3]).T, 1e-12 * RHO * G * H.max()),
    ]
    for a, b, bound in pairs:
        if curvature:
            assert np.max(np.abs(a - b)) < bound
        else:
            assert np.array_equal(a, b)
    # Everything was exercised: the mound moved, lambda drained.
    assert np.max(np.abs(H1 - H)) > 0.1
    assert np.max(np.abs(field(g1, FIELDS[1]))) > 0.1
