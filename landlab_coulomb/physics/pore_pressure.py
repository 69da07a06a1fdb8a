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

Where parcels of different ages meet, the age does not mix by mass: a cell also
carries the deficit ``p_ref - p_bed``, which mixes like pressure, and takes the
age that deficit stands for wherever the two disagree by more than round-off
(:func:`mixed_age`, ``docs/decisions/drainage-age-mixing.md``).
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
# Where each inverse of the deficit takes over (the deficits at xi = 0.5).
_DEFICIT_AT_SWITCH = 2.0 * sum(
    (-1) ** n * math.erfc((2 * n + 1) * _SERIES_SWITCH) for n in range(_TERMS)
)
_FIRST_TERM_DEFICIT = 2.0 * math.erfc(FIRST_TERM_LIMIT)
_NEWTON_STEPS = 40
# A Newton step on the log of the deficit from a mismatch m leaves about
# m^2 / (4 xi^2) <= m^2 (xi >= 0.5; less on the nearly linear eigenfunction
# side): from 3e-7 the step lands within 1e-13, inside the mixing tolerance.
_LAST_STEP = 3e-7
# Where a cell's age is recovered in the flow (mixed_age), a step from 1e-5 is
# the last: it leaves the deficit within about 1e-10 of the carried one, and
# saves the evaluation that would confirm it.
_MIXED_LAST_STEP = 1e-5
# Mixing of drainage ages (docs/decisions/drainage-age-mixing.md): an age whose
# deficit is off the transported one by more than round-off takes the deficit's
# age; a deficit below the floor (xi > 21, age < 5.5e-4, far from any visible
# drainage) is immaterial, and there the mass-averaged age stands.
_MIXING_TOLERANCE = 1e-12
_DEFICIT_FLOOR = 1e-200
_LARGEST_DEFICIT = 1.0 - 2.0**-53


@njit(cache=True, inline="always", error_model="numpy")
def _erfc_sum(xi):
    """sum_n (-1)^n erfc((2n + 1) xi), to round-off (fast for large xi)."""
    total = 0.0
    for n in range(_TERMS):
        term = math.erfc((2 * n + 1) * xi)
        total += term if n % 2 == 0 else -term
        if term < 1e-17:
            break
    return total


@njit(cache=True, inline="always", error_model="numpy")
def _eigen_sum(xi):
    """r(xi) by the eigenfunctions of the same problem (fast for small xi):
    sum 4 (-1)^n / ((2n+1) pi) exp(-(2n+1)^2 pi^2 / (16 xi^2))."""
    total = 0.0
    for n in range(_TERMS):
        k = 2 * n + 1
        term = 4.0 / (k * math.pi) * math.exp(-(k * k) * math.pi**2 / (16.0 * xi * xi))
        total += term if n % 2 == 0 else -term
        if term < 1e-17:
            break
    return total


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
        return min(max(1.0 - 2.0 * _erfc_sum(xi), 0.0), 1.0)
    return min(max(_eigen_sum(xi), 0.0), 1.0)


@njit(cache=True, inline="always", error_model="numpy")
def bed_deficit_series(xi):
    """``1 - r(xi)`` of (63), to round-off relative to itself (no cancellation
    where r is near 1, down to 1e-300 at xi = 26).

    Examples
    --------
    >>> f"{bed_deficit_series(8.0):.4g}", 1.0 - bed_ratio_series(8.0)
    ('2.245e-29', 0.0)
    >>> round(bed_deficit_series(0.25), 6)
    0.999934
    """
    if xi <= 0.0:
        return 1.0
    if xi >= _SERIES_SWITCH:
        return min(max(2.0 * _erfc_sum(xi), 0.0), 1.0)
    return min(max(1.0 - _eigen_sum(xi), 0.0), 1.0)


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
def deficit_at_age(age, first_term):
    """``1 - p_bed / p_ref`` of a layer of drainage age ``D t / h**2``, by (63),
    to round-off relative to itself (``1 - ratio_at_age`` is 0 below xi = 6).

    Examples
    --------
    >>> deficit_at_age(0.0, False), f"{deficit_at_age(1.0 / 256.0, False):.4g}"
    (0.0, '2.245e-29')
    """
    if age <= 0.0:
        return 0.0
    xi = 0.5 / math.sqrt(age)
    if first_term:
        return 1.0 if xi <= FIRST_TERM_LIMIT else min(2.0 * math.erfc(xi), 1.0)
    return bed_deficit_series(xi)


@njit(cache=True, inline="always", error_model="numpy")
def _erfc_deficit_and_slope(xi, terms):
    """``2 sum_{n < terms} (-1)^n erfc((2n + 1) xi)`` and its derivative in xi."""
    value = 0.0
    slope = 0.0
    for n in range(terms):
        k = 2 * n + 1
        sign = 1.0 if n % 2 == 0 else -1.0
        term = math.erfc(k * xi)
        value += sign * term
        slope -= sign * k * math.exp(-((k * xi) ** 2))
        if term < 1e-17:
            break
    return 2.0 * value, 4.0 / math.sqrt(math.pi) * slope


@njit(cache=True, inline="always", error_model="numpy")
def _erfc_far(deficit):
    """2 erfc(xi) ~ 2 exp(-xi^2) / (sqrt(pi) xi) with the 1 / xi left out,
    inverted: at or right of the xi where the erfc form of ``1 - r`` is
    ``deficit``."""
    return math.sqrt(max(-math.log(0.5 * math.sqrt(math.pi) * deficit), 0.25))


@njit(cache=True, error_model="numpy")
def _erfc_newton(deficit, terms, xi, value, slope, far, last_step):
    """Newton on the logarithm of the erfc form of ``1 - r`` towards
    ``deficit``, from ``xi`` where it is ``value`` with derivative ``slope``.
    The logarithm is concave in xi, so after at most one step the iterates
    fall monotonically onto the root from its right; a step from a mismatch
    below ``last_step`` is the last."""
    target = math.log(deficit)
    for _ in range(_NEWTON_STEPS):
        mismatch = math.log(value) - target
        # Bounded where 1 - r is representable.
        xi = min(max(xi - mismatch * value / slope, _SERIES_SWITCH), far + 1.0)
        if abs(mismatch) <= last_step:
            break
        value, slope = _erfc_deficit_and_slope(xi, terms)
    return xi


@njit(cache=True, error_model="numpy")
def _xi_at_erfc_deficit(deficit, terms, guess):
    """xi >= 0.5 where the erfc form of ``1 - r`` is ``deficit``: Newton on its
    logarithm (:func:`_erfc_newton`), from ``guess`` where it lies below the
    start of the asymptotic form."""
    far = _erfc_far(deficit)
    xi = guess if _SERIES_SWITCH <= guess <= far else far
    value, slope = _erfc_deficit_and_slope(xi, terms)
    return _erfc_newton(deficit, terms, xi, value, slope, far, _LAST_STEP)


@njit(cache=True, error_model="numpy")
def _age_at_eigen_ratio(ratio, guess):
    """The age >= 1 (xi <= 0.5) where the eigenfunction form of r is ``ratio``:
    Newton on log r, nearly linear in the age, from ``guess`` where it lies
    between 1 and just past the first term's inverse."""
    # The first term, 4 / pi exp(-pi^2 age / 4), inverted: right of the root.
    far = max(4.0 / math.pi**2 * math.log(4.0 / (math.pi * ratio)), 1.0)
    age = guess if 1.0 <= guess <= far + 1.0 else far
    target = math.log(ratio)
    for _ in range(_NEWTON_STEPS):
        value = 0.0
        slope = 0.0
        for n in range(_TERMS):
            k = 2 * n + 1
            sign = 1.0 if n % 2 == 0 else -1.0
            term = math.exp(-(k * k) * math.pi**2 * age / 4.0)
            value += sign * 4.0 / (k * math.pi) * term
            slope -= sign * k * math.pi * term
            if term < 1e-17:
                break
        mismatch = math.log(value) - target
        age = max(age - mismatch * value / slope, 1.0)
        if abs(mismatch) <= _LAST_STEP:
            break
    return age


@njit(cache=True, error_model="numpy")
def age_at_deficit(deficit, first_term, guess):
    """The drainage age ``D t / h**2`` whose deficit ``1 - p_bed / p_ref`` of
    (63) is ``deficit``, in (0, 1): the inverse of :func:`deficit_at_age`.

    ``guess`` is an age near the answer (0 for none: the asymptotic forms give
    the start); from a near one, Newton takes one or two steps. Above an age of
    about 2 the deficit is within 1e-3 of 1, and the age it gives is only as
    precise as ``p_bed / p_ref`` is (to round-off of the reference). With
    ``first_term`` the approximation jumps from ``1 - 2 erfc(0.5)`` to 0 at
    xi = 0.5; a deficit in that gap gives the age of xi = 0.5, 1.

    Examples
    --------
    >>> for age in (1e-3, 0.01, 1.0, 2.0):
    ...     back = age_at_deficit(deficit_at_age(age, False), False, 0.0)
    ...     print(age, abs(back / age - 1.0) < 1e-13)
    0.001 True
    0.01 True
    1.0 True
    2.0 True
    """
    xi_guess = 0.5 / math.sqrt(guess) if guess > 0.0 else 0.0
    if first_term:
        if deficit >= _FIRST_TERM_DEFICIT:
            return 1.0
        xi = _xi_at_erfc_deficit(deficit, 1, xi_guess)
    elif deficit > _DEFICIT_AT_SWITCH:
        return _age_at_eigen_ratio(1.0 - deficit, guess)
    else:
        xi = _xi_at_erfc_deficit(deficit, _TERMS, xi_guess)
    return 0.25 / (xi * xi)


@njit(cache=True, inline="always", error_model="numpy")
def mixed_age(age, fraction, first_term):
    """The drainage age of a cell whose transported age is ``age`` and whose
    transported deficit is the fraction ``fraction`` of its reference.

    Both are mass-averaged, but only the deficit ``p_ref - p_bed`` mixes like
    pressure (59): the age stays where its deficit agrees with ``fraction`` to
    round-off (a single parcel, however it thins) or both are immaterial, and
    becomes the age of ``fraction`` elsewhere
    (``docs/decisions/drainage-age-mixing.md``).

    Examples
    --------
    >>> mixed_age(0.01, deficit_at_age(0.01, False), False)
    0.01
    >>> round(mixed_age(10.0, 1e-3, False), 4)  # a drained film mixed in
    0.0413
    """
    target = min(max(fraction, _DEFICIT_FLOOR), _LARGEST_DEFICIT)
    if not first_term and age > 0.0 and target <= _DEFICIT_AT_SWITCH:
        xi = 0.5 / math.sqrt(age)
        if xi >= _SERIES_SWITCH:
            # The check's evaluation (the sum of deficit_at_age, in the same
            # order, with its slope) is Newton's first.
            value, slope = _erfc_deficit_and_slope(xi, _TERMS)
            value = min(max(value, 0.0), 1.0)
            if abs(value - fraction) <= _MIXING_TOLERANCE * fraction + _DEFICIT_FLOOR:
                return age
            far = _erfc_far(target)
            if xi > far or value <= 0.0:
                xi = far
                value, slope = _erfc_deficit_and_slope(xi, _TERMS)
            xi = _erfc_newton(target, _TERMS, xi, value, slope, far, _MIXED_LAST_STEP)
            return 0.25 / (xi * xi)
    deficit = deficit_at_age(age, first_term)
    if abs(deficit - fraction) <= _MIXING_TOLERANCE * fraction + _DEFICIT_FLOOR:
        return age
    return age_at_deficit(target, first_term, age)


@njit(cache=True, inline="always", error_model="numpy")
def settle_drainage(scalars, r, c, undrained, increment, first_term):
    """The drainage age and deficit of cell ``(r, c)`` after a stage's
    transport, in place.

    ``scalars`` holds the reference ``p_ref`` (or ``lambda_ref``) after its
    clip, the age and the deficit ``p_ref - p_bed``, each as transported;
    ``undrained`` is the reference before the clip. The age is made to agree
    with the deficit (:func:`mixed_age`); the clip keeps the drained fraction.
    ``increment`` > 0 (``D dt / h**2``, in the stage that ends a step) ages the
    cell by (63), and the deficit follows.
    """
    reference = scalars[0, r, c]
    age = scalars[1, r, c]
    deficit = scalars[2, r, c]
    if undrained > 0.0:
        fraction = min(max(deficit / undrained, 0.0), 1.0)
        age = mixed_age(age, fraction, first_term)
        if reference != undrained:
            deficit = reference * fraction
    if increment > 0.0:
        age += increment
        deficit = reference * deficit_at_age(age, first_term)
    scalars[1, r, c] = age
    scalars[2, r, c] = deficit


@njit(cache=True, inline="always", error_model="numpy")
def pore_pressure_ratio(
    scalars, r, c, thickness, g0, pressure_mode, density, first_term
):
    """lambda = p_bed / sigma_0 in [0, 1] from the transported scalars.

    ``scalars[0]`` is the undrained pore pressure (``pressure_mode``) or ratio;
    ``scalars[1]`` and ``scalars[2]``, if present, the drainage age and the
    deficit ``p_ref - p_bed``.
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
def drained_fraction(ages, first_term, deficit=False):
    """``p_bed / p_ref`` of (63) for an array of drainage ages; with
    ``deficit``, ``1 - p_bed / p_ref`` to round-off relative to itself
    (:func:`deficit_at_age`).

    Examples
    --------
    >>> import numpy as np
    >>> drained_fraction(np.array([0.0, 1.0 / 16.0]), False).round(4)
    array([1.    , 0.9906])
    >>> drained_fraction(np.array([0.0, 1.0 / 16.0]), False, True).round(4)
    array([0.    , 0.0094])
    """
    out = np.empty(ages.shape)
    for i in range(ages.size):
        if deficit:
            out[i] = deficit_at_age(ages[i], first_term)
        else:
            out[i] = ratio_at_age(ages[i], first_term)
    return out


@njit(cache=True, parallel=True, error_model="numpy")
def drain_at_rest(state, kinds, cos_theta, diffusivity, dt, region, first_term):
    """Advance the drainage age (and the deficit) of every wet core cell of a
    deposit at rest by ``dt`` in one step: (63) is exact in time, and a deposit
    at rest stays at rest while its pore pressure falls."""
    thickness = state.thickness
    reference, age, deficit = state.scalars[0], state.scalars[1], state.scalars[2]
    r0, r1, c0, c1 = region
    for r in prange(r0, r1):
        for c in range(c0, c1):
            h = thickness[r, c]
            if kinds[r, c] == CORE and h > 0.0:
                older = aged(age[r, c], diffusivity, dt, cos_theta[r, c] * h)
                age[r, c] = older
                deficit[r, c] = reference[r, c] * deficit_at_age(older, first_term)
