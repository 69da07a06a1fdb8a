"""The wet bounding box (``landlab_coulomb.raster.wet_region``)."""

import numpy as np

from landlab_coulomb.raster.neighbours import CLOSED, CORE, GHOST, OPEN
from landlab_coulomb.raster.wet_region import all_columns, row_spans, wet_bounding_box


def _kinds_with_perimeter(shape, perimeter=OPEN):
    kinds = np.full(shape, CORE, dtype=np.int8)
    kinds[0, :] = kinds[-1, :] = kinds[:, 0] = kinds[:, -1] = perimeter
    return kinds


def test_wet_bounding_box():
    """Box of core/ghost nodes with H > 0, (r0, r1, c0, c1) half-open; wet open or
    closed nodes do not count; (0, 0, 0, 0) when dry."""
    shape = (7, 8)
    kinds = _kinds_with_perimeter(shape, OPEN)
    kinds[3, 3] = CLOSED
    h = np.zeros(shape)
    assert wet_bounding_box(h, kinds, 0, 7, 0, 8) == (0, 0, 0, 0)
    h[0, 0] = h[6, 7] = 5.0  # perimeter (open) nodes: ignored
    h[3, 3] = 1.0  # closed: ignored
    assert wet_bounding_box(h, kinds, 0, 7, 0, 8) == (0, 0, 0, 0)
    h[2, 5] = 1e-12
    h[4, 2] = 0.3
    assert wet_bounding_box(h, kinds, 0, 7, 0, 8) == (2, 5, 2, 6)
    # Searching a sub-window only sees what is inside it.
    assert wet_bounding_box(h, kinds, 3, 7, 0, 8) == (4, 5, 2, 3)
    kinds[0, 0] = GHOST
    assert wet_bounding_box(h, kinds, 0, 7, 0, 8) == (0, 5, 0, 6)


def test_row_spans_hold_every_cell_near_the_flow_and_no_other():
    """Each row's span holds exactly the columns within ``margin`` cells
    (Chebyshev distance) of a wet cell, clipped to the region; a row with none
    is (ncols, 0)."""
    rng = np.random.default_rng(3)
    shape = (17, 23)
    kinds = _kinds_with_perimeter(shape, OPEN)
    region = (1, 16, 2, 22)
    for margin in (1, 2, 3):
        h = np.where(rng.random(shape) < 0.04, rng.random(shape), 0.0)
        h[region[0] : region[1], 8:11] = 0.0  # a dry band
        spans = np.empty((shape[0], 2), dtype=np.int64)
        row_spans(h, kinds, region, margin, spans)
        wet = (h > 0.0) & (kinds == CORE)
        wet[:, : region[2]] = wet[:, region[3] :] = False
        for r in range(shape[0]):
            expected = []
            if region[0] <= r < region[1]:
                near = wet[max(r - margin, region[0]) : min(r + margin + 1, region[1])]
                for c in range(region[2], region[3]):
                    lo, hi = max(c - margin, 0), c + margin + 1
                    if near[:, lo:hi].any():
                        expected.append(c)
            first, stop = spans[r]
            if expected:
                # The span is the hull of the near columns: nothing near is left out.
                assert (first, stop) == (expected[0], expected[-1] + 1)
            else:
                assert (first, stop) == (shape[1], 0)


def test_all_columns():
    assert all_columns((3, 5)).tolist() == [[0, 5]] * 3
