"""The draining-time limiter (``landlab_coulomb.fv.positivity``)."""

import numpy as np

from landlab_coulomb.fv.positivity import draining_factors
from landlab_coulomb.raster.neighbours import CLOSED, CORE
from landlab_coulomb.raster.wet_region import all_columns


def _kinds_with_perimeter(shape, perimeter):
    kinds = np.full(shape, CORE, dtype=np.int8)
    kinds[0, :] = kinds[-1, :] = kinds[:, 0] = kinds[:, -1] = perimeter
    return kinds


def test_draining_factors():
    """A cell whose outgoing mass over dt exceeds its mass gets factor H / out.

    Cell (2, 2), H = 0.1, dt = 0.1, dx = 1, dy = 2: out east 1.0, out west 0.5
    (flux -0.5 through its west face), out north 0.2, in from the south 0.3
    (not counted): out = dt ((1 + 0.5)/1 + 0.2/2) = 0.16 > 0.1, factor 0.625.
    Every other cell drains less than its mass and keeps 1.
    """
    shape = (5, 5)
    kinds = _kinds_with_perimeter(shape, CLOSED)
    h = np.full(shape, 1.0)
    h[2, 2] = 0.1
    mass_x = np.zeros(shape)
    mass_y = np.zeros(shape)
    mass_x[2, 2] = 1.0
    mass_x[2, 1] = -0.5
    mass_y[2, 2] = 0.2
    mass_y[1, 2] = 0.3
    factor = np.full(shape, np.nan)
    columns = all_columns(h.shape)
    draining_factors(
        h, kinds, mass_x, mass_y, 0.1, 1.0, 2.0, (0, 5, 0, 5), columns, columns, factor
    )
    expected = np.ones(shape)
    expected[2, 2] = 0.1 / 0.16
    np.testing.assert_allclose(factor, expected, rtol=1e-15)
