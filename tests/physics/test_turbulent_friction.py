"""Voellmy's turbulent basal resistance
(``landlab_coulomb.physics.turbulent_friction``) and its branch of the rheology
seam (``basal_rheology.basal_resistance``).

Every expected value is computed by hand in the test.
"""

import math

import pytest

from landlab_coulomb.parameters import Parameters
from landlab_coulomb.physics.basal_rheology import (
    COULOMB,
    RHEOLOGIES,
    VOELLMY,
    basal_resistance,
)
from landlab_coulomb.physics.turbulent_friction import (
    turbulent_coefficient,
    turbulent_projection,
)
from landlab_coulomb.state import zeros_bed_geometry

G = 9.80665
EPS = 2.220446049250313e-16
THETA = math.radians(30.0)
TAN, COS = math.tan(THETA), math.cos(THETA)


def _parameters(rheology, inverse_xi=1.0 / 500.0):
    return Parameters(
        order=2, curvature=False, pressure_mode=False, first_term=False,
        density=2000.0, gravity=G, dry_thickness=1e-6, dx=1.0, dy=1.0,
        diffusivity=0.0, drag_coefficient=0.0, viscosity=0.0,
        denominator_floor=0.5, rheology=rheology,
        inverse_turbulence_coefficient=inverse_xi,
    )  # fmt: skip


def _plane():
    """Cell (1, 1) of a 30 degree plane falling in +x."""
    geometry = zeros_bed_geometry((3, 3))
    geometry.slope_x[1, 1] = -TAN
    geometry.cos_theta[1, 1] = COS
    return geometry


def _resist(rheology, u, v, dt, thickness=1.0, inverse_xi=1.0 / 500.0, mu=0.5):
    g0 = G * COS * COS
    return basal_resistance(
        _parameters(rheology, inverse_xi), _plane(), 1, 1, thickness, u, v, u, v,
        mu, g0, dt,
    )  # fmt: skip


def test_voellmy_is_a_named_rheology():
    assert RHEOLOGIES == {"coulomb": COULOMB, "voellmy": VOELLMY}
    assert COULOMB != VOELLMY


def test_turbulent_coefficient_values():
    """beta = g (|V| / |u|) / (xi c H): along the fall line |V| = |u| / c, so
    g / (xi c^2 H); along a contour |V| = |u|, so g / (xi c H); flat, g / (xi
    H); at rest 0."""
    xi, big_h = 250.0, 2.0
    along = turbulent_coefficient(-3.0, 0.0, -TAN, 0.0, COS, big_h, 1 / xi, G)
    assert along == pytest.approx(G / (xi * COS * COS * big_h), rel=4 * EPS)
    across = turbulent_coefficient(0.0, 0.7, -TAN, 0.0, COS, big_h, 1 / xi, G)
    assert across == pytest.approx(G / (xi * COS * big_h), rel=4 * EPS)
    flat = turbulent_coefficient(0.3, -0.4, 0.0, 0.0, 1.0, big_h, 1 / xi, G)
    assert flat == pytest.approx(G / (xi * big_h), rel=4 * EPS)
    assert turbulent_coefficient(0.0, 0.0, -TAN, 0.0, COS, big_h, 1 / xi, G) == 0.0


@pytest.mark.parametrize("speed", [1e-12, 1e-3, 1.0, 30.0, 1e4])
@pytest.mark.parametrize("beta_dt", [1e-14, 1e-6, 1e-2, 1.0, 1e6])
def test_turbulent_projection_solves_its_equation(speed, beta_dt):
    """s = R - beta_dt s^2 to round-off for beta_dt R from 1e-26 to 1e10
    (the textbook root (sqrt(1 + 4 beta_dt R) - 1) / (2 beta_dt) is 0 below
    about 1e-16), with the direction of (u, v) kept."""
    u, v = 0.6 * speed, -0.8 * speed
    u_new, v_new = turbulent_projection(u, v, beta_dt)
    s = math.hypot(u_new, v_new)
    assert 0.0 < s <= speed
    assert s + beta_dt * s * s == pytest.approx(speed, rel=8 * EPS)
    assert u_new / v_new == pytest.approx(-0.75, rel=4 * EPS)


def test_turbulent_projection_without_turbulence_is_the_identity():
    assert turbulent_projection(1.25, -3.5, 0.0) == (1.25, -3.5)
    assert turbulent_projection(0.0, 0.0, 5.0) == (0.0, 0.0)


def test_voellmy_update_solves_the_joint_implicit_equation():
    """Down the fall line of the 30 degree plane, mu = 0.5, H = 1 m, xi =
    500 m/s2, dt = 0.1 s: the new horizontal speed s solves s = s* - dt a_c -
    dt beta s^2 with a_c = mu g c^2 and beta = g / (xi c^2 H), the direction
    is kept, and the impulse is the Coulomb one."""
    u_trial, v_trial, dt = 6.0, 0.0, 0.1
    u, v, impulse = _resist(VOELLMY, u_trial, v_trial, dt)
    coulomb_impulse = dt * 0.5 * G * COS * COS
    beta = G / (500.0 * COS * COS)
    assert impulse == pytest.approx(coulomb_impulse, rel=4 * EPS)
    assert v == 0.0 and u > 0.0
    assert u + dt * beta * u * u == pytest.approx(
        u_trial - coulomb_impulse, rel=8 * EPS
    )
    assert impulse == _resist(COULOMB, u_trial, v_trial, dt)[2]


def test_voellmy_keeps_the_direction_off_the_fall_line():
    u_trial, v_trial = 2.0, -3.0
    u, v, _ = _resist(VOELLMY, u_trial, v_trial, 0.05)
    assert 0.0 < math.hypot(u, v) < math.hypot(*_resist(COULOMB, 2.0, -3.0, 0.05)[:2])
    assert u / v == pytest.approx(u_trial / v_trial, rel=4 * EPS)


@pytest.mark.parametrize("excess", [-0.5, 0.0, 1e-10])
def test_voellmy_arrests_where_coulomb_does(excess):
    """A trial speed at or below the Coulomb impulse (within the arrest
    tolerance, 1e-9 of it) ends the step exactly at rest, as with Coulomb
    alone; the turbulent term cannot move it. The impulse, what the rest test
    takes as the bed's capacity, is the Coulomb one."""
    dt = 0.2
    coulomb_impulse = dt * 0.5 * G * COS * COS
    u_trial = coulomb_impulse * (1.0 + excess)
    u, v, impulse = _resist(VOELLMY, u_trial, 0.0, dt)
    assert (u, v) == (0.0, 0.0)
    assert impulse == _resist(COULOMB, u_trial, 0.0, dt)[2]


@pytest.mark.parametrize(("u_trial", "v_trial"), [(6.0, 0.0), (0.1, 2.0), (0.5, 0.0)])
def test_voellmy_without_turbulence_is_coulomb_bit_for_bit(u_trial, v_trial):
    """1 / xi = 0 (xi -> inf): the Voellmy branch returns Coulomb's result."""
    assert _resist(VOELLMY, u_trial, v_trial, 0.1, inverse_xi=0.0) == _resist(
        COULOMB, u_trial, v_trial, 0.1, inverse_xi=0.0
    )


def test_voellmy_dry_cell_has_no_velocity():
    assert _resist(VOELLMY, 3.0, 4.0, 0.1, thickness=1e-7) == (0.0, 0.0, 0.0)
