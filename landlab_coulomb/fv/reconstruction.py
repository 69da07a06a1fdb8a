"""Limited slopes for the MUSCL reconstruction.

Slopes are stored as differences per cell (face value = cell value +/- slope/2).
Across a closed or open neighbour every difference is zero. Across a dry
neighbour the free-surface difference is replaced by the bed difference, so a
thin layer on a steep bed is reconstructed parallel to the bed instead of as a
false cliff (``docs/decisions/bed-parallel-reconstruction.md``); a dry cell is
flat inside (``docs/decisions/dry-cell-flat-inside.md``).
"""

from numba import njit

from ..raster.neighbours import OPEN, flow_neighbour, has_bed, is_wet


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
def _free_surface_difference(r, c, rn, cn, thickness, bed, dry_thickness):
    """Free-surface difference to a neighbour; the bed difference if either is dry."""
    if is_wet(thickness[r, c], dry_thickness) and is_wet(
        thickness[rn, cn], dry_thickness
    ):
        return (bed[rn, cn] + thickness[rn, cn]) - (bed[r, c] + thickness[r, c])
    return bed[rn, cn] - bed[r, c]


@njit(cache=True, inline="always", error_model="numpy")
def _is_open(kinds, r, c):
    """Whether node ``(r, c)`` exists and is open."""
    return has_bed(kinds, r, c) and kinds[r, c] == OPEN


@njit(cache=True, inline="always", error_model="numpy")
def _limited(values, r, c, rm, cm, rp, cp, use_m, use_p):
    centre = values[r, c]
    back = centre - values[rm, cm] if use_m else 0.0
    ahead = values[rp, cp] - centre if use_p else 0.0
    return minmod(back, ahead)


@njit(cache=True, inline="always", error_model="numpy")
def zero_slopes(slope_h, slope_eta, slope_u, slope_v, slope_s, direction, r, c):
    """No slope of any quantity along ``direction`` in cell ``(r, c)``.

    The arrays of a :class:`~landlab_coulomb.state.Slopes` come one by one:
    numba loses writes made through a tuple's arrays inside a parallel loop
    (``docs/decisions/named-state.md``).
    """
    slope_h[direction, r, c] = 0.0
    slope_eta[direction, r, c] = 0.0
    slope_u[direction, r, c] = 0.0
    slope_v[direction, r, c] = 0.0
    for k in range(slope_s.shape[1]):
        slope_s[direction, k, r, c] = 0.0


@njit(cache=True, inline="always", error_model="numpy")
def cell_slopes(
    thickness, u, v, scalars, bed, kinds, dry_thickness, direction, r, c,
    slope_h, slope_eta, slope_u, slope_v, slope_s,
):  # fmt: skip
    """Limited slopes of every reconstructed quantity of cell ``(r, c)`` along
    ``direction`` (0: x, 1: y), from the arrays of a
    :class:`~landlab_coulomb.state.FlowState` into those of :func:`zero_slopes`."""
    dr = direction
    dc = 1 - direction
    rm, cm = r - dr, c - dc
    rp, cp = r + dr, c + dc
    use_m = flow_neighbour(kinds, rm, cm)
    use_p = flow_neighbour(kinds, rp, cp)
    if not is_wet(thickness[r, c], dry_thickness):
        zero_slopes(slope_h, slope_eta, slope_u, slope_v, slope_s, direction, r, c)
        return
    back = (
        -_free_surface_difference(r, c, rm, cm, thickness, bed, dry_thickness)
        if use_m
        else 0.0
    )
    ahead = (
        _free_surface_difference(r, c, rp, cp, thickness, bed, dry_thickness)
        if use_p
        else 0.0
    )
    # The outflow ghost beyond an open neighbour continues the free surface
    # from the wet side opposite (docs/decisions/open-edges.md).
    if _is_open(kinds, rm, cm) and use_p and is_wet(thickness[rp, cp], dry_thickness):
        back = ahead
    if _is_open(kinds, rp, cp) and use_m and is_wet(thickness[rm, cm], dry_thickness):
        ahead = back
    slope_eta[direction, r, c] = minmod(back, ahead)
    slope_h[direction, r, c] = _limited(thickness, r, c, rm, cm, rp, cp, use_m, use_p)
    # A dry neighbour's velocity and scalars are no data: using them as zeros
    # would create new extrema at the front.
    wet_m = use_m and is_wet(thickness[rm, cm], dry_thickness)
    wet_p = use_p and is_wet(thickness[rp, cp], dry_thickness)
    slope_u[direction, r, c] = _limited(u, r, c, rm, cm, rp, cp, wet_m, wet_p)
    slope_v[direction, r, c] = _limited(v, r, c, rm, cm, rp, cp, wet_m, wet_p)
    for k in range(scalars.shape[0]):
        slope_s[direction, k, r, c] = _limited(
            scalars[k], r, c, rm, cm, rp, cp, wet_m, wet_p
        )
