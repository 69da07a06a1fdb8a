"""HLL-type flux for the depth-averaged mass and normal-momentum balance.

Fluxes are per unit face length and divided by density: mass flux ``H u_n`` (m2/s)
and momentum flux ``H u_n**2 + g H**2 / 2`` (m3/s2). Tangential momentum and
passive scalars ride on the mass flux, upwinded by its sign (the contact wave of
HLLC), which the caller does.
"""

import math

from numba import njit

from ..physics.gravity import hydrostatic_pressure


@njit(cache=True, inline="always", error_model="numpy")
def einfeldt_speeds(h_left, u_left, h_right, u_right, gravity):
    """Lower and upper signal speeds (Einfeldt 1988), dry states included.

    Examples
    --------
    >>> einfeldt_speeds(1.0, 0.0, 0.0, 0.0, 9.0)
    (-3.0, 6.0)
    """
    root_gravity = math.sqrt(gravity)
    root_left = math.sqrt(h_left)
    root_right = math.sqrt(h_right)
    a_left = root_gravity * root_left
    a_right = root_gravity * root_right
    if h_left <= 0.0:
        return u_right - 2.0 * a_right, u_right + a_right
    if h_right <= 0.0:
        return u_left - a_left, u_left + 2.0 * a_left
    u_roe = (root_left * u_left + root_right * u_right) / (root_left + root_right)
    a_roe = root_gravity * math.sqrt(0.5 * (h_left + h_right))
    return min(u_left - a_left, u_roe - a_roe), max(u_right + a_right, u_roe + a_roe)


@njit(cache=True, inline="always", error_model="numpy")
def hll_flux(h_left, u_left, h_right, u_right, gravity):
    """HLL mass and normal-momentum fluxes between two states.

    Examples
    --------
    A state at rest against itself carries only its hydrostatic pressure:

    >>> hll_flux(2.0, 0.0, 2.0, 0.0, 10.0)
    (0.0, 20.0)
    """
    if h_left <= 0.0 and h_right <= 0.0:
        return 0.0, 0.0
    s_left, s_right = einfeldt_speeds(h_left, u_left, h_right, u_right, gravity)
    q_left = h_left * u_left
    q_right = h_right * u_right
    m_left = q_left * u_left + hydrostatic_pressure(gravity, h_left)
    m_right = q_right * u_right + hydrostatic_pressure(gravity, h_right)
    if s_left >= 0.0:
        return q_left, m_left
    if s_right <= 0.0:
        return q_right, m_right
    inv = 1.0 / (s_right - s_left)
    mass = (
        s_right * q_left - s_left * q_right + s_left * s_right * (h_right - h_left)
    ) * inv
    momentum = (
        s_right * m_left - s_left * m_right + s_left * s_right * (q_right - q_left)
    ) * inv
    return mass, momentum


@njit(cache=True, inline="always", error_model="numpy")
def wall_momentum_flux(h, u_toward_wall, gravity):
    """Momentum flux on a free-slip wall: the HLL flux against the mirror state.

    The mass flux through a wall is exactly zero. At rest this is the hydrostatic
    pressure; flow into the wall raises it, flow away from it lowers it (never
    below zero).

    Examples
    --------
    >>> wall_momentum_flux(2.0, 0.0, 10.0)
    20.0
    >>> wall_momentum_flux(2.0, 1.0, 10.0) > 20.0
    True
    """
    if h <= 0.0:
        return 0.0
    if u_toward_wall == 0.0:
        return hydrostatic_pressure(gravity, h)
    _, momentum = hll_flux(h, u_toward_wall, h, -u_toward_wall, gravity)
    return max(momentum, 0.0)


@njit(cache=True, inline="always", error_model="numpy")
def cfl_rate(thickness, u, v, lateral_stress_coefficient, g0, dx, dy):
    """``(|u| + a)/dx + (|v| + a)/dy`` (1/s), ``a = sqrt(k_eff g_0 H)`` the wave
    speed: a stable explicit step is ``cfl / rate``.

    Examples
    --------
    >>> cfl_rate(0.4, 1.0, 0.0, 1.0, 10.0, 1.0, 2.0)  # a = 2 m/s
    4.0
    """
    a = math.sqrt(lateral_stress_coefficient * g0 * thickness)
    return (abs(u) + a) / dx + (abs(v) + a) / dy
