"""Node kinds, looped-boundary twins, bed derivatives and the wet bounding box."""

import math

import numpy as np
from landlab import NodeStatus
from numba import njit, prange

from . import CLOSED, CORE, GHOST, OPEN


def node_kinds(status_at_node, shape):
    """Classify nodes as CORE, OPEN, CLOSED or GHOST (looped) on a (rows, cols) array.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4))
    >>> grid.status_at_node[grid.nodes_at_left_edge] = grid.BC_NODE_IS_CLOSED
    >>> node_kinds(grid.status_at_node, grid.shape)
    array([[2, 1, 1, 1],
           [2, 0, 0, 1],
           [2, 1, 1, 1]], dtype=int8)
    """
    status = np.asarray(status_at_node).reshape(shape)
    kinds = np.full(shape, CLOSED, dtype=np.int8)
    kinds[status == NodeStatus.CORE] = CORE
    kinds[status == NodeStatus.FIXED_VALUE] = OPEN
    kinds[status == NodeStatus.FIXED_GRADIENT] = OPEN
    kinds[status == NodeStatus.LOOPED] = GHOST
    return kinds


def looped_twins(kinds):
    """Flat indices ``(ghost, twin)`` pairing each looped node with its core twin.

    Landlab's looped perimeter nodes are copies of the core rows and columns at the
    opposite side: column 0 mirrors column ``ncols - 2`` and column ``ncols - 1``
    mirrors column 1 (likewise for rows), so the period is ``n - 2`` cells.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((4, 5))
    >>> grid.set_looped_boundaries(False, True)
    >>> ghost, twin = looped_twins(node_kinds(grid.status_at_node, grid.shape))
    >>> [(int(g), int(t)) for g, t in zip(ghost, twin)][:2]
    [(5, 8), (9, 6)]
    """
    nrows, ncols = kinds.shape
    rows, cols = np.nonzero(kinds == GHOST)
    looped_x = np.any(kinds[1:-1, 0] == GHOST) if nrows > 2 else False
    looped_y = np.any(kinds[0, 1:-1] == GHOST) if ncols > 2 else False
    twin_rows = rows.copy()
    twin_cols = cols.copy()
    if looped_x:
        twin_cols[cols == 0] = ncols - 2
        twin_cols[cols == ncols - 1] = 1
    if looped_y:
        twin_rows[rows == 0] = nrows - 2
        twin_rows[rows == nrows - 1] = 1
    ghost = rows * ncols + cols
    twin = twin_rows * ncols + twin_cols
    is_copy = ghost != twin
    return ghost[is_copy].astype(np.int64), twin[is_copy].astype(np.int64)


@njit(cache=True, error_model="numpy")
def copy_to_ghosts(array2d, ghost, twin):
    """Overwrite looped ghost nodes with their twins' values (in place)."""
    flat = array2d.reshape(-1)
    for k in range(ghost.size):
        flat[ghost[k]] = flat[twin[k]]


# Relative size below which a second difference of elevations is round-off.
_PLANE_ROUND_OFF = 64.0 * np.finfo(np.float64).eps


@njit(cache=True, inline="always", error_model="numpy")
def _usable(r, c, kinds):
    nrows, ncols = kinds.shape
    return 0 <= r < nrows and 0 <= c < ncols and kinds[r, c] != CLOSED


@njit(cache=True, inline="always", error_model="numpy")
def _derivative(bed, kinds, r, c, dr, dc, spacing):
    """First and second differences along one axis, never reading closed nodes."""
    back = _usable(r - dr, c - dc, kinds)
    ahead = _usable(r + dr, c + dc, kinds)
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


@njit(cache=True, parallel=True, error_model="numpy")
def bed_geometry(bed, kinds, dx, dy, region, geom):
    """Bed gradient, Hessian and ``cos(theta) = (1 + |grad b|^2)^(-1/2)`` at nodes.

    Centred differences; one-sided beside a closed node (closed nodes often hold
    NODATA elevations, so they are never read), zero if both sides are closed.
    ``geom`` receives ``(b_x, b_y, b_xx, b_yy, b_xy, cos_theta)``.
    """
    r0, r1, c0, c1 = region
    bed_dx, bed_dy, bed_dxx, bed_dyy, bed_dxy, cos_theta = geom
    for r in prange(r0, r1):
        for c in range(c0, c1):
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
                _usable(r + 1, c + 1, kinds)
                and _usable(r + 1, c - 1, kinds)
                and _usable(r - 1, c + 1, kinds)
                and _usable(r - 1, c - 1, kinds)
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
            cos_theta[r, c] = 1.0 / math.sqrt(1.0 + (gx * gx + gy * gy))


@njit(cache=True, parallel=True, error_model="numpy")
def wet_bounding_box(thickness, kinds, row_lo, row_hi, col_lo, col_hi):
    """Bounding box ``(r0, r1, c0, c1)`` of core/ghost nodes with thickness > 0.

    Only rows ``[row_lo, row_hi)`` and columns ``[col_lo, col_hi)`` are searched.
    Returns ``(0, 0, 0, 0)`` when nothing is wet.
    """
    n = row_hi - row_lo
    first = np.full(n, col_hi, dtype=np.int64)
    last = np.full(n, -1, dtype=np.int64)
    for k in prange(n):
        r = row_lo + k
        for c in range(col_lo, col_hi):
            if thickness[r, c] > 0.0 and (kinds[r, c] == CORE or kinds[r, c] == GHOST):
                if first[k] == col_hi:
                    first[k] = c
                last[k] = c
    r0 = -1
    r1 = -1
    c0 = col_hi
    c1 = -1
    for k in range(n):
        if last[k] >= 0:
            if r0 < 0:
                r0 = row_lo + k
            r1 = row_lo + k
            c0 = min(c0, first[k])
            c1 = max(c1, last[k])
    if r0 < 0:
        return 0, 0, 0, 0
    return r0, r1 + 1, c0, c1 + 1
