"""Earth pressure, (24)/(25): the solid's lateral stress between k_act and k_pass.

The hydrostatic part ``g_0 H^2 / 2`` of the lateral stress is in the HLL flux
(:mod:`.gravity`). The solid adds, on each face, a deviatoric force ``F`` (per
unit face length and density) within

    (k_act - 1) P <= F <= (k_pass - 1) P,   P = (1 - lambda) g_0 H^2 / 2,

the depth-integrated solid pressure; the pore fluid stays isotropic. Which value
a face takes is decided by the bounded projection of :mod:`.internal_stress`
(``docs/decisions/bounded-line-projection.md``). The coefficients themselves are
:func:`landlab_coulomb.analytic.earth_pressure_coefficients`.
"""

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def solid_pressure(thickness, pore_pressure_ratio, g0):
    """``P = (1 - lambda) g_0 H^2 / 2``: depth-integrated solid pressure per
    density (m3/s2).

    Examples
    --------
    >>> solid_pressure(2.0, 0.5, 10.0)
    10.0
    """
    return 0.5 * (1.0 - pore_pressure_ratio) * g0 * thickness * thickness


@njit(cache=True, inline="always", error_model="numpy")
def face_solid_pressure(pressure_a, pressure_b):
    """Harmonic mean of two cells' ``P``: second order where ``P`` is smooth, and
    at most twice the thinner cell's, so that a thick cell cannot blow a thin
    neighbour away (``docs/decisions/harmonic-face-pressure.md``).

    Examples
    --------
    >>> face_solid_pressure(1.0, 3.0), face_solid_pressure(0.0, 0.0)
    (1.5, 0.0)
    """
    total = pressure_a + pressure_b
    return 2.0 * pressure_a * pressure_b / total if total > 0.0 else 0.0


@njit(cache=True, inline="always", error_model="numpy")
def normal_force_bounds(pressure, k_active, k_passive):
    """``(explicit, lower, upper)`` of a face's deviatoric force.

    Where ``k_act > 1`` (``phi_bed`` near or above ``phi_int``) the part
    ``(k_act - 1) P`` is not a resistance but an extra pressure: it is applied
    explicitly, and only the rest, ``[0, (k_pass - k_act) P]``, is projected, so
    that the projected bounds always contain 0
    (``docs/decisions/bounded-line-projection.md``).

    Examples
    --------
    >>> normal_force_bounds(10.0, 0.5, 3.0)
    (0.0, -5.0, 20.0)
    >>> normal_force_bounds(10.0, 1.5, 3.0)
    (5.0, 0.0, 15.0)
    """
    explicit = max(k_active - 1.0, 0.0) * pressure
    lower = min(k_active - 1.0, 0.0) * pressure
    upper = (k_passive - 1.0) * pressure - explicit
    return explicit, lower, upper


@njit(cache=True, inline="always", error_model="numpy")
def mixture_lateral_stress_coefficient(k, pore_pressure_ratio):
    """``k_eff = 1 + (k - 1)(1 - lambda)``: the lateral stress coefficient of the
    mixture, the solid's ``k`` blended with the isotropic pore fluid.

    Examples
    --------
    >>> mixture_lateral_stress_coefficient(3.0, 0.5)
    2.0
    >>> mixture_lateral_stress_coefficient(1.0, 0.3)
    1.0
    """
    return 1.0 + (k - 1.0) * (1.0 - pore_pressure_ratio)


@njit(cache=True, inline="always", error_model="numpy")
def wave_speed_coefficient(k_active, pore_pressure_ratio):
    """``k_eff`` of the time step's wave speed ``sqrt(k_eff g_0 H)``: that of
    the explicit lateral stress, ``k = max(1, k_act)``.

    The HLL flux carries ``k = 1``, and :func:`normal_force_bounds` applies
    ``(k_act - 1) P`` explicitly where ``k_act > 1``; the rest, up to
    ``k_pass``, is the implicit projection, which bounds no step
    (``docs/decisions/wave-speed-of-the-explicit-stress.md``).

    Examples
    --------
    >>> wave_speed_coefficient(0.5, 0.0), wave_speed_coefficient(1.5, 0.5)
    (1.0, 1.25)
    """
    return mixture_lateral_stress_coefficient(max(k_active, 1.0), pore_pressure_ratio)
