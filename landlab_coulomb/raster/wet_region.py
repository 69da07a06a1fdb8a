"""The region a sub-step works on: the wet bounding box, grown by a margin.

A region is ``(r0, r1, c0, c1)``: rows ``r0:r1`` and columns ``c0:c1``; an empty
one has ``r1 <= r0``. Cost follows the flow because every kernel works on the
region only (``docs/decisions/wet-region-box.md``).
"""

import numpy as np
from numba import njit, prange

from .neighbours import carries_flow

#: Cells added around the wet box each sub-step: two RK stages move mass at most
#: one cell each.
MARGIN = 2

EMPTY = (0, 0, 0, 0)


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
            if thickness[r, c] > 0.0 and carries_flow(kinds[r, c]):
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


@njit(cache=True, error_model="numpy")
def row_spans(thickness, kinds, region, margin, spans):
    """The columns of each row within ``margin`` cells (Chebyshev distance) of
    a wet cell of the region: ``spans[r] = (first, stop)``, in place.

    A row with none, and every row outside the region, gets ``(ncols, 0)``, so
    that the union of two spans is their elementwise min and max. The kernels
    of a sub-step work on these columns of their rows rather than on the
    whole region, so that a flow diagonal to the raster costs what it would
    aligned with it (``docs/decisions/wet-row-spans.md``).

    Examples
    --------
    >>> import numpy as np
    >>> h = np.zeros((5, 6))
    >>> h[2, 1] = h[3, 4] = 1.0
    >>> kinds = np.zeros((5, 6), dtype=np.int8)  # all core
    >>> spans = np.empty((5, 2), dtype=np.int64)
    >>> row_spans(h, kinds, (0, 5, 0, 6), 1, spans)
    >>> spans.tolist()
    [[6, 0], [0, 3], [0, 6], [0, 6], [3, 6]]
    """
    nrows, ncols = thickness.shape
    r0, r1, c0, c1 = region
    first = np.full(nrows, ncols, dtype=np.int64)
    last = np.full(nrows, -1, dtype=np.int64)
    for r in range(r0, r1):
        for c in range(c0, c1):
            if thickness[r, c] > 0.0 and carries_flow(kinds[r, c]):
                if first[r] == ncols:
                    first[r] = c
                last[r] = c
    for r in range(nrows):
        spans[r, 0], spans[r, 1] = ncols, 0
        if r < r0 or r >= r1:
            continue
        for near in range(max(r - margin, r0), min(r + margin + 1, r1)):
            if last[near] >= 0:
                spans[r, 0] = min(spans[r, 0], max(first[near] - margin, c0))
                spans[r, 1] = max(spans[r, 1], min(last[near] + margin + 1, c1))


@njit(cache=True, inline="always", error_model="numpy")
def columns_of(spans, r, c0, c1):
    """``range`` bounds of row ``r``'s span within columns ``c0:c1``."""
    return max(c0, spans[r, 0]), min(c1, spans[r, 1])


def all_columns(shape):
    """Spans of every column of every row (for :func:`row_spans`' users)."""
    spans = np.zeros((shape[0], 2), dtype=np.int64)
    spans[:, 1] = shape[1]
    return spans


def is_empty(region):
    """Whether a region holds no cell.

    Examples
    --------
    >>> is_empty((0, 0, 0, 0)), is_empty((1, 3, 0, 2))
    (True, False)
    """
    return region[1] <= region[0]


def grown(region, shape, by=1):
    """The region grown by ``by`` cells on every side, within the raster.

    Examples
    --------
    >>> grown((1, 3, 0, 2), (4, 4))
    (0, 4, 0, 3)
    """
    r0, r1, c0, c1 = region
    nrows, ncols = shape
    return max(r0 - by, 0), min(r1 + by, nrows), max(c0 - by, 0), min(c1 + by, ncols)


def update_region(box, shape, looped):
    """Cells updated in a sub-step: the wet box plus :data:`MARGIN`, the whole
    raster if it is looped, nothing if nothing is wet.

    Examples
    --------
    >>> update_region((4, 5, 4, 6), (10, 10), looped=False)
    (2, 7, 2, 8)
    >>> update_region((0, 0, 0, 0), (10, 10), looped=True)
    (0, 0, 0, 0)
    """
    if is_empty(box):
        return EMPTY
    if looped:
        return 0, shape[0], 0, shape[1]
    return grown(box, shape, MARGIN)


def face_regions(region):
    """The faces computed for a region, per direction: those on the high side of
    its cells and on its low boundary.

    Examples
    --------
    >>> face_regions((2, 5, 3, 6))
    ((2, 5, 2, 6), (1, 5, 3, 6))
    """
    r0, r1, c0, c1 = region
    return (r0, r1, max(c0 - 1, 0), c1), (max(r0 - 1, 0), r1, c0, c1)


def union(a, b):
    """Bounding box of two regions; empty ones are ignored.

    Examples
    --------
    >>> union((0, 0, 0, 0), (1, 2, 3, 4))
    (1, 2, 3, 4)
    >>> union((1, 2, 3, 4), (0, 5, 4, 6))
    (0, 5, 3, 6)
    """
    if is_empty(a):
        return b
    if is_empty(b):
        return a
    return min(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), max(a[3], b[3])
