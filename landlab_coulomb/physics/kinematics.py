"""Tangency to the bed: the along-bed speed, and the running maxima that use it.

The velocity is tangent to the bed, so its vertical component is ``u . grad b``
and the along-bed speed is ``|V| = sqrt(|u|^2 + (u . grad b)^2)``
(``docs/theory.md``). The running maxima take ``grad b`` as the limited
one-sided bed difference, the bed slope the reconstruction sees: the centred
difference across a cliff is the cliff's height over two cells, which turned a
10 m/s horizontal speed at its top into 78 m/s
(``docs/decisions/max-speed-slope.md``).
"""

import numpy as np
from numba import njit, prange

from ..fv.reconstruction import minmod
from ..raster.neighbours import CORE, has_bed
from ..raster.wet_region import columns_of


@njit(cache=True, inline="always", error_model="numpy")
def along_bed_speed(u, v, slope_x, slope_y):
    """``|V|`` of the horizontal velocity ``(u, v)`` on a bed of gradient
    ``(slope_x, slope_y)``; scalars, or arrays when called from Python.

    Examples
    --------
    >>> along_bed_speed(3.0, 0.0, 4.0 / 3.0, 0.0)
    5.0
    """
    vertical = u * slope_x + v * slope_y
    return np.sqrt(u * u + v * v + vertical * vertical)


@njit(cache=True, inline="always", error_model="numpy")
def limited_bed_slope(bed, kinds, r, c, dr, dc, spacing):
    """The bed slope at ``(r, c)`` along ``(dr, dc)``: the minmod of the two
    one-sided differences, the one there is beside a closed or missing node,
    zero with neither.

    Examples
    --------
    >>> import numpy as np
    >>> bed = np.array([[0.0, 0.0, 30.0, 30.0]])
    >>> kinds = np.zeros((1, 4), dtype=np.int8)
    >>> limited_bed_slope(bed, kinds, 0, 1, 0, 1, 0.25)  # at the cliff's foot
    0.0
    >>> limited_bed_slope(np.array([[0.0, 1.0, 2.0]]), kinds, 0, 1, 0, 1, 0.5)
    2.0
    """
    back = has_bed(kinds, r - dr, c - dc)
    ahead = has_bed(kinds, r + dr, c + dc)
    if back and ahead:
        return (
            minmod(bed[r, c] - bed[r - dr, c - dc], bed[r + dr, c + dc] - bed[r, c])
            / spacing
        )
    if ahead:
        return (bed[r + dr, c + dc] - bed[r, c]) / spacing
    if back:
        return (bed[r, c] - bed[r - dr, c - dc]) / spacing
    return 0.0


@njit(cache=True, parallel=True, error_model="numpy")
def record_maxima(state, bed, kinds, dx, dy, region, spans, maxima):
    """Raise the running maxima of thickness and along-bed speed (with the
    :func:`limited_bed_slope`) on the region's core cells within the row
    ``spans``."""
    # Unpacked before the parallel loop: numba loses writes made through a
    # tuple's arrays inside prange (docs/decisions/named-state.md).
    thickness, u, v = state.thickness, state.x_velocity, state.y_velocity
    max_thickness, max_speed = maxima
    r0, r1, c0, c1 = region
    for r in prange(r0, r1):
        first, stop = columns_of(spans, r, c0, c1)
        for c in range(first, stop):
            if kinds[r, c] != CORE:
                continue
            h = thickness[r, c]
            if h > max_thickness[r, c]:
                max_thickness[r, c] = h
            if u[r, c] == 0.0 and v[r, c] == 0.0:
                continue
            speed = along_bed_speed(
                u[r, c], v[r, c],
                limited_bed_slope(bed, kinds, r, c, 0, 1, dx),
                limited_bed_slope(bed, kinds, r, c, 1, 0, dy),
            )  # fmt: skip
            if speed > max_speed[r, c]:
                max_speed[r, c] = speed
