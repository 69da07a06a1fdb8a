"""Exact solutions used to verify the Coulomb mixture flow model.

The functions here evaluate the analytical solutions of Iverson & Denlinger
(2001), *Flow of variably fluidized granular masses across three-dimensional
terrain, 1. Coulomb mixture theory*, JGR 106(B1), and a few classical
benchmarks for the same depth-averaged equations (Ritter's dam break, the
Mangeney et al. (2000) frictional dam break, the Savage & Hutter (1989)
parabolic cap and Thacker's (1981) oscillation in a paraboloid bowl).
Equation numbers such as "(46)" refer to the paper.

Conventions
-----------
* Angles in the public signatures are in **degrees**.
* ``x`` is the slope-parallel coordinate, positive downslope; thicknesses
  ``h``/``H`` are measured **normal to the bed** (the paper's convention), and
  ``g_z = g cos(theta)`` is the bed-normal part of gravity.
* SI units throughout (m, s, kg, Pa).
* Every function broadcasts its array arguments with numpy and returns a numpy
  scalar or array.

Errata of the paper text handled here (see also ``docs/``):

* (48): the right-hand side should read ``-(rho H^2 / (v_f mu)) g_z Theta``;
  (49) satisfies that sign, and :func:`channel_velocity_profile` implements
  (49).
* (54) is printed with an indefinite integral; :func:`limit_equilibrium_thickness`
  fixes the integration constant by ``h(0) = H`` so that it reduces to (53).
* (63) is the Carslaw & Jaeger bed value for a **uniform** initial excess
  pore pressure, not for the linear profile written in (62); see
  :func:`basal_pore_pressure_ratio` and :func:`basal_pore_pressure_ratio_fd`.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "arrest_time",
    "basal_pore_pressure_ratio",
    "basal_pore_pressure_ratio_fd",
    "channel_velocity_profile",
    "deposit_profile",
    "earth_pressure_coefficients",
    "limit_equilibrium_thickness",
    "limit_equilibrium_thickness_uniform",
    "mangeney_dam_break",
    "mangeney_front_positions",
    "ritter_dam_break",
    "savage_hutter_cap_centroid",
    "savage_hutter_cap_half_length",
    "savage_hutter_cap_profile",
    "savage_hutter_cap_validity",
    "thacker_planar_bowl",
    "theta_parameter",
    "translational_velocity",
    "voellmy_slab_velocity",
    "window_l1",
]

G = 9.80665
"""Standard gravity, m/s2 (the default ``g`` of every function)."""

_erfc = np.frompyfunc(math.erfc, 1, 1)


def _erfc_array(x):
    """Complementary error function of a float array (``math.erfc``)."""
    x = np.asarray(x, dtype=float)
    return np.asarray(_erfc(x), dtype=float)


def _out(a):
    """Return a 0-d array as a numpy scalar, anything else unchanged."""
    a = np.asarray(a)
    return a[()] if a.ndim == 0 else a


def _check(name, value, lo=-np.inf, hi=np.inf, lo_open=False, hi_open=False):
    """Check that every value is finite and in the interval; return an array.

    Raises
    ------
    ValueError
        Naming ``name`` and the allowed interval.
    """
    a = np.asarray(value, dtype=float)
    left = "(" if lo_open else "["
    right = ")" if hi_open else "]"
    interval = f"{left}{lo:g}, {hi:g}{right}"
    bad = ~np.isfinite(a)
    bad = bad | ((a <= lo) if lo_open else (a < lo))
    bad = bad | ((a >= hi) if hi_open else (a > hi))
    if np.any(bad):
        raise ValueError(
            f"{name} must lie in {interval}; got {value!r}"
            if a.ndim == 0
            else f"{name} must lie in {interval}; got values outside it "
            f"(e.g. {a[bad].flat[0]!r})"
        )
    return a


def _angle(name, value, lo=0.0):
    """Validate an angle in degrees in [lo, 90) and return it in radians."""
    return np.radians(_check(name, value, lo, 90.0, lo_open=lo < 0, hi_open=True))


# ---------------------------------------------------------------------------
# Earth pressure and the driving parameter Theta
# ---------------------------------------------------------------------------


def earth_pressure_coefficients(internal_friction_angle, bed_friction_angle):
    """Active and passive lateral stress coefficients, (24) and (25).

    ``k_act/pass = 2 [1 -/+ sqrt(1 - cos^2(phi_int) (1 + tan^2(phi_bed)))]
    / cos^2(phi_int) - 1``  (24), with "-" for the active (diverging) and "+"
    for the passive (converging) coefficient. Where ``phi_bed >= phi_int`` the
    bed is frictionally locked and both equal
    ``(1 + sin^2 phi_int) / (1 - sin^2 phi_int)``  (25), which is also the
    common value of (24) at ``phi_bed = phi_int``.

    Parameters
    ----------
    internal_friction_angle : float or array_like
        phi_int, degrees, in [0, 90).
    bed_friction_angle : float or array_like
        phi_bed, degrees, in [0, 90).

    Returns
    -------
    k_act, k_pass : numpy scalar or ndarray
        Dimensionless coefficients; ``k_act <= k_pass`` and ``k_pass >= 1``.
        ``k_act <= 1`` holds only where ``phi_bed`` is well below ``phi_int``:
        near ``phi_bed = phi_int`` both approach (25), which exceeds 1 (for
        example ``phi_int = 33``, ``phi_bed = 31`` deg gives ``k_act = 1.256``;
        ``docs/decisions/k-act-above-one.md``).

    Raises
    ------
    ValueError
        If an angle lies outside [0, 90) degrees.

    Examples
    --------
    With a frictionless bed (24) is Rankine's ``(1 -/+ sin phi)/(1 +/- sin phi)``:

    >>> k_act, k_pass = earth_pressure_coefficients(30.0, 0.0)
    >>> round(float(k_act), 4), round(float(k_pass), 4)
    (0.3333, 3.0)
    >>> k_act, k_pass = earth_pressure_coefficients(30.0, 35.0)  # locked, (25)
    >>> round(float(k_act), 4), round(float(k_pass), 4)
    (1.6667, 1.6667)
    """
    phi_int = _angle("internal_friction_angle", internal_friction_angle)
    phi_bed = _angle("bed_friction_angle", bed_friction_angle)
    phi_int, phi_bed = np.broadcast_arrays(phi_int, phi_bed)
    c2 = np.cos(phi_int) ** 2
    # 1 - cos^2(phi_int) (1 + tan^2(phi_bed)) = 1 - cos^2(phi_int)/cos^2(phi_bed)
    disc = 1.0 - c2 * (1.0 + np.tan(phi_bed) ** 2)
    root = np.sqrt(np.where(phi_bed >= phi_int, 0.0, np.maximum(disc, 0.0)))
    k_act = 2.0 * (1.0 - root) / c2 - 1.0
    k_pass = 2.0 * (1.0 + root) / c2 - 1.0
    s2 = np.sin(phi_int) ** 2
    k_locked = (1.0 + s2) / (1.0 - s2)
    locked = phi_bed >= phi_int
    k_act = np.where(locked, k_locked, k_act)
    k_pass = np.where(locked, k_locked, k_pass)
    return _out(k_act), _out(k_pass)


def theta_parameter(slope_angle, bed_friction_angle, pore_pressure_ratio=0.0):
    """Normalised driving force minus basal Coulomb resistance, (45).

    ``Theta = tan(theta) - (1 - lambda) tan(phi_bed)``.

    Parameters
    ----------
    slope_angle : float or array_like
        theta, degrees, in (-90, 90) (negative: adverse slope).
    bed_friction_angle : float or array_like
        phi_bed, degrees, in [0, 90).
    pore_pressure_ratio : float or array_like, optional
        lambda = p_bed / (rho g_z h), in [0, 1] (28).

    Returns
    -------
    numpy scalar or ndarray
        Theta, dimensionless. ``Theta > 0`` accelerates a slab, ``Theta < 0``
        decelerates it.

    Examples
    --------
    >>> round(float(theta_parameter(30.0, 30.0)), 4)
    0.0
    >>> round(float(theta_parameter(20.0, 30.0, 0.5)), 4)  # 0.36397 - 0.28868
    0.0753
    """
    theta = _angle("slope_angle", slope_angle, lo=-90.0)
    phi = _angle("bed_friction_angle", bed_friction_angle)
    lam = _check("pore_pressure_ratio", pore_pressure_ratio, 0.0, 1.0)
    return _out(np.tan(theta) - (1.0 - lam) * np.tan(phi))


# ---------------------------------------------------------------------------
# (46): unsteady translational motion of a uniform slab
# ---------------------------------------------------------------------------


def _slab_setup(
    thickness,
    slope_angle,
    bed_friction_angle,
    pore_pressure_ratio,
    fluid_viscosity,
    fluid_volume_fraction,
    mixture_density,
    g,
):
    """Return (g_z * Theta, 1/tau) for (44)-(46)."""
    h = _check("thickness", thickness, 0.0, np.inf, lo_open=True)
    mu = _check("fluid_viscosity", fluid_viscosity, 0.0, np.inf)
    vf = _check("fluid_volume_fraction", fluid_volume_fraction, 0.0, 1.0)
    rho = _check("mixture_density", mixture_density, 0.0, np.inf, lo_open=True)
    g = _check("g", g, 0.0, np.inf, lo_open=True)
    big_theta = theta_parameter(slope_angle, bed_friction_angle, pore_pressure_ratio)
    g_z = g * np.cos(np.radians(np.asarray(slope_angle, dtype=float)))
    rate = 3.0 * vf * mu / (rho * h**2)  # 1/tau, tau = rho H^2 / (3 v_f mu)
    return g_z * big_theta, rate


def translational_velocity(
    t,
    thickness,
    slope_angle,
    bed_friction_angle,
    pore_pressure_ratio=0.0,
    fluid_viscosity=0.0,
    fluid_volume_fraction=0.4,
    mixture_density=2000.0,
    initial_velocity=0.0,
    g=G,
):
    """Slope-parallel speed of a uniform translating slab, (46).

    ``v(t) = g_z Theta tau (1 - exp(-t/tau)) + v0 exp(-t/tau)`` with
    ``tau = rho H^2 / (3 v_f mu)``, the solution of
    ``dv/dt + v/tau = g_z Theta``  (44), ``g_z = g cos(theta)`` and Theta from
    (45). For ``v_f mu = 0`` (tau infinite) it is the inviscid limit
    ``v0 + g_z Theta t``.

    When Theta < 0 the slab decelerates and stops at :func:`arrest_time`;
    Coulomb friction cannot push it backwards, so the speed is
    ``max(0, v(t))``: zero at and after arrest.

    Parameters
    ----------
    t : float or array_like
        Time since the speed was ``initial_velocity``, s, >= 0.
    thickness : float or array_like
        H, bed-normal slab thickness, m, > 0.
    slope_angle : float or array_like
        theta, degrees, in (-90, 90).
    bed_friction_angle : float or array_like
        phi_bed, degrees, in [0, 90).
    pore_pressure_ratio : float or array_like, optional
        lambda, in [0, 1], held constant.
    fluid_viscosity : float or array_like, optional
        mu, Pa s, >= 0 (0: inviscid).
    fluid_volume_fraction : float or array_like, optional
        v_f, in [0, 1].
    mixture_density : float or array_like, optional
        rho, kg/m3, > 0.
    initial_velocity : float or array_like, optional
        v0, m/s, >= 0 (downslope).
    g : float, optional
        Gravitational acceleration, m/s2.

    Returns
    -------
    numpy scalar or ndarray
        Downslope speed, m/s, >= 0.

    Examples
    --------
    Inviscid slab on 35 deg with phi_bed = 30 deg, 2 s after release:
    ``9.80665 cos35 (tan35 - tan30) 2 = 8.0330 * 0.12286 * 2``.

    >>> round(float(translational_velocity(2.0, 1.0, 35.0, 30.0)), 4)
    1.9739
    >>> round(float(translational_velocity(1e9, 1.0, 35.0, 30.0,
    ...                                    fluid_viscosity=0.1)), 1)  # v_inf
    16448.8
    """
    t = _check("t", t, 0.0, np.inf)
    v0 = _check("initial_velocity", initial_velocity, 0.0, np.inf)
    accel, rate = _slab_setup(
        thickness,
        slope_angle,
        bed_friction_angle,
        pore_pressure_ratio,
        fluid_viscosity,
        fluid_volume_fraction,
        mixture_density,
        g,
    )
    rate, t = np.broadcast_arrays(rate, t)
    viscous = rate > 0.0
    safe = np.where(viscous, rate, 1.0)
    # tau (1 - exp(-t/tau)), -> t as tau -> infinity
    ramp = np.where(viscous, -np.expm1(-safe * t) / safe, t)
    decay = np.where(viscous, np.exp(-safe * t), 1.0)
    v = accel * ramp + v0 * decay
    return _out(np.maximum(v, 0.0))


def arrest_time(
    initial_velocity,
    thickness,
    slope_angle,
    bed_friction_angle,
    pore_pressure_ratio=0.0,
    fluid_viscosity=0.0,
    fluid_volume_fraction=0.4,
    mixture_density=2000.0,
    g=G,
):
    """Time at which the speed of (46) reaches zero.

    Setting (46) to zero, ``v_inf (1 - e^{-t/tau}) + v0 e^{-t/tau} = 0`` with
    ``v_inf = g_z Theta tau < 0`` gives ``t* = tau ln(1 - v0 / v_inf)``,
    computed as ``log1p(v0 / (tau g_z |Theta|)) tau``; its inviscid limit
    (tau -> infinity) is ``t* = v0 / (g_z |Theta|)``.

    Parameters
    ----------
    initial_velocity : float or array_like
        v0, m/s, >= 0.
    thickness, slope_angle, bed_friction_angle, pore_pressure_ratio, \
fluid_viscosity, fluid_volume_fraction, mixture_density, g
        As in :func:`translational_velocity`.

    Returns
    -------
    numpy scalar or ndarray
        t*, s. ``inf`` where ``Theta >= 0`` (the speed never decreases to
        zero), ``0`` where ``v0 = 0`` and ``Theta < 0``.

    Examples
    --------
    ``10 / (9.80665 cos20 (tan30 - tan20)) = 10 / (9.21523 * 0.21338)``:

    >>> round(float(arrest_time(10.0, 1.0, 20.0, 30.0)), 4)
    5.0856
    >>> float(arrest_time(10.0, 1.0, 35.0, 30.0))
    inf
    """
    v0 = _check("initial_velocity", initial_velocity, 0.0, np.inf)
    accel, rate = _slab_setup(
        thickness,
        slope_angle,
        bed_friction_angle,
        pore_pressure_ratio,
        fluid_viscosity,
        fluid_volume_fraction,
        mixture_density,
        g,
    )
    accel, rate, v0 = np.broadcast_arrays(accel, rate, v0)
    stops = accel < 0.0
    decel = np.where(stops, -accel, 1.0)  # g_z |Theta|
    inviscid = v0 / decel
    viscous = rate > 0.0
    safe = np.where(viscous, rate, 1.0)
    t_star = np.where(viscous, np.log1p(v0 * safe / decel) / safe, inviscid)
    return _out(np.where(stops, t_star, np.inf))


def voellmy_slab_velocity(
    t,
    thickness,
    slope_angle,
    bed_friction_angle,
    turbulence_coefficient,
    pore_pressure_ratio=0.0,
    g=G,
):
    """Slope-parallel speed of a uniform slab released from rest under Coulomb
    friction plus Voellmy's turbulent resistance ``rho g v^2 / xi``.

    Not a solution of the paper: (44) with the drag ``v / tau`` replaced by the
    turbulent term, ``dv/dt = g_z Theta - g v^2 / (xi H)``, whose solution from
    rest is ``v(t) = v_inf tanh(t / T)`` with ``v_inf = sqrt(xi H g_z Theta)``
    and ``T = v_inf / (g_z Theta)``. A slab with ``Theta <= 0`` stays at rest.

    Parameters
    ----------
    t : float or array_like
        Time since release, s, >= 0.
    thickness : float or array_like
        H, bed-normal slab thickness, m, > 0.
    slope_angle, bed_friction_angle, pore_pressure_ratio, g
        As in :func:`translational_velocity`.
    turbulence_coefficient : float or array_like
        xi, m/s2, > 0.

    Returns
    -------
    numpy scalar or ndarray
        Downslope speed, m/s, >= 0.

    Examples
    --------
    On 35 deg with phi_bed = 20 deg, H = 1 m and xi = 500 m/s2 the terminal
    speed is ``sqrt(500 * 9.80665 cos35 (tan35 - tan20)) = 11.735`` m/s:

    >>> round(float(voellmy_slab_velocity(1e3, 1.0, 35.0, 20.0, 500.0)), 3)
    11.735
    >>> float(voellmy_slab_velocity(5.0, 1.0, 20.0, 30.0, 500.0))
    0.0
    """
    t = _check("t", t, 0.0, np.inf)
    h = _check("thickness", thickness, 0.0, np.inf, lo_open=True)
    xi = _check(
        "turbulence_coefficient", turbulence_coefficient, 0.0, np.inf, lo_open=True
    )
    g = _check("g", g, 0.0, np.inf, lo_open=True)
    big_theta = theta_parameter(slope_angle, bed_friction_angle, pore_pressure_ratio)
    g_z = g * np.cos(np.radians(np.asarray(slope_angle, dtype=float)))
    drive = g_z * np.maximum(big_theta, 0.0)
    resistance = g / (xi * h)  # the turbulent deceleration is this times v^2
    return _out(np.sqrt(drive / resistance) * np.tanh(t * np.sqrt(drive * resistance)))


# ---------------------------------------------------------------------------
# (49): steady flow in a rectangular channel
# ---------------------------------------------------------------------------


def channel_velocity_profile(
    y,
    thickness,
    half_width,
    slope_angle,
    bed_friction_angle,
    pore_pressure_ratio=0.0,
    fluid_viscosity=0.1,
    fluid_volume_fraction=0.4,
    mixture_density=2000.0,
    g=G,
):
    """Cross-stream velocity of steady uniform flow in a rectangular channel, (49).

    ``v_x = (rho g_z H^2 Theta / (3 v_f mu)) [1 - cosh(sqrt3 y/H)
    + tanh(sqrt3 Y/H) sinh(sqrt3 y/H)]``, evaluated in the equivalent,
    overflow-free form ``1 - cosh(sqrt3 (y - Y)/H) / cosh(sqrt3 Y/H)``.
    It solves ``d^2 v/d(y/H)^2 - 3 v = -(rho H^2 / (v_f mu)) g_z Theta``
    (the corrected sign of (48); (47) gives this sign) with ``v = 0`` at both
    walls ``y = 0`` and ``y = 2Y``, symmetric about the centre line ``y = Y``.
    Coulomb slip at the walls is neglected, as in the paper.

    Parameters
    ----------
    y : float or array_like
        Cross-stream distance from one wall, m, in [0, 2Y].
    thickness : float or array_like
        H, bed-normal flow thickness, m, > 0.
    half_width : float or array_like
        Y, half the channel width, m, > 0 (the width-to-depth ratio is 2Y/H).
    slope_angle, bed_friction_angle, pore_pressure_ratio
        As in :func:`theta_parameter`.
    fluid_viscosity : float or array_like, optional
        mu, Pa s, > 0 (default 0.1, the muddy water of Table 1).
    fluid_volume_fraction : float or array_like, optional
        v_f, in (0, 1].
    mixture_density : float or array_like, optional
        rho, kg/m3, > 0.
    g : float, optional
        m/s2.

    Returns
    -------
    numpy scalar or ndarray
        Downslope velocity, m/s (negative where Theta < 0: the steady
        solution then has no physical meaning, since the flow would stop).

    Examples
    --------
    Centre-line speed relative to the wide-channel limit
    ``rho g_z H^2 Theta / (3 v_f mu)`` is ``1 - 1/cosh(sqrt3 Y/H)``:

    >>> v = channel_velocity_profile(1.0, 1.0, 1.0, 10.0, 0.0, fluid_viscosity=1e4)
    >>> v_plug = 2000 * 9.80665 * math.cos(math.radians(10)) * math.tan(
    ...     math.radians(10)) / (3 * 0.4 * 1e4)
    >>> round(float(v / v_plug), 4)  # 1 - 1/cosh(sqrt(3))
    0.6569
    """
    h = _check("thickness", thickness, 0.0, np.inf, lo_open=True)
    Y = _check("half_width", half_width, 0.0, np.inf, lo_open=True)
    y = _check("y", y)
    if np.any((y < 0.0) | (y > 2.0 * Y * (1.0 + 1e-12))):
        raise ValueError("y must lie in [0, 2 * half_width]")
    mu = _check("fluid_viscosity", fluid_viscosity, 0.0, np.inf, lo_open=True)
    vf = _check("fluid_volume_fraction", fluid_volume_fraction, 0.0, 1.0, lo_open=True)
    rho = _check("mixture_density", mixture_density, 0.0, np.inf, lo_open=True)
    big_theta = theta_parameter(slope_angle, bed_friction_angle, pore_pressure_ratio)
    g_z = g * np.cos(np.radians(np.asarray(slope_angle, dtype=float)))
    scale = rho * g_z * h**2 * big_theta / (3.0 * vf * mu)
    a = math.sqrt(3.0) * Y / h
    c = np.abs(math.sqrt(3.0) * (y - Y) / h)
    # cosh(c)/cosh(a) = exp(c - a) (1 + exp(-2c)) / (1 + exp(-2a)), 0 <= c <= a
    ratio = np.exp(c - a) * (1.0 + np.exp(-2.0 * c)) / (1.0 + np.exp(-2.0 * a))
    return _out(scale * (1.0 - ratio))


# ---------------------------------------------------------------------------
# (52)-(56): static limit-equilibrium profiles
# ---------------------------------------------------------------------------


def limit_equilibrium_thickness_uniform(
    x, reference_thickness, slope_angle, bed_friction_angle, pore_pressure_ratio=0.0
):
    """Limit-equilibrium thickness of a slab on a plane with uniform lambda, (53).

    ``h / H = Theta x / H + 1``: the solution of ``dh/dx = Theta`` (52) with
    ``h = H`` at ``x = 0``. Theta = 0 is the uniform infinite slope.

    Parameters
    ----------
    x : float or array_like
        Downslope distance, m.
    reference_thickness : float or array_like
        H, bed-normal thickness at x = 0, m, > 0.
    slope_angle, bed_friction_angle, pore_pressure_ratio
        As in :func:`theta_parameter`.

    Returns
    -------
    numpy scalar or ndarray
        h, bed-normal thickness, m. Where (53) gives ``h < 0`` (beyond the
        margin of the debris) 0 is returned.

    Examples
    --------
    >>> round(float(limit_equilibrium_thickness_uniform(10.0, 2.0, 25.0, 30.0)), 4)
    0.8896
    """
    x = _check("x", x)
    H = _check("reference_thickness", reference_thickness, 0.0, np.inf, lo_open=True)
    big_theta = theta_parameter(slope_angle, bed_friction_angle, pore_pressure_ratio)
    return _out(np.maximum(H * (big_theta * x / H + 1.0), 0.0))


def limit_equilibrium_thickness(
    x,
    reference_thickness,
    slope_angle,
    bed_friction_angle,
    pore_pressure_ratio_integral,
):
    """Limit-equilibrium thickness with a nonuniform pore-pressure ratio, (54).

    Integrating (52), ``dh/dx = tan(theta) - tan(phi_bed) (1 - lambda(x))``,
    from ``h(0) = H`` gives

    ``h / H = 1 + (tan(theta) - tan(phi_bed)) x / H
    + (tan(phi_bed) / H) int_0^x lambda(x') dx'``.

    The paper prints (54) with an indefinite integral and without the ``1``:
    the integration constant is absorbed there. Here the constant is fixed
    by ``h(0) = H``, so that a uniform lambda gives exactly (53).

    Parameters
    ----------
    x : float or array_like
        Downslope distance, m.
    reference_thickness : float or array_like
        H, bed-normal thickness at x = 0, m, > 0.
    slope_angle : float or array_like
        theta, degrees, in (-90, 90).
    bed_friction_angle : float or array_like
        phi_bed, degrees, in [0, 90).
    pore_pressure_ratio_integral : float or array_like
        ``int_0^x lambda(x') dx'`` at each ``x``, m (the running integral of
        the basal pore-pressure ratio, negative for ``x < 0``), broadcast
        against ``x``.

    Returns
    -------
    numpy scalar or ndarray
        h, m; 0 where the expression is negative.

    Examples
    --------
    Uniform lambda = 0.2 (integral 0.2 x) reproduces (53):

    >>> h = limit_equilibrium_thickness(10.0, 2.0, 25.0, 30.0, 0.2 * 10.0)
    >>> round(float(h), 4)
    2.0443
    >>> round(float(limit_equilibrium_thickness_uniform(10.0, 2.0, 25.0, 30.0,
    ...                                                 0.2)), 4)
    2.0443
    """
    x = _check("x", x)
    H = _check("reference_thickness", reference_thickness, 0.0, np.inf, lo_open=True)
    theta = _angle("slope_angle", slope_angle, lo=-90.0)
    phi = _angle("bed_friction_angle", bed_friction_angle)
    lam_int = _check("pore_pressure_ratio_integral", pore_pressure_ratio_integral)
    h = H + (np.tan(theta) - np.tan(phi)) * x + np.tan(phi) * lam_int
    return _out(np.maximum(h, 0.0))


def deposit_profile(
    x, reference_thickness, slope_angle, bed_friction_angle, margin_position
):
    """Static deposit profile with ``lambda = h / H``, (56).

    ``h / H = ((tan(theta) - tan(phi_bed)) / tan(phi_bed))
    [exp((x - x0) tan(phi_bed) / H) - 1]``, the solution of (55),
    ``dh/dx = tan(theta) - tan(phi_bed) (1 - h/H)``, with ``h = 0`` at the
    margin ``x = x0``. The deposit lies upslope of the margin (``x < x0``).
    Its surface slope ``tan(theta) - dh/dx`` is ``tan(phi_bed)`` at the
    margin and tends to ``tan(theta)`` far behind it, where the thickness
    tends to ``H (1 - tan(theta)/tan(phi_bed))`` (Figure 8 discussion).

    Parameters
    ----------
    x : float or array_like
        Slope-parallel position, m.
    reference_thickness : float or array_like
        H, the thickness scale of ``lambda = h/H`` (the maximum deposit
        thickness on a flat bed), m, > 0.
    slope_angle : float or array_like
        theta, degrees, in [0, phi_bed).
    bed_friction_angle : float or array_like
        phi_bed, degrees, in (0, 90).
    margin_position : float or array_like
        x0, position of the deposit margin, m.

    Returns
    -------
    numpy scalar or ndarray
        h, bed-normal deposit thickness, m; 0 beyond the margin (x > x0).

    Raises
    ------
    ValueError
        If ``slope_angle >= bed_friction_angle`` (no static deposit: "no
        material will remain on the slope if theta > phi_bed").

    Examples
    --------
    On a flat bed, one H behind the margin with phi_bed = 40 deg:
    ``1 - exp(-tan40) = 1 - exp(-0.8391)``.

    >>> round(float(deposit_profile(0.0, 1.0, 0.0, 40.0, 1.0)), 4)
    0.5679
    """
    x = _check("x", x)
    H = _check("reference_thickness", reference_thickness, 0.0, np.inf, lo_open=True)
    theta = _angle("slope_angle", slope_angle)
    phi = _check("bed_friction_angle", bed_friction_angle, 0.0, 90.0, True, True)
    phi = np.radians(phi)
    x0 = _check("margin_position", margin_position)
    if np.any(theta >= phi):
        raise ValueError(
            "slope_angle must be smaller than bed_friction_angle: no static "
            "deposit exists on a plane steeper than the bed friction angle"
        )
    tp = np.tan(phi)
    coef = (np.tan(theta) - tp) / tp
    h = H * coef * np.expm1((x - x0) * tp / H)
    return _out(np.maximum(h, 0.0))


# ---------------------------------------------------------------------------
# (63): basal pore pressure diffusion
# ---------------------------------------------------------------------------

_SERIES_SWITCH = 0.5
"""h/sqrt(4Dt) below which the equivalent eigenfunction series is summed."""


def _bed_ratio_erfc_series(a, terms):
    """``1 - 2 sum_{n<terms} (-1)^n erfc((2n+1) a)`` for a float array a."""
    total = np.zeros_like(a)
    for n in range(terms):
        total += (-1.0) ** n * _erfc_array((2 * n + 1) * a)
    return 1.0 - 2.0 * total


def _bed_ratio_adaptive(a):
    """Bed ratio lambda/kappa of (63) to round-off for any a = h/sqrt(4Dt) >= 0.

    For a >= 0.5 the erfc series (63) is summed until its terms fall below
    1e-17 (erfc(6.5) ~ 4e-20; at most 7 terms). For a < 0.5 the same function
    is evaluated from its Poisson-summation dual, the eigenfunction
    (separation of variables) series of the same problem,
    ``(4/pi) sum_n (-1)^n/(2n+1) exp(-(2n+1)^2 pi^2 Dt/(4 h^2))`` with
    ``Dt/h^2 = 1/(4 a^2)``, which converges fastest exactly where the erfc
    series is slowest.
    """
    a = np.asarray(a, dtype=float)
    out = np.zeros_like(a)
    big = a >= _SERIES_SWITCH
    if np.any(big):
        ab = a[big]
        total = np.zeros_like(ab)
        for n in range(64):
            arg = (2 * n + 1) * ab
            live = arg < 6.5
            if not np.any(live):
                break
            term = np.zeros_like(ab)
            term[live] = _erfc_array(arg[live])
            total += (-1.0) ** n * term
        out[big] = 1.0 - 2.0 * total
    small = (~big) & (a > 0.0)
    if np.any(small):
        s = 1.0 / (4.0 * a[small] ** 2)  # D t / h^2
        total = np.zeros_like(s)
        for n in range(64):
            k = 2 * n + 1
            expo = k * k * math.pi**2 * s / 4.0
            if np.all(expo > 40.0):
                break
            total += (-1.0) ** n / k * np.exp(-expo)
        out[small] = 4.0 / math.pi * total
    return out


def basal_pore_pressure_ratio(
    thickness,
    time,
    hydraulic_diffusivity,
    initial_ratio=1.0,
    terms=None,
    method="series",
):
    """Basal pore-pressure ratio of a draining layer, (63).

    ``lambda = kappa {1 - 2 sum_{n>=0} (-1)^n erfc((2n+1) h / sqrt(4 D t))}``,
    the pore pressure at the impermeable bed ``z = 0`` of a layer of
    thickness h, drained (p = 0) at its free surface ``z = h``, normalised by
    ``rho g_z h``.

    **Erratum.** (63) is the Carslaw & Jaeger (1959, 3.3.9) bed value for a
    *uniform* initial excess pressure ``p = kappa rho g_z h``. It is not the
    solution for the linear (hydrostatic-type) initial profile
    ``p = kappa rho g_z (h - z)`` written in (62), whose bed value falls
    faster: about 0.72 kappa at ``h / sqrt(4Dt) = 2``, where (63) gives
    0.99 kappa (see :func:`basal_pore_pressure_ratio_fd`). The model uses
    (63), as the paper does.

    Parameters
    ----------
    thickness : float or array_like
        h, bed-normal thickness, m, >= 0.
    time : float or array_like
        t, time since the layer had ``lambda = kappa``, s, >= 0.
    hydraulic_diffusivity : float or array_like
        D, m2/s, >= 0.
    initial_ratio : float or array_like, optional
        kappa, the initial lambda, in [0, 1].
    terms : int, optional
        ``method="series"`` only. If given, sum exactly this many terms of
        the erfc series (63) (the paper's Figure 9 used 1000). If None
        (default) the sum is evaluated to round-off for any
        ``a = h/sqrt(4Dt)``: the erfc series, truncated once its terms are
        below 1e-17, for ``a >= 0.5``, and for ``a < 0.5`` the identical
        function written as its rapidly converging eigenfunction series
        ``(4/pi) sum_n (-1)^n/(2n+1) exp(-(2n+1)^2 pi^2 D t/(4 h^2))``.
    method : {"series", "first_term"}, optional
        ``"series"``: the full sum. ``"first_term"``: the paper's
        approximation, ``kappa (1 - 2 erfc(a))`` for ``a > 0.5`` and 0 for
        ``a <= 0.5``. Its error is below 1e-4 kappa for ``a >= 1``
        (``2 erfc(3) = 4.4e-5`` at ``a = 1``), about 0.07 kappa just above
        ``a = 0.5`` and up to 0.11 kappa just below it.

    Returns
    -------
    numpy scalar or ndarray
        lambda, in [0, kappa]. ``t = 0`` or ``D = 0`` give kappa; ``h = 0``
        with ``t > 0`` gives 0.

    Examples
    --------
    >>> round(float(basal_pore_pressure_ratio(1.0, 0.0, 1e-4, 0.8)), 4)
    0.8
    >>> t = 1.0 / (4 * 1e-4 * 2.0**2)  # h/sqrt(4Dt) = 2
    >>> round(float(basal_pore_pressure_ratio(1.0, t, 1e-4)), 4)
    0.9906
    >>> round(float(basal_pore_pressure_ratio(1.0, t, 1e-4, method="first_term")), 4)
    0.9906
    """
    h = _check("thickness", thickness, 0.0, np.inf)
    t = _check("time", time, 0.0, np.inf)
    D = _check("hydraulic_diffusivity", hydraulic_diffusivity, 0.0, np.inf)
    kappa = _check("initial_ratio", initial_ratio, 0.0, 1.0)
    if method not in ("series", "first_term"):
        raise ValueError(f"method must be 'series' or 'first_term'; got {method!r}")
    if terms is not None and (int(terms) != terms or terms < 1):
        raise ValueError(f"terms must be a positive integer or None; got {terms!r}")
    h, t, D, kappa = np.broadcast_arrays(h, t, D, kappa)
    dt = D * t
    undrained = dt == 0.0
    # a = h / sqrt(4 D t); infinite where D t = 0
    a = np.where(undrained, np.inf, h / np.sqrt(4.0 * np.where(undrained, 1.0, dt)))
    finite = np.isfinite(a)
    ratio = np.ones_like(a)
    af = a[finite]
    if method == "first_term":
        r = np.where(af > _SERIES_SWITCH, 1.0 - 2.0 * _erfc_array(af), 0.0)
    elif terms is not None:
        r = _bed_ratio_erfc_series(af, int(terms))
    else:
        r = _bed_ratio_adaptive(af)
    ratio[finite] = r
    return _out(kappa * np.clip(ratio, 0.0, 1.0))


def basal_pore_pressure_ratio_fd(
    thickness,
    times,
    hydraulic_diffusivity,
    initial_ratio=1.0,
    initial_profile="uniform",
    nz=400,
):
    """Bed pore-pressure ratio of a draining layer by finite differences.

    An independent check of (63): ``dp/dt = D d2p/dz2`` on ``0 <= z <= h``
    with no flux at the bed (``dp/dz = 0`` at ``z = 0``) and ``p = 0`` at
    the free surface ``z = h``, discretised on ``nz`` equal intervals
    (second-order central differences, a mirror node at the bed) and
    marched with Crank-Nicolson, started with four backward-Euler half
    steps (Rannacher smoothing of the initial jump at the surface). The
    time step is ``dt = max(t_min / 200, t_max / 20000)`` over the requested
    positive times (at most 20000 steps); each requested time is reached
    exactly by one extra, shorter step from the last full step.

    Parameters
    ----------
    thickness : float
        h, m, > 0.
    times : float or array_like
        Times at which the bed value is wanted, s, >= 0.
    hydraulic_diffusivity : float
        D, m2/s, >= 0.
    initial_ratio : float, optional
        kappa, the initial bed value of lambda, in [0, 1].
    initial_profile : {"uniform", "linear"}, optional
        ``"uniform"``: ``p(z, 0) = kappa rho g_z h`` (the case that (63)
        solves). ``"linear"``: ``p(z, 0) = kappa rho g_z (h - z)``, the
        profile of (62): bed value kappa, zero at the surface.
    nz : int, optional
        Number of grid intervals through the thickness, >= 10.

    Returns
    -------
    numpy scalar or ndarray
        lambda at the bed at each requested time, same shape as ``times``.

    Examples
    --------
    At h/sqrt(4Dt) = 2 the linear profile of (62) has drained to about
    0.72 kappa, the uniform one (as in (63)) only to 0.99 kappa:

    >>> t = 1.0 / (4 * 1e-4 * 2.0**2)
    >>> lin = basal_pore_pressure_ratio_fd(1.0, t, 1e-4, initial_profile="linear")
    >>> uni = basal_pore_pressure_ratio_fd(1.0, t, 1e-4)
    >>> round(float(lin), 2), round(float(uni), 2)
    (0.72, 0.99)
    """
    h = float(_check("thickness", thickness, 0.0, np.inf, lo_open=True))
    D = float(_check("hydraulic_diffusivity", hydraulic_diffusivity, 0.0, np.inf))
    kappa = float(_check("initial_ratio", initial_ratio, 0.0, 1.0))
    times = _check("times", times, 0.0, np.inf)
    if initial_profile not in ("uniform", "linear"):
        raise ValueError(
            f"initial_profile must be 'uniform' or 'linear'; got {initial_profile!r}"
        )
    if int(nz) != nz or nz < 10:
        raise ValueError(f"nz must be an integer >= 10; got {nz!r}")
    nz = int(nz)

    # Dimensionless depth zeta = z/h on nodes 0..nz-1 (node nz: p = 0) and
    # dimensionless time s = D t / h^2.
    dz = 1.0 / nz
    zeta = np.arange(nz) * dz
    if initial_profile == "uniform":
        p = np.full(nz, kappa)
    else:
        p = kappa * (1.0 - zeta)
    lap = (
        np.diag(np.full(nz, -2.0))
        + np.diag(np.ones(nz - 1), 1)
        + np.diag(np.ones(nz - 1), -1)
    )
    lap[0, 1] = 2.0  # mirror node p_{-1} = p_1: no flux at the bed
    lap /= dz * dz
    eye = np.eye(nz)

    s_req = D * times.ravel() / h**2
    result = np.full(s_req.shape, kappa)
    positive = s_req > 0.0
    if np.any(positive):
        s_min = s_req[positive].min()
        s_max = s_req[positive].max()
        ds = max(s_min / 200.0, s_max / 20000.0)
        cn_full = np.linalg.solve(eye - 0.5 * ds * lap, eye + 0.5 * ds * lap)
        be_half = np.linalg.inv(eye - 0.5 * ds * lap)

        def partial_step(state, step, startup):
            if startup:
                return np.linalg.solve(eye - step * lap, state)
            return np.linalg.solve(
                eye - 0.5 * step * lap, state + 0.5 * step * lap @ state
            )

        s_cur = 0.0
        n_half = 0  # backward-Euler half steps taken (4 in all)
        for idx in np.argsort(s_req):
            target = s_req[idx]
            if target <= 0.0:
                continue
            while True:
                startup = n_half < 4
                step = 0.5 * ds if startup else ds
                if s_cur + step > target * (1.0 + 1e-12):
                    break
                p = be_half @ p if startup else cn_full @ p
                n_half += startup
                s_cur += step
            rest = target - s_cur
            q = partial_step(p, rest, n_half < 4) if rest > 1e-14 * target else p
            result[idx] = q[0]
    return _out(np.clip(result.reshape(times.shape), 0.0, kappa))


# ---------------------------------------------------------------------------
# Dam breaks (slope coordinates, dam at x = 0, reservoir x < 0)
# ---------------------------------------------------------------------------


def _dam_setup(t, initial_thickness, g):
    t = _check("t", t, 0.0, np.inf)
    h0 = _check("initial_thickness", initial_thickness, 0.0, np.inf, lo_open=True)
    g = _check("g", g, 0.0, np.inf, lo_open=True)
    return t, h0, g


def _mangeney_constants(initial_thickness, slope_angle, bed_friction_angle, g):
    theta = _angle("slope_angle", slope_angle)
    delta = _angle("bed_friction_angle", bed_friction_angle)
    if np.any(delta > theta):
        raise ValueError(
            "bed_friction_angle must not exceed slope_angle (m = g (sin theta - "
            "cos theta tan delta) >= 0); the solution does not hold otherwise"
        )
    c0 = np.sqrt(g * np.cos(theta) * initial_thickness)
    m = g * (np.sin(theta) - np.cos(theta) * np.tan(delta))
    return theta, c0, m


def mangeney_front_positions(
    t, initial_thickness, slope_angle, bed_friction_angle, g=G
):
    """Rear (x_A) and front (x_B) of the Mangeney et al. (2000) fan.

    ``x_A = -c0 t + m t^2 / 2`` and ``x_B = 2 c0 t + m t^2 / 2`` with
    ``c0 = sqrt(g cos(theta) h0)`` and ``m = g (sin(theta) - cos(theta)
    tan(delta))`` (DESIGN section 5).

    Parameters
    ----------
    t : float or array_like
        Time since release, s, >= 0.
    initial_thickness : float or array_like
        h0, bed-normal reservoir thickness, m, > 0.
    slope_angle : float or array_like
        theta, degrees, in [0, 90).
    bed_friction_angle : float or array_like
        delta, degrees, in [0, theta].
    g : float, optional
        m/s2.

    Returns
    -------
    x_A, x_B : numpy scalar or ndarray
        Slope-parallel positions, m (downslope positive, dam at 0).

    Examples
    --------
    >>> xa, xb = mangeney_front_positions(1.0, 1.0, 0.0, 0.0)
    >>> round(float(xa), 4), round(float(xb), 4)  # -sqrt(g), 2 sqrt(g)
    (-3.1316, 6.2631)
    """
    t, h0, g = _dam_setup(t, initial_thickness, g)
    _, c0, m = _mangeney_constants(h0, slope_angle, bed_friction_angle, g)
    shift = 0.5 * m * t**2
    return _out(-c0 * t + shift), _out(2.0 * c0 * t + shift)


def mangeney_dam_break(x, t, initial_thickness, slope_angle, bed_friction_angle, g=G):
    """Dam break on an inclined plane with Coulomb bed friction.

    Exact solution of Mangeney et al. (2000) for the depth-averaged
    equations with ``k = 1`` (hydrostatic lateral pressure), dry bed
    downslope and an infinitely long reservoir upslope, in slope coordinates
    (DESIGN section 5). With ``c0 = sqrt(g cos(theta) h0)`` and
    ``m = g (sin(theta) - cos(theta) tan(delta))``:

    * reservoir, ``x <= x_A = -c0 t + m t^2/2``: ``h = h0``, ``u = m t``;
    * fan, ``x_A < x < x_B = 2 c0 t + m t^2/2``:
      ``h = (2 c0 - x/t + m t/2)^2 / (9 g cos(theta))``,
      ``u = (2/3) (x/t + c0 + m t)``;
    * ahead, ``x >= x_B``: ``h = 0``, ``u = 0``.

    Parameters
    ----------
    x : float or array_like
        Slope-parallel position, m, downslope positive, dam at x = 0.
    t : float or array_like
        Time since release, s, >= 0 (t = 0 gives the initial step).
    initial_thickness : float or array_like
        h0, bed-normal reservoir thickness, m, > 0.
    slope_angle : float or array_like
        theta, degrees, in [0, 90).
    bed_friction_angle : float or array_like
        delta, degrees, in [0, theta] (``m >= 0``).
    g : float, optional
        m/s2.

    Returns
    -------
    h, u : numpy scalar or ndarray
        Bed-normal thickness (m) and slope-parallel velocity (m/s).

    Examples
    --------
    At the dam (x = 0) on a 30 deg plane with delta = 20 deg, t = 2 s:

    >>> h, u = mangeney_dam_break(0.0, 2.0, 10.0, 30.0, 20.0)
    >>> round(float(h), 4), round(float(u), 4)
    (5.3614, 8.56)
    """
    x = _check("x", x)
    t, h0, g = _dam_setup(t, initial_thickness, g)
    theta, c0, m = _mangeney_constants(h0, slope_angle, bed_friction_angle, g)
    x, t, h0, c0, m, cos_t = np.broadcast_arrays(x, t, h0, c0, m, np.cos(theta))
    moving = t > 0.0
    ts = np.where(moving, t, 1.0)
    xa = -c0 * t + 0.5 * m * t**2
    xb = 2.0 * c0 * t + 0.5 * m * t**2
    fan_h = (2.0 * c0 - x / ts + 0.5 * m * ts) ** 2 / (9.0 * g * cos_t)
    fan_u = (2.0 / 3.0) * (x / ts + c0 + m * ts)
    behind = x <= xa
    fan = moving & (x > xa) & (x < xb)
    h = np.where(behind, h0, np.where(fan, fan_h, 0.0))
    u = np.where(behind, m * t, np.where(fan, fan_u, 0.0))
    return _out(h), _out(u)


def ritter_dam_break(x, t, initial_thickness, g=G):
    """Frictionless dam break onto a dry horizontal bed (Ritter, 1892).

    Shallow-water solution with the dam at x = 0 and an infinitely long
    reservoir of depth h0 at x < 0. With ``c0 = sqrt(g h0)``: ``h = h0``,
    ``u = 0`` for ``x <= -c0 t``; ``h = (2 c0 - x/t)^2 / (9 g)``,
    ``u = (2/3)(x/t + c0)`` for ``-c0 t < x < 2 c0 t``; dry beyond. This is
    :func:`mangeney_dam_break` with ``theta = delta = 0``.

    Parameters
    ----------
    x : float or array_like
        Position, m, dam at 0.
    t : float or array_like
        Time, s, >= 0.
    initial_thickness : float or array_like
        h0, m, > 0.
    g : float, optional
        m/s2.

    Returns
    -------
    h, u : numpy scalar or ndarray
        Depth (m) and velocity (m/s).

    Examples
    --------
    The depth at the dam is (4/9) h0 at all t > 0:

    >>> h, u = ritter_dam_break(0.0, 3.0, 1.0)
    >>> round(float(h), 4), round(float(u), 4)
    (0.4444, 2.0877)
    """
    x = _check("x", x)
    t, h0, g = _dam_setup(t, initial_thickness, g)
    x, t, h0 = np.broadcast_arrays(x, t, h0)
    c0 = np.sqrt(g * h0)
    moving = t > 0.0
    s = x / np.where(moving, t, 1.0)  # similarity variable x/t
    reservoir = np.where(moving, s <= -c0, x <= 0.0)
    fan = moving & (s > -c0) & (s < 2.0 * c0)
    h = np.where(reservoir, h0, np.where(fan, (2.0 * c0 - s) ** 2 / (9.0 * g), 0.0))
    u = np.where(fan, (2.0 / 3.0) * (s + c0), 0.0)
    return _out(h), _out(u)


# ---------------------------------------------------------------------------
# Savage & Hutter (1989) parabolic cap
# ---------------------------------------------------------------------------


def _cap_constants(
    initial_half_length, initial_thickness, slope_angle, bed_friction_angle, k_earth, g
):
    L0 = _check("initial_half_length", initial_half_length, 0.0, np.inf, lo_open=True)
    H0 = _check("initial_thickness", initial_thickness, 0.0, np.inf, lo_open=True)
    theta = _angle("slope_angle", slope_angle)
    delta = _angle("bed_friction_angle", bed_friction_angle)
    K = _check("k_earth", k_earth, 0.0, np.inf, lo_open=True)
    g = _check("g", g, 0.0, np.inf, lo_open=True)
    g_z = g * np.cos(theta)
    m = g * (np.sin(theta) - np.cos(theta) * np.tan(delta))
    return L0, H0, K, g_z, m, theta, delta


def _cap_g(u):
    """u + sinh(2u)/2 = t sqrt(4 K g_z H0) / L0 with L = L0 cosh^2 u."""
    return u + 0.5 * np.sinh(2.0 * u)


def savage_hutter_cap_half_length(
    t,
    initial_half_length,
    initial_thickness,
    slope_angle,
    bed_friction_angle,
    k_earth,
    g=G,
):
    """Half-length L(t) of the spreading Savage & Hutter (1989) parabolic cap.

    A parabolic cap ``h = H (1 - ((x - x_c)/L)^2)`` released from rest with
    the linear velocity field ``u = u_c + (x - x_c) L'/L`` stays parabolic.
    Its half-length obeys ``L'' = 2 K g_z H L^-1 = 2 K g_z H0 L0 / L^2``
    (volume ``(4/3) H L`` conserved), ``L(0) = L0``, ``L'(0) = 0``, whose
    first integral ``L' = sqrt(4 K g_z H0 (L - L0)/L)`` integrates to

    ``t(L) = [sqrt(L (L - L0)) + L0 arccosh(sqrt(L / L0))] / sqrt(4 K g_z H0)``.

    This is inverted here with the substitution ``L = L0 cosh^2 w``, which
    turns it into ``w + sinh(2w)/2 = t sqrt(4 K g_z H0) / L0``, solved by a
    vectorised Newton iteration started from an upper bound (monotone
    convergence: the left side is increasing and convex).

    Parameters
    ----------
    t : float or array_like
        Time since release, s, >= 0.
    initial_half_length : float or array_like
        L0, m, > 0.
    initial_thickness : float or array_like
        H0, bed-normal thickness at the centre at t = 0, m, > 0.
    slope_angle : float or array_like
        zeta, degrees, in [0, 90).
    bed_friction_angle : float or array_like
        delta, degrees, in [0, 90).
    k_earth : float or array_like
        K, the earth-pressure coefficient of the spreading cap (active), > 0.
    g : float, optional
        m/s2.

    Returns
    -------
    numpy scalar or ndarray
        L(t), m.

    Examples
    --------
    The cap doubles its length at ``t = L0 (sqrt2 + arccosh(sqrt2))
    / sqrt(4 K g_z H0)``:

    >>> c = math.sqrt(4 * 1.0 * 9.80665 * 1.0)
    >>> t2 = 10.0 * (math.sqrt(2) + math.acosh(math.sqrt(2))) / c
    >>> round(float(savage_hutter_cap_half_length(t2, 10.0, 1.0, 0.0, 0.0, 1.0)), 6)
    20.0
    """
    t = _check("t", t, 0.0, np.inf)
    L0, H0, K, g_z, _, _, _ = _cap_constants(
        initial_half_length,
        initial_thickness,
        slope_angle,
        bed_friction_angle,
        k_earth,
        g,
    )
    target = t * np.sqrt(4.0 * K * g_z * H0) / L0
    target = np.asarray(target, dtype=float)
    # upper bounds: g(w) >= 2w and g(w) >= sinh(2w)/2
    w = np.minimum(0.5 * target, 0.5 * np.arcsinh(2.0 * target))
    for _ in range(100):
        f = _cap_g(w) - target
        step = f / (2.0 * np.cosh(w) ** 2)
        w = w - step
        if np.all(np.abs(step) <= 1e-15 * np.maximum(w, 1e-300)):
            break
    return _out(L0 * np.cosh(w) ** 2)


def savage_hutter_cap_centroid(
    t,
    initial_half_length,
    initial_thickness,
    slope_angle,
    bed_friction_angle,
    k_earth,
    g=G,
):
    """Centroid position of the Savage & Hutter parabolic cap released from rest.

    The centre of mass moves with the constant acceleration
    ``m = g (sin(zeta) - cos(zeta) tan(delta))``, so ``x_c = m t^2 / 2``
    (from x = 0 at t = 0). The other arguments are accepted for a signature
    common with :func:`savage_hutter_cap_half_length` and validated.

    Parameters
    ----------
    t : float or array_like
        s, >= 0.
    initial_half_length, initial_thickness, slope_angle, bed_friction_angle, \
k_earth, g
        As in :func:`savage_hutter_cap_half_length`.

    Returns
    -------
    numpy scalar or ndarray
        x_c, slope-parallel, m.

    Examples
    --------
    >>> round(float(savage_hutter_cap_centroid(2.0, 10.0, 1.0, 30.0, 0.0, 1.0)), 4)
    9.8066
    """
    t = _check("t", t, 0.0, np.inf)
    _, _, _, _, m, _, _ = _cap_constants(
        initial_half_length,
        initial_thickness,
        slope_angle,
        bed_friction_angle,
        k_earth,
        g,
    )
    return _out(0.5 * m * t**2)


def savage_hutter_cap_profile(
    x,
    t,
    initial_half_length,
    initial_thickness,
    slope_angle,
    bed_friction_angle,
    k_earth,
    g=G,
):
    """Thickness of the Savage & Hutter parabolic cap.

    ``h = H(t) (1 - ((x - x_c)/L)^2)`` inside ``|x - x_c| < L``, 0 outside,
    with ``H(t) = H0 L0 / L(t)`` (volume conservation), L from
    :func:`savage_hutter_cap_half_length` and x_c from
    :func:`savage_hutter_cap_centroid`.

    Parameters
    ----------
    x : float or array_like
        Slope-parallel position, m (cap centred on 0 at t = 0).
    t : float or array_like
        s, >= 0.
    initial_half_length, initial_thickness, slope_angle, bed_friction_angle, \
k_earth, g
        As in :func:`savage_hutter_cap_half_length`.

    Returns
    -------
    numpy scalar or ndarray
        Bed-normal thickness, m.

    Examples
    --------
    >>> round(float(savage_hutter_cap_profile(5.0, 0.0, 10.0, 2.0, 30.0, 20.0, 1.0)), 4)
    1.5
    """
    x = _check("x", x)
    args = (initial_half_length, initial_thickness, slope_angle, bed_friction_angle)
    L = savage_hutter_cap_half_length(t, *args, k_earth, g)
    xc = savage_hutter_cap_centroid(t, *args, k_earth, g)
    H = np.asarray(initial_thickness, dtype=float) * initial_half_length / L
    return _out(H * np.maximum(1.0 - ((x - xc) / L) ** 2, 0.0))


def savage_hutter_cap_validity(
    initial_half_length, initial_thickness, slope_angle, bed_friction_angle, k_earth
):
    """Whether the parabolic-cap solution holds: ``tan(zeta) - tan(delta) > 2 K H0/L0``.

    The solution assumes that basal friction opposes downslope motion
    everywhere. The rear margin moves at ``m t - L'(t)``; since
    ``L'' <= L''(0) = 2 K g_z H0 / L0``, it never moves upslope if
    ``m >= 2 K g_z H0 / L0``, i.e. ``tan(zeta) - tan(delta) > 2 K H0 / L0``
    (``m = g cos(zeta) (tan(zeta) - tan(delta))``).

    Parameters
    ----------
    initial_half_length, initial_thickness, slope_angle, bed_friction_angle, k_earth
        As in :func:`savage_hutter_cap_half_length`.

    Returns
    -------
    numpy bool or ndarray of bool

    Examples
    --------
    >>> bool(savage_hutter_cap_validity(10.0, 1.0, 35.0, 20.0, 1.0))
    True
    >>> bool(savage_hutter_cap_validity(10.0, 1.0, 22.0, 20.0, 1.0))
    False
    """
    L0, H0, K, _, _, theta, delta = _cap_constants(
        initial_half_length,
        initial_thickness,
        slope_angle,
        bed_friction_angle,
        k_earth,
        G,
    )
    return _out(np.tan(theta) - np.tan(delta) > 2.0 * K * H0 / L0)


def thacker_planar_bowl(x, y, t, radius=1.0, depth=0.1, amplitude=0.5, g=G):
    """Thacker's (1981) planar oscillation in a frictionless paraboloid bowl.

    An exact solution of the classical shallow-water equations (no terrain
    metric: ``CoulombMixtureFlow(..., terrain_metric=False)``) on the bed
    ``b = -depth (1 - r^2 / radius^2)``: a tilted free surface whose water
    body translates round the bowl with period ``2 pi / omega``, ``omega =
    sqrt(2 g depth) / radius``, at the uniform velocity ``(-amplitude omega
    sin(omega t), amplitude omega cos(omega t))``, with vertical depth

        H = max(0, amplitude depth / radius^2 (2 x cos(omega t) + 2 y
            sin(omega t) - amplitude) - b).

    Parameters
    ----------
    x, y : array of float
        Horizontal coordinates (m) from the bowl's centre.
    t : float
        Time (s).
    radius, depth, amplitude : float, optional
        ``a``, ``h0`` and ``sigma`` (m, > 0) of Thacker's solution.
    g : float, optional
        m/s2.

    Returns
    -------
    tuple of arrays
        ``(H, u, v, b)``: depth (m), velocity (m/s; 0 where dry) and bed (m).

    Examples
    --------
    At t = 0 the body sits at x > 0 and moves in +y; at the centre the depth
    is ``depth - amplitude^2 depth / radius^2``:

    >>> h, u, v, b = thacker_planar_bowl(0.0, 0.0, 0.0)
    >>> round(float(h), 12), round(float(v), 6)  # v = amplitude omega
    (0.075, 0.700237)
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    a = float(_check("radius", radius, 0.0, lo_open=True))
    h0 = float(_check("depth", depth, 0.0, lo_open=True))
    sigma = float(_check("amplitude", amplitude, 0.0, lo_open=True))
    omega = math.sqrt(2.0 * g * h0) / a
    bed = -h0 * (1.0 - (x * x + y * y) / (a * a))
    surface = (
        sigma
        * h0
        / (a * a)
        * (2.0 * x * math.cos(omega * t) + 2.0 * y * math.sin(omega * t) - sigma)
    )
    h = np.maximum(0.0, surface - bed)
    wet = h > 0.0
    u = np.where(wet, -sigma * omega * math.sin(omega * t), 0.0)
    v = np.where(wet, sigma * omega * math.cos(omega * t), 0.0)
    return _out(h), _out(u), _out(v), _out(bed)


def window_l1(h, xi, dxi, exact, rear, front, margin=5.0):
    """Relative L1 error of a 1-D profile against an exact one over a window.

    The window is ``rear - margin dxi < xi < front + margin dxi``; the error is
    ``sum |h - exact(xi)| dxi`` over it divided by the integral of ``exact``
    over the same cells, by the trapezoidal rule on 200 000 intervals (so the
    norm does not depend on how the cells sample a front).

    Parameters
    ----------
    h, xi : array of float
        The numerical profile and its cell centres (uniform spacing ``dxi``).
    dxi : float
        Cell size (m).
    exact : callable
        ``exact(s)``: the exact profile at positions ``s``.
    rear, front : float
        Ends of the exact solution's support (m).
    margin : float, optional
        Cells added beyond each end.

    Returns
    -------
    l1 : float
    window : ndarray of bool
        The cells of the window.
    denominator : float
        The integral of the exact profile over the window.

    Examples
    --------
    >>> xi = np.arange(10) + 0.5
    >>> l1, window, area = window_l1(np.ones(10), xi, 1.0, np.ones_like, 2.0, 4.0, 1.0)
    >>> round(l1, 12), int(window.sum()), round(area, 9)
    (0.0, 4, 4.0)
    """
    w = (xi > rear - margin * dxi) & (xi < front + margin * dxi)
    lo, hi = xi[w][0] - 0.5 * dxi, xi[w][-1] + 0.5 * dxi
    s = np.linspace(lo, hi, 200_001)
    denominator = float(np.trapezoid(exact(s), s))
    error = float(np.sum(np.abs(h[w] - exact(xi[w]))) * dxi)
    return error / denominator, w, denominator
