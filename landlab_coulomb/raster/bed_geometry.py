"""Bed gradient, Hessian and ``cos(theta)`` at nodes (``docs/theory.md``)."""

import math

import numpy as np
from numba import njit, prange

from .neighbours import CLOSED, has_bed
from .wet_region import columns_of

# Relative size below which a second difference of elevations is round-off.
_PLANE_ROUND_OFF = 64.0 * np.finfo(np.float64).eps


@njit(cache=True, inline="always", error_model="numpy")
def _derivative(bed, kinds, r, c, dr, dc, spacing):
    """First and second differences along one axis, never reading closed nodes."""
    back = has_bed(kinds, r - dr, c - dc)
    ahead = has_bed(kinds, r + dr, c + dc)
    centre = bed[r, c]
    if back and ahead:
        lo = bed[r - dr, c - dc]
        hi = bed[r + dr, c + dc]
        second = (hi - 2.0 * centre) + lo
        # On a plane the second difference is round-off of the elevations: snap
        # it to zero so that curvature=True is exactly curvature=False there.
        if abs(second) <= _PLANE_ROUND_OFF * max(abs(lo), abs(hi)):
            second = 0.0
        return 0.5 * (hi - lo) / spacing, second / spacing**2
    if ahead:
        return (bed[r + dr, c + dc] - centre) / spacing, 0.0
    if back:
        return (centre - bed[r - dr, c - dc]) / spacing, 0.0
    return 0.0, 0.0


@njit(cache=True, inline="always", error_model="numpy")
def cos_slope(slope_x, slope_y):
    """``cos(theta) = (1 + |grad b|^2)^(-1/2)``: bed-normal over vertical thickness.

    Examples
    --------
    >>> round(cos_slope(1.0, 0.0) ** 2, 12)
    0.5
    """
    return 1.0 / math.sqrt(1.0 + (slope_x * slope_x + slope_y * slope_y))


@njit(cache=True, inline="always", error_model="numpy")
def face_normal_metric(slope_normal, cos_theta):
    """``n^T G^-1 n = 1 - cos^2(theta) (n . grad b)^2``: the inverse bed metric
    ``G^-1 = I - cos^2(theta) grad(b) grad(b)^T`` in a face's normal direction
    ``n`` (``slope_normal = n . grad b``).

    Examples
    --------
    >>> round(face_normal_metric(3.0**-0.5, 0.75**0.5), 12)  # 30 degree fall line
    0.75
    """
    return 1.0 - cos_theta * cos_theta * slope_normal * slope_normal


@njit(cache=True, inline="always", error_model="numpy")
def face_cross_metric(slope_normal, slope_tangent, cos_theta):
    """``t^T G^-1 n = -cos^2(theta) (n . grad b)(t . grad b)``: the inverse bed
    metric between a face's normal ``n`` and its tangent ``t``.

    Examples
    --------
    >>> round(face_cross_metric(0.5, 0.5, 0.8), 12)
    -0.16
    """
    return -cos_theta * cos_theta * slope_normal * slope_tangent


@njit(cache=True, parallel=True, error_model="numpy")
def bed_geometry(bed, kinds, dx, dy, region, spans, geometry):
    """Bed gradient, Hessian and ``cos(theta)`` on the region's nodes within
    the row ``spans`` (:func:`~landlab_coulomb.raster.wet_region.row_spans`).

    Centred differences; one-sided beside a closed node (closed nodes often hold
    NODATA elevations, so they are never read), zero if both sides are closed.
    ``geometry`` is a :class:`~landlab_coulomb.state.BedGeometry`, written in
    place.
    """
    r0, r1, c0, c1 = region
    # Unpacked before the parallel loop: numba loses writes made through a
    # tuple's arrays inside prange (docs/decisions/named-state.md).
    bed_dx, bed_dy = geometry.slope_x, geometry.slope_y
    bed_dxx, bed_dyy, bed_dxy = (
        geometry.curvature_xx,
        geometry.curvature_yy,
        geometry.curvature_xy,
    )
    cos_theta = geometry.cos_theta
    for r in prange(r0, r1):
        first, stop = columns_of(spans, r, c0, c1)
        for c in range(first, stop):
            if kinds[r, c] == CLOSED:
                bed_dx[r, c] = bed_dy[r, c] = 0.0
                bed_dxx[r, c] = bed_dyy[r, c] = bed_dxy[r, c] = 0.0
                cos_theta[r, c] = 1.0
                continue
            gx, gxx = _derivative(bed, kinds, r, c, 0, 1, dx)
            gy, gyy = _derivative(bed, kinds, r, c, 1, 0, dy)
            bed_dx[r, c] = gx
            bed_dy[r, c] = gy
            bed_dxx[r, c] = gxx
            bed_dyy[r, c] = gyy
            cross = 0.0
            if (
                has_bed(kinds, r + 1, c + 1)
                and has_bed(kinds, r + 1, c - 1)
                and has_bed(kinds, r - 1, c + 1)
                and has_bed(kinds, r - 1, c - 1)
            ):
                ne, nw = bed[r + 1, c + 1], bed[r + 1, c - 1]
                se, sw = bed[r - 1, c + 1], bed[r - 1, c - 1]
                cross = (ne - nw) - (se - sw)
                # Round-off of a plane's elevations, as for the second differences.
                scale = max(max(abs(ne), abs(nw)), max(abs(se), abs(sw)))
                if abs(cross) <= _PLANE_ROUND_OFF * scale:
                    cross = 0.0
                cross /= 4.0 * dx * dy
            bed_dxy[r, c] = cross
            cos_theta[r, c] = cos_slope(gx, gy)
