"""Basal Coulomb friction (``landlab_coulomb.physics.coulomb_friction``).

Every expected value is computed by hand (closed-form algebra written out in
the test).
"""

import math

import pytest

from landlab_coulomb.physics.coulomb_friction import (
    coulomb_deceleration,
    project_velocity,
)

G = 9.80665


def test_project_velocity_values():
    """|u| <- max(0, |u| - dt a), direction kept."""
    assert project_velocity(3.0, 4.0, 1.0, 2.0) == pytest.approx((1.8, 2.4))
    # |u| = 5 -> 5 - 0.5*2 = 4: scale 0.8.
    assert project_velocity(3.0, 4.0, 0.5, 2.0) == pytest.approx((2.4, 3.2))
    assert project_velocity(1.0, 0.0, 1.0, 0.0) == (1.0, 0.0)
    assert project_velocity(-2.0, 0.0, 0.25, 4.0) == pytest.approx((-1.0, 0.0))


def test_project_velocity_arrest_is_exact():
    """Below the Coulomb impulse, and exactly at it, the result is exactly 0."""
    assert project_velocity(0.3, 0.4, 1.0, 2.0) == (0.0, 0.0)
    assert project_velocity(3.0, 4.0, 2.5, 2.0) == (0.0, 0.0)  # 5 - 2.5*2 = 0
    assert project_velocity(0.0, 0.0, 1.0, 0.0) == (0.0, 0.0)
    u, v = project_velocity(-1e-3, 2e-3, 0.01, 9.0)
    assert u == 0.0 and v == 0.0


def test_coulomb_deceleration_values():
    """mu g_0 u / (c |V|) per unit |u|.

    At rest: mu g_0. Flat bed (c = 1, |V| = |u|): mu g_0 in any direction. On a
    30 degree plane falling in +x (b_x = -tan 30): along the fall line |V| = |u|/c,
    so mu g_0; across it |V| = |u|, so mu g_0 / c. Curvature u^T H u = g doubles
    the normal stress; -2 g clips it to zero (the mass leaves the bed).
    """
    mu, g0 = 0.5, 8.0
    t = math.tan(math.radians(30.0))
    c = math.cos(math.radians(30.0))
    assert coulomb_deceleration(0.0, 0.0, -t, 0.0, c, mu, g0, 0.0, G) == mu * g0
    assert coulomb_deceleration(0.3, -0.7, 0.0, 0.0, 1.0, mu, g0, 0.0, G) == (
        pytest.approx(mu * g0, rel=1e-15)
    )
    down = coulomb_deceleration(2.0, 0.0, -t, 0.0, c, mu, g0, 0.0, G)
    assert down == pytest.approx(mu * g0, rel=1e-14)
    across = coulomb_deceleration(0.0, 2.0, -t, 0.0, c, mu, g0, 0.0, G)
    assert across == pytest.approx(mu * g0 / c, rel=1e-14)
    assert coulomb_deceleration(1.0, 0.0, 0.0, 0.0, 1.0, mu, g0, G, G) == (
        pytest.approx(2.0 * mu * g0, rel=1e-15)
    )
    assert coulomb_deceleration(1.0, 0.0, 0.0, 0.0, 1.0, mu, g0, -2.0 * G, G) == 0.0
