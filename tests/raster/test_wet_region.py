"""The wet bounding box (``landlab_coulomb.raster.wet_region``)."""

import numpy as np

from landlab_coulomb.raster.neighbours import CLOSED, CORE, GHOST, OPEN
from landlab_coulomb.raster.wet_region import wet_bounding_box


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
