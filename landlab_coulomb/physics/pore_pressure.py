"""Basal pore pressure: the ratio lambda, its transport (59) and drainage (63).

The ratio ``lambda = p_bed / sigma_0`` (:func:`pore_pressure_ratio`) is defined
here and nowhere else. (59) moves ``p_bed`` with the material: the stage carries
``H p_bed`` as a conserved scalar and :func:`clipped_pore_pressure` keeps it
between atmospheric pressure and liquefaction
(``docs/decisions/pore-pressure-transport.md``).

Bed-normal drainage, (63), is applied cell by cell.

(63) gives the bed value of the excess pore pressure of a layer of bed-normal
thickness h that starts with a uniform excess, drains through its free surface
and not through its bed:

    r(xi) = p_bed / p_ref = 1 - 2 sum_n (-1)^n erfc((2n + 1) xi),  xi = h / sqrt(4 D t).

Here ``p_ref`` is the undrained reference pressure, carried with the material, so
that thinning or thickening of the layer (which move p_bed and p_ref together) is
not mistaken for drainage. Each cell also carries its drainage age
``s = D t / h**2 = 1 / (4 xi**2)``: a cell with age ``s`` has drained as far as a
fresh layer of its current thickness does in ``t = s h**2 / D``, and a step of
``dt`` adds ``D dt / h**2``. Splitting a static layer's drainage into many steps
therefore reproduces (63) to round-off, and a layer that thins while it moves
keeps its ratio but drains faster from then on. ``docs/numerics.md`` has the
derivation.
"""

import math

import numpy as np
from numba import njit, prange

from ..raster.neighbours import CORE
from .gravity import static_normal_stress

# Where the erfc series (fast for large xi) hands over to the eigenfunction series
# of the same problem (fast for small xi); both converge to round-off in a few
# terms on either side.
_SERIES_SWITCH = 0.5
_TERMS = 12
# The paper's approximation: first term above this xi, fully drained below.
FIRST_TERM_LIMIT = 0.5


@njit(cache=True, inline="always", error_model="numpy")
def bed_ratio_series(xi):
    """r(xi) of (63), summed to round-off.

    Examples
    --------
    >>> round(bed_ratio_series(2.0), 4), round(bed_ratio_series(0.25), 6)
    (0.9906, 6.6e-05)
    """
    if xi <= 0.0:
        return 0.0
    if xi >= _SERIES_SWITCH:
        total = 0.0
        for n in range(_TERMS):
            term = math.erfc((2 * n + 1) * xi)
            total += term if n % 2 == 0 else -term
            if term < 1e-17:
                break
        return min(max(1.0 - 2.0 * total, 0.0), 1.0)
    # Eigenfunctions: sum 4 (-1)^n / ((2n+1) pi) exp(-(2n+1)^2 pi^2 / (16 xi^2)).
    total = 0.0
    for n in range(_TERMS):
        k = 2 * n + 1
        term = 4.0 / (k * math.pi) * math.exp(-(k * k) * math.pi**2 / (16.0 * xi * xi))
        total += term if n % 2 == 0 else -term
        if term < 1e-17:
            break
    return min(max(total, 0.0), 1.0)


@njit(cache=True, inline="always", error_model="numpy")
def bed_ratio_first_term(xi):
    """The paper's approximation of (63): ``1 - 2 erfc(xi)`` above 0.5, else 0.

    Examples
    --------
    >>> round(bed_ratio_first_term(1.0), 4), bed_ratio_first_term(0.4)
    (0.6854, 0.0)
    """
    if xi <= FIRST_TERM_LIMIT:
        return 0.0
    return max(1.0 - 2.0 * math.erfc(xi), 0.0)


@njit(cache=True, inline="always", error_model="numpy")
def bed_ratio(xi, first_term):
    if first_term:
        return bed_ratio_first_term(xi)
    return bed_ratio_series(xi)


@njit(cache=True, inline="always", error_model="numpy")
def ratio_at_age(age, first_term):
    """``p_bed / p_ref`` of a layer of drainage age ``D t / h**2``, by (63).

    Examples
    --------
    >>> ratio_at_age(0.0, False)
    1.0
    >>> round(ratio_at_age(1.0 / 16.0, False), 4)  # xi = 2
    0.9906
    """
    if age <= 0.0:
        return 1.0
    xi = 0.5 / math.sqrt(age)
    if first_term:
        return bed_ratio_first_term(xi)
    return bed_ratio_series(xi)


@njit(cache=True, inline="always", error_model="numpy")
def pore_pressure_ratio(
    scalars, r, c, thickness, g0, pressure_mode, density, first_term
):
    """lambda = p_bed / sigma_0 in [0, 1] from the transported scalars.

    ``scalars[0]`` is the undrained pore pressure (``pressure_mode``) or ratio;
    ``scalars[1]``, if present, the drainage age.
    """
    ns = scalars.shape[0]
    if ns == 0:
        return 0.0
    ratio = scalars[0, r, c]
    if pressure_mode:
        h = thickness[r, c]
        ratio = ratio / static_normal_stress(density, g0, h) if h > 0.0 else 0.0
    if ns > 1:
        ratio *= ratio_at_age(scalars[1, r, c], first_term)
    return min(max(ratio, 0.0), 1.0)


@njit(cache=True, inline="always", error_model="numpy")
def clipped_pore_pressure(value, g0, thickness, pressure_mode, density):
    """The transported pore pressure (or ratio) clipped to atmospheric below and
    liquefaction (``lambda = 1``) above; returns ``(value, clipped)``.

    Examples
    --------
    >>> clipped_pore_pressure(1.5, 9.0, 1.0, False, 2000.0)
    (1.0, 1)
    >>> clipped_pore_pressure(9000.0, 9.0, 1.0, True, 2000.0)
    (9000.0, 0)
    """
    limit = static_normal_stress(density, g0, thickness) if pressure_mode else 1.0
    if value < 0.0:
        return 0.0, 1
    if value > limit:
        return limit, 1
    return value, 0


@njit(cache=True, inline="always", error_model="numpy")
def aged(age, diffusivity, dt, bed_normal_thickness):
    """The drainage age ``D t / h^2`` after ``dt`` more seconds of (63).

    Examples
    --------
    >>> round(aged(0.25, 1e-3, 10.0, 0.2), 12)
    0.5
    """
    return age + diffusivity * dt / (bed_normal_thickness * bed_normal_thickness)


@njit(cache=True, error_model="numpy")
def drained_fraction(ages, first_term):
    """``p_bed / p_ref`` of (63) for an array of drainage ages.

    Examples
    --------
    >>> import numpy as np
    >>> drained_fraction(np.array([0.0, 1.0 / 16.0]), False).round(4)
    array([1.    , 0.9906])
    """
    out = np.empty(ages.shape)
    for i in range(ages.size):
        out[i] = ratio_at_age(ages[i], first_term)
    return out


@njit(cache=True, parallel=True, error_model="numpy")
def drain_at_rest(state, kinds, cos_theta, diffusivity, dt, region):
    """Advance the drainage age of every wet core cell of a deposit at rest by
    ``dt`` in one step: (63) is exact in time, and a deposit at rest stays at
    rest while its pore pressure falls."""
    thickness = state.thickness
    age = state.scalars[1]
    r0, r1, c0, c1 = region
    for r in prange(r0, r1):
        for c in range(c0, c1):
            h = thickness[r, c]
            if kinds[r, c] == CORE and h > 0.0:
                age[r, c] = aged(age[r, c], diffusivity, dt, cos_theta[r, c] * h)
