"""Bed-normal drainage of basal pore pressure, (63), applied cell by cell.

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

from numba import njit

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
