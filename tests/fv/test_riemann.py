"""The HLL Riemann solver (``landlab_coulomb.fv.riemann``).

Every expected value is computed by hand (closed-form algebra written out in
the test), not by re-running the kernel's own code path.
"""

import math

import pytest

from landlab_coulomb.fv.riemann import einfeldt_speeds, hll_flux, wall_momentum_flux

G = 9.80665


def test_einfeldt_speeds_dry_states():
    """Dry right: (u_l - a_l, u_l + 2 a_l); dry left: (u_r - 2 a_r, u_r + a_r).

    g = 9, h = 1 gives a = 3 exactly.
    """
    assert einfeldt_speeds(1.0, 0.0, 0.0, 0.0, 9.0) == (-3.0, 6.0)
    assert einfeldt_speeds(0.0, 0.0, 1.0, 2.0, 9.0) == (2.0 - 6.0, 2.0 + 3.0)


def test_einfeldt_speeds_wet_hand_case():
    """h_l = 4, u_l = 1, h_r = 1, u_r = -1, g = 9.

    a_l = 6, a_r = 3, Roe u = (2*1 + 1*(-1))/3 = 1/3, Roe a = sqrt(9*5/2).
    s_l = min(1 - 6, 1/3 - sqrt(22.5)) = -5; s_r = max(-1 + 3, 1/3 + sqrt(22.5)).
    """
    s_l, s_r = einfeldt_speeds(4.0, 1.0, 1.0, -1.0, 9.0)
    assert s_l == pytest.approx(-5.0, rel=1e-15)
    assert s_r == pytest.approx(1.0 / 3.0 + math.sqrt(22.5), rel=1e-15)


@pytest.mark.parametrize(
    "h, u",
    [(1.0, 0.0), (2.0, 0.7), (0.3, -1.2), (1.0, 10.0), (1.0, -10.0), (1e-8, 0.3)],
)
def test_hll_consistency(h, u):
    """F(U, U) is the physical flux (h u, h u^2 + g h^2 / 2), sub- and supersonic."""
    mass, momentum = hll_flux(h, u, h, u, G)
    assert mass == pytest.approx(h * u, rel=1e-13, abs=1e-300)
    assert momentum == pytest.approx(h * u * u + 0.5 * G * h * h, rel=1e-13)


def test_hll_hand_case():
    """h_l = 4, u_l = 1, h_r = 1, u_r = -1, g = 9 (speeds from the test above).

    q_l = 4, q_r = -1, m_l = 4 + 72 = 76, m_r = 1 + 4.5 = 5.5, s_l = -5:
    mass = (s_r 4 - 5 + (-5) s_r (1 - 4)) / (s_r + 5) = (19 s_r - 5) / (s_r + 5)
    momentum = (76 s_r + 5 * 5.5 + (-5) s_r (-1 - 4)) / (s_r + 5)
             = (101 s_r + 27.5) / (s_r + 5).
    """
    s_r = 1.0 / 3.0 + math.sqrt(22.5)
    mass, momentum = hll_flux(4.0, 1.0, 1.0, -1.0, 9.0)
    assert mass == pytest.approx((19.0 * s_r - 5.0) / (s_r + 5.0), rel=1e-14)
    assert momentum == pytest.approx((101.0 * s_r + 27.5) / (s_r + 5.0), rel=1e-14)


def test_hll_dam_break_into_dry():
    """h_l = 1 at rest against a dry right state, g = 9 (a = 3, s = (-3, 6)).

    mass = (-3)(6)(0 - 1)/9 = 2 = (2/3) a h; momentum = 6 (g/2) / 9 = g/3 = 3.
    """
    mass, momentum = hll_flux(1.0, 0.0, 0.0, 0.0, 9.0)
    assert mass == pytest.approx(2.0, rel=1e-15)
    assert momentum == pytest.approx(3.0, rel=1e-15)
    assert hll_flux(0.0, 0.0, 0.0, 0.0, 9.0) == (0.0, 0.0)


@pytest.mark.parametrize("h_high, h_low", [(2.0, 1.0), (1.0, 1e-3), (5.0, 4.9)])
def test_hll_dam_break_mass_flux_sign(h_high, h_low):
    """Still water flows from the deep side to the shallow side: sign of H u."""
    mass, _ = hll_flux(h_high, 0.0, h_low, 0.0, G)
    assert mass > 0.0
    mass_mirror, _ = hll_flux(h_low, 0.0, h_high, 0.0, G)
    assert mass_mirror == pytest.approx(-mass, rel=1e-14)


def test_hll_supersonic_upwinds():
    """All speeds positive (u = 10 > a ~ 3.13): the flux is the left flux exactly."""
    mass, momentum = hll_flux(1.0, 10.0, 0.5, 10.0, G)
    assert mass == 10.0
    assert momentum == 100.0 + 0.5 * G


def test_wall_momentum_flux():
    """Wall flux = HLL flux against the mirror state (h, -u).

    With the Einfeldt speeds s = -+(a - min(u, 0)) - max(u, 0) ... written out:
    u > 0 (into the wall): s_l = -a, s_r = a, flux = h u^2 + g h^2/2 + a h u;
    u < 0 (away from it): s_l = u - a, s_r = a - u, flux = g h^2/2 + a h u,
    clipped at zero. h = 2, g = 10: a = sqrt(20).
    """
    a = math.sqrt(20.0)
    assert wall_momentum_flux(2.0, 0.0, 10.0) == 20.0
    assert wall_momentum_flux(2.0, 1.0, 10.0) == pytest.approx(2.0 + 20.0 + 2 * a)
    assert wall_momentum_flux(2.0, -1.0, 10.0) == pytest.approx(20.0 - 2 * a)
    assert wall_momentum_flux(2.0, -10.0, 10.0) == 0.0  # 20 - 20 a < 0: clipped
    assert wall_momentum_flux(0.0, 3.0, 10.0) == 0.0
