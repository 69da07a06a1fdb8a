"""Bed gradient, Hessian and cos(theta) (``landlab_coulomb.raster.bed_geometry``).

Expected values are the closed-form derivatives of a quadratic bed.
"""

import numpy as np
import pytest

from landlab_coulomb.raster.bed_geometry import bed_geometry
from landlab_coulomb.raster.neighbours import CLOSED, CORE, OPEN
from landlab_coulomb.raster.wet_region import all_columns
from landlab_coulomb.state import BedGeometry


def _kinds_with_perimeter(shape, perimeter=OPEN):
    kinds = np.full(shape, CORE, dtype=np.int8)
    kinds[0, :] = kinds[-1, :] = kinds[:, 0] = kinds[:, -1] = perimeter
    return kinds


def _quadratic(x, y):
    return 0.3 * x * x - 0.2 * y * y + 0.15 * x * y + 0.5 * x - 0.25 * y + 3.0


def _geometry(bed, kinds, dx, dy):
    shape = bed.shape
    out = BedGeometry(*(np.full(shape, np.nan) for _ in range(6)))
    bed_geometry(
        bed, kinds, dx, dy, (0, shape[0], 0, shape[1]), all_columns(shape), out
    )
    return out[:6]  # the gradient, Hessian and cos(theta) it writes


def test_bed_geometry_quadratic_exact():
    """Centred differences are exact on a quadratic bed.

    b = 0.3 x^2 - 0.2 y^2 + 0.15 x y + 0.5 x - 0.25 y + 3:
    b_x = 0.6 x + 0.15 y + 0.5, b_y = -0.4 y + 0.15 x - 0.25,
    b_xx = 0.6, b_yy = -0.4, b_xy = 0.15, cos = (1 + |grad b|^2)^-1/2.
    """
    dx, dy = 0.5, 0.8
    shape = (6, 7)
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]]
    x = x * dx
    y = y * dy
    bed = _quadratic(x, y)
    kinds = _kinds_with_perimeter(shape, OPEN)
    gx, gy, gxx, gyy, gxy, cos = _geometry(bed, kinds, dx, dy)
    inner = (slice(1, -1), slice(1, -1))
    ex = 0.6 * x + 0.15 * y + 0.5
    ey = -0.4 * y + 0.15 * x - 0.25
    np.testing.assert_allclose(gx[inner], ex[inner], rtol=0, atol=1e-12)
    np.testing.assert_allclose(gy[inner], ey[inner], rtol=0, atol=1e-12)
    np.testing.assert_allclose(gxx[inner], 0.6, rtol=0, atol=1e-11)
    np.testing.assert_allclose(gyy[inner], -0.4, rtol=0, atol=1e-11)
    np.testing.assert_allclose(gxy[inner], 0.15, rtol=0, atol=1e-11)
    np.testing.assert_allclose(
        cos[inner], 1.0 / np.sqrt(1.0 + ex**2 + ey**2)[inner], rtol=1e-14
    )


@pytest.mark.parametrize("nodata", [-9999.0, np.nan, 1e300])
def test_bed_geometry_never_reads_closed_nodes(nodata):
    """Beside a closed node the difference is one-sided and the closed value unused.

    Closed nodes hold NODATA (-9999, NaN or 1e300): results at open/core nodes
    must be finite and identical for all three. Next to a closed node on the
    right, b_x = (b(x) - b(x - dx))/dx, b_xx = 0; a closed diagonal zeroes b_xy;
    closed nodes themselves get zeros and cos = 1.
    """
    dx, dy = 0.5, 0.8
    shape = (6, 7)
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]]
    x = x * dx
    y = y * dy
    bed = _quadratic(x, y)
    kinds = _kinds_with_perimeter(shape, OPEN)
    kinds[2, 4] = CLOSED
    kinds[4, 1] = CLOSED
    bed[kinds == CLOSED] = nodata
    gx, gy, gxx, gyy, gxy, cos = _geometry(bed, kinds, dx, dy)
    usable = kinds != CLOSED
    for array in (gx, gy, gxx, gyy, gxy, cos):
        assert np.all(np.isfinite(array))
    # Node (2, 3): closed neighbour on its right (2, 4).
    b = _quadratic
    xc, yc = 3 * dx, 2 * dy
    assert gx[2, 3] == pytest.approx((b(xc, yc) - b(xc - dx, yc)) / dx, abs=1e-12)
    assert gxx[2, 3] == 0.0
    assert gy[2, 3] == pytest.approx(-0.4 * yc + 0.15 * xc - 0.25, abs=1e-12)
    assert gyy[2, 3] == pytest.approx(-0.4, abs=1e-11)
    # Node (3, 3) has the closed node (2, 4) on a diagonal: no cross term.
    assert gxy[3, 3] == 0.0
    # Node (3, 4): closed neighbour below (2, 4): one-sided upward in y.
    xc, yc = 4 * dx, 3 * dy
    assert gy[3, 4] == pytest.approx((b(xc, yc + dy) - b(xc, yc)) / dy, abs=1e-12)
    assert gx[kinds == CLOSED].tolist() == [0.0, 0.0]
    assert cos[kinds == CLOSED].tolist() == [1.0, 1.0]
    reference = _geometry(
        np.where(kinds == CLOSED, 0.0, bed), kinds, dx, dy
    )  # any finite value at closed nodes
    for got, ref in zip((gx, gy, gxx, gyy, gxy, cos), reference, strict=True):
        np.testing.assert_array_equal(got[usable], ref[usable])
