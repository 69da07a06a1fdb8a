"""The MUSCL reconstruction (``landlab_coulomb.fv.reconstruction``): minmod, and
the limited slopes and cell coefficients of
:func:`~landlab_coulomb.fv.stage.prepare_stage`.

Every expected value below is computed by hand (closed-form algebra written out in
the test), not by re-running the kernel's own code path.
"""

import numpy as np
import pytest

from landlab_coulomb.fv.reconstruction import minmod
from landlab_coulomb.fv.stage import prepare_stage
from landlab_coulomb.parameters import Materials, Parameters
from landlab_coulomb.physics.basal_rheology import COULOMB
from landlab_coulomb.raster.neighbours import CLOSED, CORE, OPEN
from landlab_coulomb.raster.wet_region import all_columns
from landlab_coulomb.state import BedGeometry, CellCoefficients, FlowState, zeros_slopes

G = 9.80665


def _kinds_with_perimeter(shape, perimeter=OPEN):
    kinds = np.full(shape, CORE, dtype=np.int8)
    kinds[0, :] = kinds[-1, :] = kinds[:, 0] = kinds[:, -1] = perimeter
    return kinds


def _slopes(
    thickness,
    bed,
    kinds,
    bed_dx,
    bed_dy,
    u=None,
    v=None,
    ratio=None,
    tan_phi=0.0,
    dx=1.0,
    dy=1.0,
    dry=1e-6,
    floor=0.5,
):
    """prepare_stage on the whole grid; ``ratio`` (lambda) is transported as the
    ratio scalar (pressure_mode False) when given. Returns ``(slopes,
    coefficients, rate)``."""
    shape = thickness.shape
    u = np.zeros(shape) if u is None else u
    v = np.zeros(shape) if v is None else v
    if ratio is None:
        scalars = np.zeros((0, *shape))
    else:
        scalars = ratio.reshape(1, *shape).copy()
    zeros = np.zeros(shape)
    geometry = BedGeometry(bed_dx, bed_dy, zeros, zeros, zeros, np.ones(shape))
    materials = Materials(
        np.full(shape, tan_phi), np.ones(shape), np.ones(shape), np.zeros(shape)
    )
    parameters = Parameters(
        order=2, curvature=True, pressure_mode=False, first_term=False,
        density=2000.0, gravity=G, dry_thickness=dry, dx=dx, dy=dy,
        diffusivity=0.0, drag_coefficient=0.0, viscosity=0.0,
        denominator_floor=floor, rheology=COULOMB,
    )  # fmt: skip
    slopes = zeros_slopes(shape, scalars.shape[0])
    coefficients = CellCoefficients(np.zeros(shape), np.zeros(shape), np.zeros(shape))
    rate = prepare_stage(
        FlowState(thickness, u, v, scalars), bed, kinds, geometry, materials,
        parameters, (0, shape[0], 0, shape[1]), all_columns(shape), slopes,
        coefficients,
    )  # fmt: skip
    return slopes, coefficients, rate


# -- minmod ------------------------------------------------------------------------


@pytest.mark.parametrize(
    "a, b, expected",
    [
        (1.0, 3.0, 1.0),
        (3.0, 1.0, 1.0),
        (-2.0, -0.5, -0.5),
        (-0.5, -2.0, -0.5),
        (1.0, -1.0, 0.0),
        (-1.0, 1.0, 0.0),
        (0.0, 5.0, 0.0),
        (5.0, 0.0, 0.0),
        (2.5, 2.5, 2.5),
    ],
)
def test_minmod(a, b, expected):
    """minmod: the smaller magnitude for equal signs, 0 for opposite signs or a 0."""
    assert minmod(a, b) == expected


# -- prepare_stage -----------------------------------------------------------------


def test_prepare_stage_plane_exact():
    """Linear bed, thickness and velocity: every interior slope is the exact
    difference; g_0 is the thinning form of ``normal_gravity`` (grad(b) .
    grad(H) > 0 here); Coulomb = (1 - lambda)
    tan phi with lambda = 0.25 carried as the ratio scalar; the returned rate is
    max (|u| + a)/dx + (|v| + a)/dy with a = sqrt(g_0 H) (k = 1).
    """
    dx, dy = 0.5, 0.25
    shape = (6, 7)
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]]
    x = x * dx
    y = y * dy
    bx, by, hx, hy = 0.3, -0.2, 0.1, 0.05
    bed = bx * x + by * y
    h = 1.0 + hx * x + hy * y
    u = 0.5 + 0.2 * x
    v = -0.1 + 0.3 * y
    kinds = _kinds_with_perimeter(shape, OPEN)
    ratio = np.full(shape, 0.25)
    sl, co, rate = _slopes(
        h, bed, kinds, np.full(shape, bx), np.full(shape, by), u, v, ratio,
        tan_phi=0.6, dx=dx, dy=dy,
    )  # fmt: skip
    inner = (slice(2, -2), slice(2, -2))  # neighbours of these are all core
    np.testing.assert_allclose(sl.free_surface[0][inner], (bx + hx) * dx, atol=1e-14)
    np.testing.assert_allclose(sl.free_surface[1][inner], (by + hy) * dy, atol=1e-14)
    np.testing.assert_allclose(sl.thickness[0][inner], hx * dx, atol=1e-14)
    np.testing.assert_allclose(sl.thickness[1][inner], hy * dy, atol=1e-14)
    np.testing.assert_allclose(sl.x_velocity[0][inner], 0.2 * dx, atol=1e-14)
    np.testing.assert_allclose(sl.x_velocity[1][inner], 0.0, atol=1e-14)
    np.testing.assert_allclose(sl.y_velocity[1][inner], 0.3 * dy, atol=1e-14)
    # grad(b) . grad(H) = 0.02 > 0: the layer thins down the fall line.
    tilt, slope2 = bx * (bx + hx) + by * (by + hy), bx * bx + by * by
    cos2 = 1.0 / (1.0 + slope2)
    g0 = G * cos2 * (1.0 - cos2 * slope2 * (tilt - slope2) / tilt)
    np.testing.assert_allclose(co.normal_gravity[inner], g0, rtol=1e-14)
    np.testing.assert_allclose(co.friction_coefficient[inner], 0.75 * 0.6, rtol=1e-15)
    # Beside an open node the outflow ghost has the cell's thickness, so the
    # thickness slope is 0; its bed continues the plane, so the free-surface
    # slope is minmod((b_y + h_y) dy, b_y dy) = (b_y + h_y) dy here (it was 0,
    # which trapped mass at open edges: docs/decisions/open-edges.md).
    assert (sl.thickness[0][:, 1] == 0.0).all()
    np.testing.assert_allclose(sl.free_surface[1][1, 2:-2], (by + hy) * dy, atol=1e-14)
    # Open perimeter nodes: zero slopes, g_0 = g, no friction.
    assert (co.normal_gravity[0, :] == G).all() and (
        co.friction_coefficient[0, :] == 0.0
    ).all()
    np.testing.assert_allclose(co.pore_pressure_ratio[inner], 0.25, rtol=0, atol=0)
    core = kinds == CORE
    g0_all = co.normal_gravity[core]
    a = np.sqrt(g0_all * h[core])
    expected_rate = np.max((np.abs(u[core]) + a) / dx + (np.abs(v[core]) + a) / dy)
    assert rate == pytest.approx(expected_rate, rel=1e-14)


def test_prepare_stage_lake_is_flat():
    """A lake (eta = 1 flat over a rough bed, dry banks above it): the eta slope
    is zero in every wet cell, shorelines included, and zero in dry cells."""
    rng = np.random.default_rng(42)
    shape = (9, 10)
    bed = rng.uniform(-1.0, 0.5, shape)
    bed[:, 6:] = rng.uniform(1.2, 2.0, (shape[0], 4))  # dry bank above the lake
    h = np.maximum(1.0 - bed, 0.0)
    kinds = _kinds_with_perimeter(shape, CLOSED)
    zeros = np.zeros(shape)
    sl, co, _ = _slopes(h, bed, kinds, zeros, zeros)
    assert (sl.free_surface == 0.0).all()
    # g_0 = g / (1 + grad(b).0) = g in the lake.
    assert (co.normal_gravity[kinds == CORE] == G).all()


def test_prepare_stage_dry_neighbour_rule():
    """A thin layer (5 cm) on a 1-in-2 bed beside dry cells is reconstructed
    parallel to the bed: the eta slope is the bed difference (-0.5 dx), not a
    false cliff, and the thickness slope is 0 (minmod of +H and -H)."""
    shape = (3, 7)
    dx = 1.0
    x = np.arange(shape[1]) * dx
    bed = np.tile(-0.5 * x, (shape[0], 1))
    h = np.zeros(shape)
    h[1, 3] = 0.05
    kinds = _kinds_with_perimeter(shape, CLOSED)
    zeros = np.zeros(shape)
    bed_dx = np.full(shape, -0.5)
    sl, _, _ = _slopes(h, bed, kinds, bed_dx, zeros)
    assert sl.free_surface[0, 1, 3] == pytest.approx(-0.5 * dx, rel=1e-15)
    assert sl.thickness[0, 1, 3] == 0.0
    # A wet cell between a wet neighbour (uphill) and a dry one (downhill):
    # back = eta difference, ahead = bed difference; minmod of the two.
    h[1, 2] = 0.08
    sl, _, _ = _slopes(h, bed, kinds, bed_dx, zeros)
    back = (bed[1, 3] + h[1, 3]) - (bed[1, 2] + h[1, 2])
    ahead = bed[1, 4] - bed[1, 3]
    assert sl.free_surface[0, 1, 3] == pytest.approx(max(back, ahead), rel=1e-14)
    # Dry cells reconstruct flat (no slope of anything).
    assert sl.free_surface[0, 1, 4] == 0.0 and sl.free_surface[0, 1, 1] == 0.0
