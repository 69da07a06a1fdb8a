"""Tests of landlab_coulomb.analytic against independent checks.

Each test compares a function with something it does not itself compute:
a classical limit, a symmetry, a finite-difference residual of the ODE/PDE
it claims to solve, an independent numerical solution, or a value computed
by hand (arithmetic in the comment).
"""

import math

import numpy as np
import pytest

from landlab_coulomb import analytic as an

G = 9.80665


def rad(deg):
    return math.radians(deg)


# ---------------------------------------------------------------------------
# (24), (25)
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("phi", [0.0, 10.0, 25.0, 30.0, 42.0, 60.0])
def test_earth_pressure_rankine_limit(phi):
    # phi_bed = 0: (24) -> Rankine (1 -/+ sin phi)/(1 +/- sin phi)
    k_act, k_pass = an.earth_pressure_coefficients(phi, 0.0)
    s = math.sin(rad(phi))
    assert k_act == pytest.approx((1 - s) / (1 + s), rel=1e-12)
    assert k_pass == pytest.approx((1 + s) / (1 - s), rel=1e-12)
    # Rankine coefficients are reciprocal
    assert k_act * k_pass == pytest.approx(1.0, rel=1e-12)


def test_earth_pressure_hand_value():
    # phi_int = 35, phi_bed = 20: cos^2(35) = 0.6710101, 1 + tan^2(20) = 1.1324743
    # root = sqrt(1 - 0.6710101 * 1.1324743) = sqrt(0.2400983) = 0.4899983
    # k_act = 2 (1 - 0.4899983)/0.6710101 - 1 = 1.5201015 - 1 = 0.5201015,
    # k_pass = 2 (1 + 0.4899983)/0.6710101 - 1 = 4.4410609 - 1 = 3.4410609
    k_act, k_pass = an.earth_pressure_coefficients(35.0, 20.0)
    assert k_act == pytest.approx(0.5201015, abs=2e-7)
    assert k_pass == pytest.approx(3.4410609, abs=2e-7)


def test_earth_pressure_locking_and_continuity():
    phi_int = 30.0
    s2 = math.sin(rad(phi_int)) ** 2
    k25 = (1 + s2) / (1 - s2)  # (25) = 1.25/0.75 = 5/3
    assert k25 == pytest.approx(5.0 / 3.0)
    # at and above phi_bed = phi_int both are (25)
    for phi_bed in (30.0, 31.0, 45.0):
        k_act, k_pass = an.earth_pressure_coefficients(phi_int, phi_bed)
        assert k_act == pytest.approx(k25) and k_pass == pytest.approx(k25)
    # (24) tends continuously to (25) as phi_bed -> phi_int from below
    k_act, k_pass = an.earth_pressure_coefficients(phi_int, phi_int - 1e-8)
    assert k_act == pytest.approx(k25, abs=1e-3)
    assert k_pass == pytest.approx(k25, abs=1e-3)
    # ordering and monotonicity in phi_bed (Figure 4): k_act rises from the
    # Rankine value 1/3 and k_pass falls from 3, both to (25) = 5/3
    phi_bed = np.linspace(0.0, 29.9, 200)
    k_act, k_pass = an.earth_pressure_coefficients(phi_int, phi_bed)
    assert np.all(k_act < k25) and np.all(k_pass > k25)
    assert np.all(np.diff(k_act) > 0) and np.all(np.diff(k_pass) < 0)


@pytest.mark.parametrize(
    "args", [(-1.0, 10.0), (90.0, 10.0), (30.0, -0.1), (30.0, 90.0), (np.nan, 1.0)]
)
def test_earth_pressure_rejects_bad_angles(args):
    with pytest.raises(ValueError, match="friction_angle.*\\[0, 90\\)"):
        an.earth_pressure_coefficients(*args)


def test_theta_parameter_hand_values():
    # tan 20 - 0.5 tan 30 = 0.363970 - 0.288675 = 0.075295
    assert an.theta_parameter(20.0, 30.0, 0.5) == pytest.approx(0.075295, abs=1e-6)
    # fully liquefied: Theta = tan theta regardless of friction
    assert an.theta_parameter(15.0, 40.0, 1.0) == pytest.approx(math.tan(rad(15)))
    with pytest.raises(ValueError, match="pore_pressure_ratio"):
        an.theta_parameter(20.0, 30.0, 1.5)


# ---------------------------------------------------------------------------
# (46) translational motion and arrest
# ---------------------------------------------------------------------------

SLAB = dict(thickness=0.5, slope_angle=32.0, bed_friction_angle=30.0)


@pytest.mark.parametrize("lam", [0.0, 0.4])
def test_translational_velocity_solves_ode(lam):
    # (44): dv/dt = g_z Theta - v / tau, tau = rho H^2 / (3 v_f mu)
    mu, vf, rho, H, v0 = 50.0, 0.4, 2000.0, 0.5, 1.5
    tau = rho * H**2 / (3 * vf * mu)  # 500/60 = 8.333 s
    t = np.linspace(0.5, 30.0, 400)
    kw = dict(SLAB, pore_pressure_ratio=lam, fluid_viscosity=mu, initial_velocity=v0)
    dt = 1e-4
    v = an.translational_velocity(t, **kw)
    dvdt = (
        an.translational_velocity(t + dt, **kw)
        - an.translational_velocity(t - dt, **kw)
    ) / (2 * dt)
    g_z = G * math.cos(rad(32.0))
    big_theta = math.tan(rad(32)) - (1 - lam) * math.tan(rad(30))
    assert np.allclose(dvdt, g_z * big_theta - v / tau, rtol=0, atol=1e-6)
    assert an.translational_velocity(0.0, **kw) == pytest.approx(v0)
    # steady state v_inf = g_z Theta tau
    assert an.translational_velocity(1e4, **kw) == pytest.approx(
        g_z * big_theta * tau, rel=1e-12
    )


def test_translational_velocity_inviscid_limit():
    # mu = 0: v = v0 + g_z Theta t. 35 deg, 30 deg, t = 2 s:
    # 9.80665 * cos35 = 8.033137, tan35 - tan30 = 0.700208 - 0.577350 = 0.122857
    # v = 8.033137 * 0.122857 * 2 = 1.973859
    assert an.translational_velocity(2.0, 1.0, 35.0, 30.0) == pytest.approx(
        1.973859, abs=2e-6
    )
    # the viscous solution tends to it as mu -> 0
    t = np.linspace(0, 20, 11)
    v0 = an.translational_velocity(t, 1.0, 35.0, 30.0, initial_velocity=2.0)
    v1 = an.translational_velocity(
        t, 1.0, 35.0, 30.0, fluid_viscosity=1e-9, initial_velocity=2.0
    )
    assert np.allclose(v1, v0, rtol=1e-8)


@pytest.mark.parametrize("lam", [0.0, 0.4])
def test_voellmy_slab_velocity_solves_ode(lam):
    # dv/dt = g_z Theta - g v^2 / (xi H), from rest; tends to v_inf, where the
    # two balance.
    xi = 200.0
    kw = dict(SLAB, turbulence_coefficient=xi, pore_pressure_ratio=lam)
    t = np.linspace(0.5, 30.0, 400)
    dt = 1e-4
    v = an.voellmy_slab_velocity(t, **kw)
    dvdt = (
        an.voellmy_slab_velocity(t + dt, **kw) - an.voellmy_slab_velocity(t - dt, **kw)
    ) / (2 * dt)
    g_z = G * math.cos(rad(32.0))
    big_theta = math.tan(rad(32)) - (1 - lam) * math.tan(rad(30))
    resistance = G / (xi * SLAB["thickness"])
    assert np.allclose(dvdt, g_z * big_theta - resistance * v**2, rtol=0, atol=1e-6)
    assert an.voellmy_slab_velocity(0.0, **kw) == 0.0
    assert an.voellmy_slab_velocity(1e4, **kw) == pytest.approx(
        math.sqrt(g_z * big_theta / resistance), rel=1e-12
    )


def test_voellmy_slab_velocity_at_rest_and_validation():
    # Theta <= 0: no motion from rest; xi must be positive.
    assert an.voellmy_slab_velocity(3.0, 1.0, 20.0, 30.0, 100.0) == 0.0
    assert an.voellmy_slab_velocity(3.0, 1.0, 30.0, 30.0, 100.0) == 0.0
    with pytest.raises(ValueError, match="turbulence_coefficient"):
        an.voellmy_slab_velocity(1.0, 1.0, 35.0, 20.0, 0.0)


@pytest.mark.parametrize("mu", [0.0, 20.0])
@pytest.mark.parametrize("lam", [0.0, 0.3])
def test_arrest_time_and_zero_after(mu, lam):
    kw = dict(
        thickness=0.8,
        slope_angle=20.0,
        bed_friction_angle=35.0,
        pore_pressure_ratio=lam,
        fluid_viscosity=mu,
    )
    v0 = 8.0
    t_star = an.arrest_time(v0, **kw)
    assert 0 < t_star < np.inf
    # speed is positive just before arrest and exactly zero at/after it
    before = an.translational_velocity(t_star * (1 - 1e-6), initial_velocity=v0, **kw)
    assert before > 0
    after = an.translational_velocity(
        t_star * np.array([1.0 + 1e-9, 1.5, 10.0, 1e3]), initial_velocity=v0, **kw
    )
    assert np.all(after == 0.0)
    # the unclipped (46) crosses zero at t*: linear extrapolation of the
    # speed from just before t* lands on t*
    t1, t2 = t_star * (1 - 2e-4), t_star * (1 - 1e-4)
    v1 = an.translational_velocity(t1, initial_velocity=v0, **kw)
    v2 = an.translational_velocity(t2, initial_velocity=v0, **kw)
    t_cross = t2 - v2 * (t2 - t1) / (v2 - v1)
    assert t_cross == pytest.approx(t_star, rel=1e-7)


def test_arrest_time_hand_value_and_infinite():
    # 10 m/s on 20 deg with phi_bed = 30 deg, inviscid:
    # g_z = 9.80665 cos20 = 9.215226, |Theta| = tan30 - tan20 = 0.213380
    # t* = 10 / (9.215226 * 0.213380) = 5.08559 s
    assert an.arrest_time(10.0, 1.0, 20.0, 30.0) == pytest.approx(5.08559, abs=2e-5)
    # viscous closed form: tau ln(1 - v0/v_inf), tau = 2000/(3*0.4*10) = 166.67 s
    tau = 2000 * 1.0 / (3 * 0.4 * 10.0)
    v_inf = 9.215226 * (-0.213380) * tau
    t_visc = an.arrest_time(10.0, 1.0, 20.0, 30.0, fluid_viscosity=10.0)
    assert t_visc == pytest.approx(tau * math.log(1 - 10.0 / v_inf), rel=1e-5)
    assert t_visc < 5.08559  # viscous drag shortens the stopping time
    assert an.arrest_time(10.0, 1.0, 35.0, 30.0) == np.inf
    assert an.arrest_time(10.0, 1.0, 30.0, 30.0, fluid_viscosity=1.0) == np.inf
    assert an.arrest_time(0.0, 1.0, 20.0, 30.0) == 0.0


def test_translational_velocity_broadcasts():
    t = np.linspace(0, 5, 6)[:, None]
    theta = np.array([25.0, 30.0, 35.0])[None, :]
    v = an.translational_velocity(t, 1.0, theta, 30.0)
    assert v.shape == (6, 3)
    assert np.all(v[:, 0] == 0) and np.all(v[:, 1] == 0) and np.all(v[1:, 2] > 0)


# ---------------------------------------------------------------------------
# (49) channel flow
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("ratio", [2.0, 20.0])  # 2Y/H, as in Figure 6
def test_channel_profile_solves_corrected_48(ratio):
    H, mu, vf, rho, theta, phi, lam = 1.0, 500.0, 0.4, 2000.0, 10.0, 20.0, 0.8
    Y = ratio * H / 2
    kw = dict(
        thickness=H,
        half_width=Y,
        slope_angle=theta,
        bed_friction_angle=phi,
        pore_pressure_ratio=lam,
        fluid_viscosity=mu,
        fluid_volume_fraction=vf,
        mixture_density=rho,
    )
    n = 2001
    y = np.linspace(0.0, 2 * Y, n)
    v = an.channel_velocity_profile(y, **kw)
    d = y[1] - y[0]
    eta2 = (v[2:] - 2 * v[1:-1] + v[:-2]) / (d / H) ** 2  # d2v/d(y/H)^2
    g_z = G * math.cos(rad(theta))
    big_theta = math.tan(rad(theta)) - (1 - lam) * math.tan(rad(phi))
    rhs = -(rho * H**2 / (vf * mu)) * g_z * big_theta  # corrected sign of (48)
    resid = eta2 - 3 * v[1:-1] - rhs
    assert np.max(np.abs(resid)) < 1e-4 * abs(rhs)
    # the sign printed in (48) is violated by a wide margin
    assert np.max(np.abs(eta2 - 3 * v[1:-1] + rhs)) > abs(rhs)
    # no-slip at both walls, symmetry about the centre line
    assert abs(v[0]) < 1e-12 * np.max(v) and abs(v[-1]) < 1e-10 * np.max(v)
    assert np.allclose(v, v[::-1], rtol=0, atol=1e-12 * np.max(v))
    assert np.argmax(v) == n // 2


def test_channel_profile_matches_printed_49_and_wide_limit():
    H, Y = 0.7, 1.2
    kw = dict(fluid_viscosity=3.0, slope_angle=15.0, bed_friction_angle=10.0)
    y = np.linspace(0, 2 * Y, 9)
    v = an.channel_velocity_profile(y, H, Y, **kw)
    g_z = G * math.cos(rad(15))
    big_theta = math.tan(rad(15)) - math.tan(rad(10))
    scale = 2000 * g_z * H**2 * big_theta / (3 * 0.4 * 3.0)
    r3 = math.sqrt(3)
    printed = scale * (
        1 - np.cosh(r3 * y / H) + math.tanh(r3 * Y / H) * np.sinh(r3 * y / H)
    )
    assert np.allclose(v, printed, rtol=1e-12, atol=1e-12 * scale)
    # very wide channel: plug speed -> rho g_z H^2 Theta/(3 v_f mu), no overflow
    v_mid = an.channel_velocity_profile(5000.0, H, 5000.0, **kw)
    assert v_mid == pytest.approx(scale, rel=1e-12)


# ---------------------------------------------------------------------------
# (52)-(56) static profiles
# ---------------------------------------------------------------------------


def fd_slope(f, x, dx=1e-4):
    return (f(x + dx) - f(x - dx)) / (2 * dx)


def test_limit_equilibrium_uniform_solves_52():
    theta, phi, lam, H = 28.0, 30.0, 0.1, 3.0
    x = np.linspace(-20, 20, 41)
    big_theta = math.tan(rad(theta)) - (1 - lam) * math.tan(rad(phi))
    assert big_theta > 0
    slope = fd_slope(
        lambda s: an.limit_equilibrium_thickness_uniform(s, H, theta, phi, lam), x
    )
    h = an.limit_equilibrium_thickness_uniform(x, H, theta, phi, lam)
    inside = h > 0.01
    assert np.allclose(slope[inside], big_theta, atol=1e-8)
    assert an.limit_equilibrium_thickness_uniform(0.0, H, theta, phi, lam) == H
    # Theta = 0 (tan theta = (1 - lambda) tan phi): uniform thickness
    theta0 = math.degrees(math.atan(0.9 * math.tan(rad(phi))))
    assert np.allclose(
        an.limit_equilibrium_thickness_uniform(x, H, theta0, phi, 0.1), H
    )


def test_limit_equilibrium_nonuniform_solves_52():
    theta, phi, H = 20.0, 30.0, 2.0

    def lam(x):
        return 0.5 + 0.3 * np.sin(x / 4.0)

    def lam_int(x):  # int_0^x lam
        return 0.5 * x + 1.2 * (1 - np.cos(x / 4.0))

    def h(x):
        return an.limit_equilibrium_thickness(x, H, theta, phi, lam_int(x))

    x = np.linspace(-5, 10, 61)
    rhs = math.tan(rad(theta)) - math.tan(rad(phi)) * (1 - lam(x))  # (52)
    assert np.allclose(fd_slope(h, x), rhs, atol=1e-8)
    assert h(0.0) == pytest.approx(H)
    # uniform lambda reduces to (53)
    xs = np.linspace(-10, 10, 21)
    assert np.allclose(
        an.limit_equilibrium_thickness(xs, H, theta, phi, 0.6 * xs),
        an.limit_equilibrium_thickness_uniform(xs, H, theta, phi, 0.6),
    )


@pytest.mark.parametrize("theta", [0.0, 10.0])  # Figure 8: flat and gentle beds
def test_deposit_profile_solves_55(theta):
    H, phi, x0 = 1.0, 40.0, 1.0
    x = np.linspace(-8.0, x0 - 1e-3, 300)

    def h(s):
        return an.deposit_profile(s, H, theta, phi, x0)

    tt, tp = math.tan(rad(theta)), math.tan(rad(phi))
    resid = fd_slope(h, x) - (tt - tp * (1 - h(x) / H))  # (55)
    assert np.max(np.abs(resid)) < 1e-7
    # the same as (52) with lambda = h/H
    lam = h(x) / H
    assert np.allclose(fd_slope(h, x), tt - tp * (1 - lam), atol=1e-7)
    # zero at and beyond the margin, positive behind it
    assert h(x0) == 0.0 and np.all(h(np.array([x0 + 0.1, x0 + 5])) == 0)
    assert np.all(h(x) > 0)
    # surface slope tan(theta) - dh/dx: tan(phi_bed) at the margin ...
    margin_slope = tt - (h(x0 - 1e-6) - h(x0 - 2e-6)) / 1e-6
    assert margin_slope == pytest.approx(tp, rel=1e-5)
    # ... flattening to tan(theta) far behind, where h -> H (1 - tt/tp)
    far = -40.0
    assert tt - fd_slope(h, far) == pytest.approx(tt, abs=1e-9)
    assert h(far) == pytest.approx(H * (1 - tt / tp), rel=1e-9)


def test_deposit_profile_rejects_steep_slope():
    with pytest.raises(ValueError, match="slope_angle"):
        an.deposit_profile(0.0, 1.0, 40.0, 40.0, 1.0)


# ---------------------------------------------------------------------------
# (63) basal pore pressure
# ---------------------------------------------------------------------------

H_PP, D_PP = 1.0, 1e-4


def t_at(a, h=H_PP, D=D_PP):
    """Time at which h / sqrt(4 D t) = a."""
    return h**2 / (4 * D * np.asarray(a, dtype=float) ** 2)


def test_pore_pressure_initial_and_limits():
    kappa = 0.7
    for h in (0.01, 1.0, 100.0):
        assert an.basal_pore_pressure_ratio(h, 0.0, D_PP, kappa) == kappa
        assert an.basal_pore_pressure_ratio(h, 1e-12, D_PP, kappa) == pytest.approx(
            kappa, abs=1e-15
        )
        assert an.basal_pore_pressure_ratio(h, 1e6, 0.0, kappa) == kappa
    assert an.basal_pore_pressure_ratio(1.0, 1e12, D_PP, kappa) == 0.0
    assert an.basal_pore_pressure_ratio(0.0, 1.0, D_PP, kappa) == 0.0
    # monotone decay in time, bounded by [0, kappa]
    lam = an.basal_pore_pressure_ratio(1.0, np.logspace(0, 8, 200), D_PP, kappa)
    assert np.all(np.diff(lam) <= 0) and lam.min() >= 0 and lam.max() <= kappa


@pytest.mark.parametrize("a", [2.0, 1.0, 0.5, 0.25])
def test_pore_pressure_series_matches_finite_differences(a):
    kappa = 0.9
    series = an.basal_pore_pressure_ratio(H_PP, t_at(a), D_PP, kappa)
    fd = an.basal_pore_pressure_ratio_fd(H_PP, t_at(a), D_PP, kappa)
    assert abs(series - fd) < 0.005 * kappa


def test_pore_pressure_fd_converges_under_refinement():
    a = np.array([2.0, 1.0, 0.5])
    series = an.basal_pore_pressure_ratio(H_PP, t_at(a), D_PP)
    err = [
        np.abs(an.basal_pore_pressure_ratio_fd(H_PP, t_at(a), D_PP, nz=nz) - series)
        for nz in (50, 100, 200)
    ]
    assert np.all(err[1] < err[0]) and np.all(err[2] < err[1])
    assert np.max(err[2]) < 1e-4


def test_pore_pressure_hand_values():
    # a = 2: 1 - 2 (erfc 2 - erfc 6 + ...) = 1 - 2 * 0.00467773 = 0.99064454
    assert an.basal_pore_pressure_ratio(H_PP, t_at(2.0), D_PP) == pytest.approx(
        1 - 2 * math.erfc(2.0), abs=1e-15
    )
    assert 1 - 2 * math.erfc(2.0) == pytest.approx(0.99064454, abs=1e-8)
    # a = 0.25: Dt/h^2 = 4, eigenfunction series first term
    # (4/pi) exp(-pi^2) = 1.27324 * 5.17161e-5 = 6.58475e-5 (next term -1e-39)
    # (with e^{-pi^2 s/4}, s = 4 -> e^{-pi^2})
    lam = an.basal_pore_pressure_ratio(H_PP, t_at(0.25), D_PP)
    assert lam == pytest.approx(4 / math.pi * math.exp(-(math.pi**2)), rel=1e-12)


def test_pore_pressure_fixed_terms_agree_with_adaptive_sum():
    a = np.linspace(0.05, 4.0, 80)
    adaptive = an.basal_pore_pressure_ratio(H_PP, t_at(a), D_PP)
    fixed = an.basal_pore_pressure_ratio(H_PP, t_at(a), D_PP, terms=1000)
    assert np.max(np.abs(adaptive - fixed)) < 1e-12
    # across the internal switch between the two equivalent series at a = 0.5
    aa = np.array([0.5 * (1 - 1e-9), 0.5, 0.5 * (1 + 1e-9)])
    lam = an.basal_pore_pressure_ratio(H_PP, t_at(aa), D_PP)
    assert np.ptp(lam) < 1e-8  # slope d lambda/da ~ 1.8 there


def test_pore_pressure_first_term_accuracy():
    kappa = 0.8
    a = np.linspace(1.0, 6.0, 101)
    series = an.basal_pore_pressure_ratio(H_PP, t_at(a), D_PP, kappa)
    first = an.basal_pore_pressure_ratio(
        H_PP, t_at(a), D_PP, kappa, method="first_term"
    )
    err = np.abs(first - series)
    assert np.max(err) < 1e-4 * kappa
    # largest at a = 1: 2 erfc(3) = 4.4e-5 (DESIGN: "about 4e-5")
    assert err[0] / kappa == pytest.approx(2 * math.erfc(3.0), rel=0.01)
    # below a = 0.5 the approximation is lambda = 0
    low = an.basal_pore_pressure_ratio(
        H_PP, t_at([0.49, 0.3, 0.1]), D_PP, kappa, method="first_term"
    )
    assert np.all(low == 0.0)
    # error just above a = 0.5: 2 (erfc 1.5 - erfc 2.5 + ...) ~ 0.067 kappa
    a5 = 0.5 * (1 + 1e-9)
    e5 = an.basal_pore_pressure_ratio(
        H_PP, t_at(a5), D_PP, kappa
    ) - an.basal_pore_pressure_ratio(H_PP, t_at(a5), D_PP, kappa, method="first_term")
    assert e5 / kappa == pytest.approx(0.0669, abs=5e-4)


def test_linear_initial_profile_of_62_differs_from_63():
    # DESIGN section 1: at h/sqrt(4Dt) = 2, (62)'s linear profile gives about
    # 0.72 kappa at the bed while (63) gives 0.99 kappa. Short-time check of
    # the linear value: the bed is then a half-space with an even initial
    # profile kappa (1 - |z|/h); its mean over a Gaussian of variance 2Dt is
    # kappa (1 - 2 sqrt(Dt/pi)/h) = kappa (1 - 2 sqrt(1/(16 pi))) = 0.71791 kappa.
    kappa = 1.0
    lin = an.basal_pore_pressure_ratio_fd(
        H_PP, t_at(2.0), D_PP, kappa, initial_profile="linear"
    )
    assert lin == pytest.approx(0.72, abs=0.005)
    assert lin == pytest.approx(1 - 2 * math.sqrt(1 / (16 * math.pi)), abs=1e-4)
    uni = an.basal_pore_pressure_ratio(H_PP, t_at(2.0), D_PP, kappa)
    assert uni == pytest.approx(0.99, abs=0.005)
    # and the FD solver reproduces (63) for the uniform profile
    assert an.basal_pore_pressure_ratio_fd(H_PP, t_at(2.0), D_PP) == pytest.approx(
        uni, abs=1e-5
    )


def test_fd_times_shape_and_zero_time():
    times = np.array([[0.0, 100.0], [1000.0, 50.0]])
    lam = an.basal_pore_pressure_ratio_fd(0.5, times, 1e-4, 0.6, nz=100)
    assert lam.shape == (2, 2) and lam[0, 0] == 0.6
    assert lam[1, 1] > lam[0, 1] > lam[1, 0]  # t = 50 s, 100 s, 1000 s
    with pytest.raises(ValueError, match="initial_profile"):
        an.basal_pore_pressure_ratio_fd(1.0, 1.0, 1e-4, initial_profile="cubic")


# ---------------------------------------------------------------------------
# Dam breaks
# ---------------------------------------------------------------------------


def test_mangeney_reduces_to_ritter():
    x = np.linspace(-30, 40, 701)
    for t in (0.0, 0.5, 3.0):
        hm, um = an.mangeney_dam_break(x, t, 2.0, 0.0, 0.0)
        hr, ur = an.ritter_dam_break(x, t, 2.0)
        assert np.allclose(hm, hr, rtol=1e-14, atol=0)
        assert np.allclose(um, ur, rtol=1e-14, atol=1e-14)


def test_ritter_hand_values():
    # h0 = 1, t = 2: c0 = sqrt(9.80665) = 3.131557
    # at x = 0: h = 4 c0^2 / (9 g) = 4/9, u = 2 c0 / 3 = 2.087705
    h, u = an.ritter_dam_break(0.0, 2.0, 1.0)
    assert h == pytest.approx(4.0 / 9.0) and u == pytest.approx(2.087705, abs=1e-6)
    # front 2 c0 t = 12.526 m, rear -c0 t = -6.263 m
    h, u = an.ritter_dam_break(np.array([-6.3, 12.53, -6.2]), 2.0, 1.0)
    assert h[0] == 1.0 and u[0] == 0.0 and h[1] == 0.0 and 0 < h[2] < 1


@pytest.mark.parametrize(
    "theta,delta,h0,t", [(10.0, 5.0, 4.0, 15.0), (30.0, 20.0, 20.0, 10.0)]
)
def test_mangeney_mass_conservation(theta, delta, h0, t):
    # In the frame moving with the reservoir (xi = x - m t^2/2) the mass is
    # conserved: int (h - h0 1[xi < 0]) dxi = 0. The reservoir part is exact
    # (h = h0 up to xi_A = -c0 t), so the fan must hold the lost volume
    # h0 (0 - xi_A) = h0 c0 t. Integrate the fan by Simpson's rule, and the
    # whole excess by the trapezoid rule on a fine grid (step errors O(dx)).
    xa, xb = an.mangeney_front_positions(t, h0, theta, delta)
    m = G * (math.sin(rad(theta)) - math.cos(rad(theta)) * math.tan(rad(delta)))
    shift = 0.5 * m * t**2
    c0 = math.sqrt(G * math.cos(rad(theta)) * h0)
    assert xa - shift == pytest.approx(-c0 * t)
    n = 2000
    x = np.linspace(xa, xb, 2 * n + 1)
    h, _ = an.mangeney_dam_break(x, t, h0, theta, delta)
    dx = x[1] - x[0]
    fan = dx / 3 * (h[0] + h[-1] + 4 * h[1:-1:2].sum() + 2 * h[2:-1:2].sum())
    assert fan == pytest.approx(h0 * c0 * t, rel=1e-9)
    xi = np.linspace(xa - shift - 5, xb - shift + 5, 200001)
    hh, _ = an.mangeney_dam_break(xi + shift, t, h0, theta, delta)
    excess = hh - h0 * (xi < 0)
    integral = np.sum(0.5 * (excess[1:] + excess[:-1]) * np.diff(xi))
    assert abs(integral) < 2 * h0 * (xi[1] - xi[0])


@pytest.mark.parametrize("theta,delta", [(30.0, 20.0), (12.0, 12.0), (0.0, 0.0)])
def test_mangeney_satisfies_shallow_water_pde(theta, delta):
    # h_t + (h u)_x = 0 and (h u)_t + (h u^2 + g cos(theta) h^2/2)_x = m h
    h0, t = 10.0, 4.0
    g_z = G * math.cos(rad(theta))
    m = G * (math.sin(rad(theta)) - math.cos(rad(theta)) * math.tan(rad(delta)))
    xa, xb = an.mangeney_front_positions(t, h0, theta, delta)
    x = np.linspace(xa, xb, 50)[2:-2]  # interior of the fan
    e = 1e-4

    def f(xx, tt):
        return an.mangeney_dam_break(xx, tt, h0, theta, delta)

    h, u = f(x, t)
    ht = (f(x, t + e)[0] - f(x, t - e)[0]) / (2 * e)
    qt = (np.prod(f(x, t + e), axis=0) - np.prod(f(x, t - e), axis=0)) / (2 * e)
    hp, up = f(x + e, t)
    hm, um = f(x - e, t)
    qx = (hp * up - hm * um) / (2 * e)
    fx = (hp * up**2 + 0.5 * g_z * hp**2 - hm * um**2 - 0.5 * g_z * hm**2) / (2 * e)
    scale = h0 * math.sqrt(g_z * h0) / abs(xb - xa)
    assert np.max(np.abs(ht + qx)) < 1e-6 * scale
    assert np.max(np.abs(qt + fx - m * h)) < 1e-6 * scale * math.sqrt(g_z * h0)
    # continuity with the reservoir and the dry bed
    hA, uA = f(xa + 1e-9, t)
    assert hA == pytest.approx(h0, rel=1e-7) and uA == pytest.approx(m * t, abs=1e-6)
    assert f(xb - 1e-9, t)[0] == pytest.approx(0.0, abs=1e-12)
    hr, ur = f(np.array([xa - 1.0, xb + 1.0]), t)
    assert hr[0] == h0 and ur[0] == pytest.approx(m * t) and hr[1] == ur[1] == 0


def test_mangeney_hand_value_and_validation():
    # theta 30, delta 20, h0 10, t 2, x 0:
    # c0 = sqrt(9.80665 * 0.8660254 * 10) = sqrt(84.92808) = 9.215643
    # m = 9.80665 (0.5 - 0.8660254 * 0.3639702) = 9.80665 * 0.1847918 = 1.812196
    # h = (2 c0 + m t/2)^2 / (9 g cos30) = 20.243482^2 / 76.435272 = 5.361380
    # u = (2/3)(c0 + m t) = (2/3)(9.215643 + 3.624391) = 8.560023
    h, u = an.mangeney_dam_break(0.0, 2.0, 10.0, 30.0, 20.0)
    assert h == pytest.approx(5.361380, abs=2e-6)
    assert u == pytest.approx(8.560023, abs=2e-6)
    h, u = an.mangeney_dam_break(np.array([-1.0, 1.0]), 0.0, 10.0, 30.0, 20.0)
    assert list(h) == [10.0, 0.0] and list(u) == [0.0, 0.0]
    with pytest.raises(ValueError, match="bed_friction_angle"):
        an.mangeney_dam_break(0.0, 1.0, 1.0, 10.0, 20.0)


# ---------------------------------------------------------------------------
# Savage & Hutter parabolic cap
# ---------------------------------------------------------------------------

CAP = dict(
    initial_half_length=10.0,
    initial_thickness=1.5,
    slope_angle=35.0,
    bed_friction_angle=20.0,
    k_earth=0.8,
)


def test_cap_half_length_solves_ode():
    # L'' = 2 K g_z H0 L0 / L^2, L(0) = L0, L'(0) = 0
    K, H0, L0 = CAP["k_earth"], CAP["initial_thickness"], CAP["initial_half_length"]
    g_z = G * math.cos(rad(CAP["slope_angle"]))
    dt = 1e-3
    t = np.linspace(0.05, 30.0, 300)
    L = an.savage_hutter_cap_half_length(t, **CAP)
    Lp = an.savage_hutter_cap_half_length(t + dt, **CAP)
    Lm = an.savage_hutter_cap_half_length(t - dt, **CAP)
    acc = (Lp - 2 * L + Lm) / dt**2
    expected = 2 * K * g_z * H0 * L0 / L**2
    assert np.allclose(acc, expected, rtol=1e-4)
    assert an.savage_hutter_cap_half_length(0.0, **CAP) == L0
    # L'(0) = 0: L(dt) - L0 = L''(0) dt^2/2
    L_small = an.savage_hutter_cap_half_length(dt, **CAP)
    assert L_small - L0 == pytest.approx(0.5 * 2 * K * g_z * H0 / L0 * dt**2, rel=1e-3)


def test_cap_half_length_inverts_t_of_L():
    K, H0, L0 = 1.3, 2.0, 7.0
    kw = dict(
        initial_half_length=L0,
        initial_thickness=H0,
        slope_angle=0.0,
        bed_friction_angle=0.0,
        k_earth=K,
    )
    L = np.array([7.0, 7.001, 8.0, 14.0, 70.0, 7e4])
    t = (np.sqrt(L * (L - L0)) + L0 * np.arccosh(np.sqrt(L / L0))) / math.sqrt(
        4 * K * G * H0
    )
    assert np.allclose(an.savage_hutter_cap_half_length(t, **kw), L, rtol=1e-12)


def test_cap_profile_conserves_volume_and_solves_equations():
    # mass: h_t + (h u)_x = 0, momentum: u_t + u u_x = m - K g_z h_x, with
    # u = m t + (x - x_c) L'/L inside the cap.
    K = CAP["k_earth"]
    g_z = G * math.cos(rad(CAP["slope_angle"]))
    m = G * (math.sin(rad(35.0)) - math.cos(rad(35.0)) * math.tan(rad(20.0)))
    t, e = 6.0, 1e-4

    def L(tt):
        return an.savage_hutter_cap_half_length(tt, **CAP)

    def xc(tt):
        return an.savage_hutter_cap_centroid(tt, **CAP)

    def u(xx, tt):
        Ldot = (L(tt + e) - L(tt - e)) / (2 * e)
        return m * tt + (xx - xc(tt)) * Ldot / L(tt)

    def h(xx, tt):
        return an.savage_hutter_cap_profile(xx, tt, **CAP)

    assert xc(t) == pytest.approx(0.5 * m * t**2)
    x = xc(t) + np.linspace(-0.9, 0.9, 37) * L(t)
    ht = (h(x, t + e) - h(x, t - e)) / (2 * e)
    qx = (h(x + e, t) * u(x + e, t) - h(x - e, t) * u(x - e, t)) / (2 * e)
    H = CAP["initial_thickness"] * 10.0 / L(t)
    assert np.max(np.abs(ht + qx)) < 1e-5 * H
    ut = (u(x, t + e) - u(x, t - e)) / (2 * e)
    ux = (u(x + e, t) - u(x - e, t)) / (2 * e)
    hx = (h(x + e, t) - h(x - e, t)) / (2 * e)
    assert np.allclose(ut + u(x, t) * ux, m - K * g_z * hx, atol=1e-4)
    # volume (4/3) H L conserved: trapezoid integral of the profile
    for tt in (0.0, 3.0, 9.0):
        xs = xc(tt) + np.linspace(-1, 1, 20001) * L(tt)
        hs = h(xs, tt)
        vol = np.sum(0.5 * (hs[1:] + hs[:-1]) * np.diff(xs))
        assert vol == pytest.approx(4.0 / 3.0 * 1.5 * 10.0, rel=1e-6)


def test_cap_validity_means_rear_never_moves_upslope():
    # valid case: rear speed m t - L'(t) >= 0 for all t; invalid: < 0 early on
    # 2 K H0 / L0 = 2 * 0.8 * 1.5 / 10 = 0.24; tan20 = 0.36397, so the bound
    # tan(zeta) = 0.60397 is zeta = 31.13 deg: 30.5 deg (tan 0.58905) fails,
    # 31.8 deg (tan 0.61994) holds
    for slope, expect in ((35.0, True), (31.8, True), (30.5, False), (21.0, False)):
        kw = dict(CAP, slope_angle=slope)
        valid = an.savage_hutter_cap_validity(
            kw["initial_half_length"],
            kw["initial_thickness"],
            slope,
            kw["bed_friction_angle"],
            kw["k_earth"],
        )
        # tan35 - tan20 = 0.3362 > 2 * 0.8 * 1.5/10 = 0.24; tan21 - tan20 = 0.0199
        assert bool(valid) is expect
        m = G * (math.sin(rad(slope)) - math.cos(rad(slope)) * math.tan(rad(20.0)))
        t = np.linspace(0.01, 20.0, 400)
        e = 1e-5
        Ldot = (
            an.savage_hutter_cap_half_length(t + e, **kw)
            - an.savage_hutter_cap_half_length(t - e, **kw)
        ) / (2 * e)
        rear = m * t - Ldot
        assert bool(np.all(rear >= 0)) is expect


def test_k_act_exceeds_one_near_phi_bed_equal_phi_int():
    """Issue 9: k_act <= 1 fails near phi_bed = phi_int (33/31 deg: 1.256);
    k_pass >= 1 and k_act <= k_pass hold."""
    k_act, k_pass = an.earth_pressure_coefficients(33.0, 31.0)
    assert float(k_act) == pytest.approx(1.256, abs=5e-4)
    assert 1.0 <= k_act <= k_pass
