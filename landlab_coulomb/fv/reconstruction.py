"""Limited slopes for the MUSCL reconstruction, and the per-cell static gravity.

Slopes are stored as differences per cell (face value = cell value +/- slope/2).
Across a closed or open neighbour every difference is zero. Across a dry
neighbour the free-surface difference is replaced by the bed difference, so a thin
layer on a steep bed is reconstructed parallel to the bed instead of as a false
cliff (DESIGN section 3, "reconstruction on steep, thin layers").
"""

import math

import numpy as np
from numba import njit, prange

from . import CLOSED, CORE, OPEN
from .pore_pressure import ratio_at_age


@njit(cache=True, inline="always", error_model="numpy")
def minmod(a, b):
    """The smaller-magnitude argument if both have the same sign, else zero.

    Examples
    --------
    >>> minmod(1.0, 3.0), minmod(-2.0, -0.5), minmod(1.0, -1.0)
    (1.0, -0.5, 0.0)
    """
    if a * b <= 0.0:
        return 0.0
    if a > 0.0:
        return min(a, b)
    return max(a, b)


@njit(cache=True, inline="always", error_model="numpy")
def _neighbour_usable(r, c, kinds):
    nrows, ncols = kinds.shape
    if r < 0 or r >= nrows or c < 0 or c >= ncols:
        return False
    kind = kinds[r, c]
    return kind != CLOSED and kind != OPEN


@njit(cache=True, inline="always", error_model="numpy")
def _eta_difference(r, c, rn, cn, thickness, bed, dry_thickness):
    """Free-surface difference to a neighbour; the bed difference if either is dry."""
    if thickness[r, c] > dry_thickness and thickness[rn, cn] > dry_thickness:
        return (bed[rn, cn] + thickness[rn, cn]) - (bed[r, c] + thickness[r, c])
    return bed[rn, cn] - bed[r, c]


@njit(cache=True, inline="always", error_model="numpy")
def _limited(values, r, c, rm, cm, rp, cp, use_m, use_p):
    centre = values[r, c]
    back = centre - values[rm, cm] if use_m else 0.0
    ahead = values[rp, cp] - centre if use_p else 0.0
    return minmod(back, ahead)


@njit(cache=True, inline="always", error_model="numpy")
def _zero_slopes(direction, r, c, slope_h, slope_eta, slope_u, slope_v, slope_s):
    slope_h[direction, r, c] = 0.0
    slope_eta[direction, r, c] = 0.0
    slope_u[direction, r, c] = 0.0
    slope_v[direction, r, c] = 0.0
    for k in range(slope_s.shape[1]):
        slope_s[direction, k, r, c] = 0.0


@njit(cache=True, inline="always", error_model="numpy")
def _slopes_one_cell(
    r,
    c,
    dr,
    dc,
    direction,
    thickness,
    u,
    v,
    scalars,
    bed,
    kinds,
    dry_thickness,
    slope_h,
    slope_eta,
    slope_u,
    slope_v,
    slope_s,
):
    rm, cm = r - dr, c - dc
    rp, cp = r + dr, c + dc
    use_m = _neighbour_usable(rm, cm, kinds)
    use_p = _neighbour_usable(rp, cp, kinds)
    if thickness[r, c] <= dry_thickness:
        # A dry cell is flat inside: its faces keep its own bed elevation, so a
        # dry bank above a lake never dips below the shoreline (lake at rest).
        _zero_slopes(direction, r, c, slope_h, slope_eta, slope_u, slope_v, slope_s)
        return
    back = (
        -_eta_difference(r, c, rm, cm, thickness, bed, dry_thickness) if use_m else 0.0
    )
    ahead = (
        _eta_difference(r, c, rp, cp, thickness, bed, dry_thickness) if use_p else 0.0
    )
    slope_eta[direction, r, c] = minmod(back, ahead)
    slope_h[direction, r, c] = _limited(thickness, r, c, rm, cm, rp, cp, use_m, use_p)
    # A dry neighbour's velocity and scalars are no data: using them as zeros
    # would create new extrema at the front.
    wet_m = use_m and thickness[rm, cm] > dry_thickness
    wet_p = use_p and thickness[rp, cp] > dry_thickness
    slope_u[direction, r, c] = _limited(u, r, c, rm, cm, rp, cp, wet_m, wet_p)
    slope_v[direction, r, c] = _limited(v, r, c, rm, cm, rp, cp, wet_m, wet_p)
    for k in range(scalars.shape[0]):
        slope_s[direction, k, r, c] = _limited(
            scalars[k], r, c, rm, cm, rp, cp, wet_m, wet_p
        )


@njit(cache=True, inline="always", error_model="numpy")
def pore_pressure_ratio(
    scalars, r, c, thickness, g0, pressure_mode, density, first_term
):
    """lambda = p_bed / sigma_0 in [0, 1] from the transported scalars.

    ``scalars[0]`` is the undrained pore pressure (``pressure_mode``) or ratio;
    ``scalars[1]``, if present, the drainage age of :mod:`.pore_pressure`.
    """
    ns = scalars.shape[0]
    if ns == 0:
        return 0.0
    ratio = scalars[0, r, c]
    if pressure_mode:
        h = thickness[r, c]
        ratio = ratio / (density * g0 * h) if h > 0.0 else 0.0
    if ns > 1:
        ratio *= ratio_at_age(scalars[1, r, c], first_term)
    return min(max(ratio, 0.0), 1.0)


@njit(cache=True, parallel=True, error_model="numpy")
def compute_slopes(
    state, bed, kinds, bed_dx, bed_dy, tan_bed_friction, k_passive, pressure_mode,
    density, first_term, gravity, denominator_floor, dry_thickness, dx, dy, region,
    slope_h, slope_eta, slope_u, slope_v, slope_s, static_gravity, ratio, coulomb,
):  # fmt: skip
    """Limited slopes, the static gravity ``g_0``, ``lambda`` and the Coulomb
    coefficient on the region.

    ``g_0 = g / (1 + grad(b) . grad(eta))`` is the static basal normal stress per
    unit mass and vertical thickness (DESIGN section 2), with its denominator
    floored at ``denominator_floor``. ``coulomb = (1 - lambda) tan(phi_bed)``, with
    the pore-pressure ratio ``lambda = p_bed / sigma_0`` in [0, 1], is the
    effective-stress friction coefficient of (31a).

    Returns the largest ``(|u| + a)/dx + (|v| + a)/dy`` over the core cells,
    ``a = sqrt(k_eff g_0 H)`` with ``k_eff = 1 + (k_pass - 1) (1 - lambda)``
    (``k_passive`` is 1 for hydrostatic earth pressure): a stable explicit step
    is ``cfl / rate``.
    """
    thickness, u, v, scalars = state
    r0, r1, c0, c1 = region
    rates = np.zeros(max(r1 - r0, 1))
    for r in prange(r0, r1):
        for c in range(c0, c1):
            kind = kinds[r, c]
            if kind == CLOSED or kind == OPEN:
                for d in range(2):
                    _zero_slopes(d, r, c, slope_h, slope_eta, slope_u, slope_v, slope_s)
                static_gravity[r, c] = gravity
                ratio[r, c] = 0.0
                coulomb[r, c] = 0.0
                continue
            for direction in range(2):
                _slopes_one_cell(
                    r, c, direction, 1 - direction, direction, thickness, u, v,
                    scalars, bed, kinds, dry_thickness, slope_h, slope_eta, slope_u,
                    slope_v, slope_s,
                )  # fmt: skip
            h = thickness[r, c]
            if h > dry_thickness:
                tilt_x = bed_dx[r, c] * slope_eta[0, r, c] / dx
                tilt_y = bed_dy[r, c] * slope_eta[1, r, c] / dy
            else:
                # Mass arriving in a dry cell is taken as parallel to the bed.
                tilt_x = bed_dx[r, c] * bed_dx[r, c]
                tilt_y = bed_dy[r, c] * bed_dy[r, c]
            denominator = max(1.0 + (tilt_x + tilt_y), denominator_floor)
            g0 = gravity / denominator
            static_gravity[r, c] = g0
            lam = pore_pressure_ratio(
                scalars, r, c, thickness, g0, pressure_mode, density, first_term
            )
            ratio[r, c] = lam
            coulomb[r, c] = (1.0 - lam) * tan_bed_friction[r, c]
            if kind == CORE and h > 0.0:
                wave = 1.0 + (k_passive[r, c] - 1.0) * (1.0 - lam)
                a = math.sqrt(wave * g0 * h)
                rate = (abs(u[r, c]) + a) / dx + (abs(v[r, c]) + a) / dy
                rates[r - r0] = max(rates[r - r0], rate)
    return rates.max()
