"""The transverse shear (30) in the fall-line frame
(``landlab_coulomb.physics.transverse_shear.frame_extension_rate`` and
``frame_extension_field``, used by ``internal_stress.assemble_chain``): the
grid shear rate that the frame's normal strain makes, which the shear does
not resist."""

import math

import numpy as np
import pytest

from landlab_coulomb.parameters import Materials
from landlab_coulomb.physics.internal_stress import internal_stress_pass
from landlab_coulomb.physics.transverse_shear import (
    FRAME_SLOPE,
    frame_extension_field,
    frame_extension_rate,
)
from landlab_coulomb.raster.neighbours import CLOSED, CORE
from landlab_coulomb.raster.wet_region import all_columns
from landlab_coulomb.state import BedGeometry, CellCoefficients, StressMemory

SLOPE = math.tan(math.radians(35.0))


def _gradient(alpha, along, across=0.0, shear=0.0, spin=0.0):
    """``(du/dx, du/dy, dv/dx, dv/dy)`` of a velocity gradient given in the
    frame at ``alpha`` (degrees) to x: normal rates ``along`` and ``across``,
    ``d v_s / d n = shear + spin`` and ``d v_n / d s = shear - spin``."""
    a = math.radians(alpha)
    rotation = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    frame = np.array([[along, shear + spin], [shear - spin, across]])
    grid = rotation @ frame @ rotation.T
    return grid[0, 0], grid[0, 1], grid[1, 0], grid[1, 1]


def _fall_line(alpha, slope=SLOPE):
    a = math.radians(alpha)
    return -slope * math.cos(a), -slope * math.sin(a)


@pytest.mark.parametrize("alpha", [10.0, 30.0, 45.0, 60.0, 120.0, 210.0, 300.0])
def test_rate_is_the_grid_shear_of_a_frame_normal_strain(alpha):
    """A pure normal strain of the fall-line frame (0.1 along, -0.03 across)
    has du/dy = dv/dx = (eps_ss - eps_nn) sin(alpha) cos(alpha): all of it is
    extension, and the rate says so. A frame shear or spin adds nothing."""
    du_dx, du_dy, dv_dx, dv_dy = _gradient(alpha, 0.1, -0.03)
    rate = frame_extension_rate(*_fall_line(alpha), du_dx, du_dy, dv_dx, dv_dy)
    a = math.radians(alpha)
    expected = 0.13 * math.sin(a) * math.cos(a)
    assert rate == pytest.approx(expected, rel=1e-12, abs=1e-15)
    assert dv_dx == pytest.approx(expected, rel=1e-12, abs=1e-15)
    assert du_dy == pytest.approx(expected, rel=1e-12, abs=1e-15)
    shear_only = _gradient(alpha, 0.0, 0.0, shear=0.2, spin=0.05)
    assert abs(frame_extension_rate(*_fall_line(alpha), *shear_only)) < 1e-15


@pytest.mark.parametrize("alpha", [0.0, 90.0, 180.0, 270.0])
def test_rate_is_exactly_zero_along_the_grid_axes(alpha):
    """A fall line along x or y (one slope exactly 0): exactly 0, whatever the
    gradient, so that along-grid scenes are unchanged bit for bit."""
    a = math.radians(alpha)
    slope_x = 0.0 if alpha in (90.0, 270.0) else -SLOPE * math.cos(a)
    slope_y = 0.0 if alpha in (0.0, 180.0) else -SLOPE * math.sin(a)
    assert frame_extension_rate(slope_x, slope_y, 0.3, -0.2, 0.7, 0.1) == 0.0


def test_rate_of_an_isotropic_spreading_is_zero_in_any_frame():
    """A radially spreading pile (du/dx = dv/dy, du/dy = dv/dx = 0): the frame's
    two normal rates are equal, so no offset on any slope, at any azimuth."""
    for alpha in np.linspace(0.0, 360.0, 37):
        for slope in (0.0, 0.3 * FRAME_SLOPE, SLOPE):
            rate = frame_extension_rate(*_fall_line(alpha, slope), 0.2, 0.0, 0.0, 0.2)
            assert abs(rate) < 1e-16


def test_rate_fades_continuously_on_flat_ground():
    """Below FRAME_SLOPE the offset is weighted by |grad b|^2 / FRAME_SLOPE^2:
    it tends to 0 with the slope (bounded by weight (|du/dx - dv/dy| + |du/dy +
    dv/dx|) / 2), is 0 on flat ground, and is the full fall-line value from
    FRAME_SLOPE on."""
    gradient = _gradient(30.0, 0.1, -0.1)
    full = frame_extension_rate(*_fall_line(30.0, FRAME_SLOPE), *gradient)
    assert full == pytest.approx(0.2 * math.sin(math.radians(60.0)) / 2, rel=1e-12)
    assert frame_extension_rate(*_fall_line(30.0, 2 * FRAME_SLOPE), *gradient) == (
        pytest.approx(full, rel=1e-12)
    )
    du_dx, du_dy, dv_dx, dv_dy = gradient
    bound = 0.5 * (abs(du_dx - dv_dy) + abs(du_dy + dv_dx))
    for fraction in (0.5, 1e-2, 1e-4, 1e-8):
        slopes = _fall_line(30.0, fraction * FRAME_SLOPE)
        rate = frame_extension_rate(*slopes, *gradient)
        assert rate == pytest.approx(fraction**2 * full, rel=1e-9)
        assert abs(rate) <= fraction**2 * bound
    assert frame_extension_rate(0.0, 0.0, *gradient) == 0.0


def test_rate_of_the_transposed_gradient_is_the_same_bit_for_bit():
    """Swapping x and y (slopes and gradient) gives the same rate exactly:
    the x-face and y-face offsets of a transposed scene trade places."""
    rng = np.random.default_rng(7)
    for _ in range(200):
        p, q, a, b, c, d = rng.normal(size=6)
        assert frame_extension_rate(p, q, a, b, c, d) == frame_extension_rate(
            q, p, d, c, b, a
        )


def _plane(shape, alpha, dx=2.0):
    """Kinds (core inside closed edges) and a BedGeometry of a 35 degree plane
    falling at ``alpha`` to x, with its cell centres."""
    kinds = np.full(shape, CLOSED, dtype=np.int8)
    kinds[1:-1, 1:-1] = CORE
    slope_x, slope_y = _fall_line(alpha)
    zero = np.zeros(shape)
    geometry = BedGeometry(
        np.full(shape, slope_x), np.full(shape, slope_y), zero, zero, zero,
        np.full(shape, 1.0 / math.sqrt(1.0 + SLOPE**2)),
    )  # fmt: skip
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]] * dx
    return kinds, geometry, x, y


def test_field_of_a_uniform_extension_is_its_grid_shear():
    """A linear velocity field extending at 0.1/s along a fall line at 30
    degrees: every wet cell (centred differences inside, one-sided beside the
    dry corner and the walls) gets dv/dx, 0.1 sin 30 cos 30; dry cells 0."""
    shape = (9, 11)
    kinds, geometry, x, y = _plane(shape, 30.0)
    du_dx, du_dy, dv_dx, dv_dy = _gradient(30.0, 0.1)
    u = du_dx * x + du_dy * y
    v = dv_dx * x + dv_dy * y
    thickness = np.ones(shape)
    thickness[3, 4] = 0.0  # a dry cell
    out = np.full(shape, np.nan)
    frame_extension_field(
        kinds, thickness, u, v, geometry.slope_x, geometry.slope_y, 1e-6, 2.0,
        2.0, (1, shape[0] - 1, 1, shape[1] - 1), all_columns(shape), out,
    )  # fmt: skip
    wet = (kinds == CORE) & (thickness > 1e-6)
    expected = 0.1 * math.sin(math.radians(30.0)) * math.cos(math.radians(30.0))
    np.testing.assert_allclose(out[wet], expected, rtol=1e-12)
    assert out[3, 4] == 0.0


def test_field_of_a_radially_spreading_pile_is_zero():
    """u = eps (x - x0): isotropic, so zero on a slope at 30 degrees (to
    round-off) as on flat ground (exactly)."""
    shape = (12, 12)
    kinds, geometry, x, y = _plane(shape, 30.0)
    u, v = 0.05 * (x - 11.0), 0.05 * (y - 11.0)
    thickness = np.ones(shape)
    region = (1, shape[0] - 1, 1, shape[1] - 1)
    out = np.empty(shape)
    args = (kinds, thickness, u, v)
    frame_extension_field(*args, geometry.slope_x, geometry.slope_y, 1e-6, 2.0,
                          2.0, region, all_columns(shape), out)  # fmt: skip
    assert np.abs(out[1:-1, 1:-1]).max() < 1e-15
    flat = np.zeros(shape)
    frame_extension_field(
        *args, flat, flat, 1e-6, 2.0, 2.0, region, all_columns(shape), out
    )
    assert np.all(out[1:-1, 1:-1] == 0.0)


def _shear_pass(direction, kinds, thickness, geometry, u, v, extension):
    """The transverse shear pass of ``direction`` (g_0 = 10, lambda = 0,
    sin(phi_int) = 0.5, a large normal force so that the bound does not
    bind) on the tangential component."""
    shape = kinds.shape
    coefficients = CellCoefficients(
        np.full(shape, 10.0), np.zeros(shape), np.zeros(shape)
    )
    materials = Materials(
        np.zeros(shape), np.full(shape, 0.5), np.full(shape, 3.0),
        np.full(shape, 0.5),
    )  # fmt: skip
    memory = StressMemory(
        np.full(shape, 1e3), np.zeros(shape), np.full(shape, 2.0),
        np.full(shape, 2.0),
    )  # fmt: skip
    acted = (v, u)[direction]
    region = (1, shape[0] - 1, 1, shape[1] - 1)
    return internal_stress_pass(
        direction, True, thickness, coefficients, kinds, materials, geometry,
        acted, np.zeros(shape), memory, 0.1, 1e-6, 2.0, region,
        all_columns(shape[::-1] if direction else shape), False, extension,
    )  # fmt: skip


@pytest.mark.parametrize("direction", [0, 1])
def test_shear_does_not_resist_a_uniform_extension_at_30_degrees(direction):
    """The linear extension of the field test: in the grid frame every face
    has a tangential difference (2 m x 0.043/s) and the shear locks it; with
    the frame's extension the target is that difference and nothing moves.
    A frame shear added on top is still resisted, and the pass never adds
    kinetic energy relative to the extension field."""
    shape = (9, 11)
    kinds, geometry, x, y = _plane(shape, 30.0)
    thickness = np.ones(shape)
    du_dx, du_dy, dv_dx, dv_dy = _gradient(30.0, 0.1)
    u = du_dx * x + du_dy * y
    v = dv_dx * x + dv_dy * y
    extension = np.zeros(shape)
    frame_extension_field(
        kinds, thickness, u, v, geometry.slope_x, geometry.slope_y, 1e-6, 2.0,
        2.0, (1, shape[0] - 1, 1, shape[1] - 1), all_columns(shape), extension,
    )  # fmt: skip
    acted = (v, u)[direction]
    before = acted.copy()
    assert _shear_pass(direction, kinds, thickness, geometry, u, v, extension) == 0
    np.testing.assert_allclose(acted, before, rtol=0.0, atol=1e-13)
    grid_frame = before.copy()
    pair = (u, grid_frame) if direction == 0 else (grid_frame, v)
    _shear_pass(direction, kinds, thickness, geometry, *pair, None)
    assert np.abs(grid_frame - before)[kinds == CORE].max() > 0.01
    # A frame shear on top that adds to the extension's tangential
    # differences is resisted: the acted component ends nearer the extension
    # field, never farther. (One that takes them below the extension's is
    # not: the target never lies beyond the trial strain, so the force always
    # opposes the face's relative motion.)
    sheared = _gradient(30.0, 0.1, shear=0.025, spin=0.0)
    u2 = sheared[0] * x + sheared[1] * y
    v2 = sheared[2] * x + sheared[3] * y
    acted2 = (v2, u2)[direction]
    relative_before = ((acted2 - before) ** 2)[kinds == CORE].sum()
    _shear_pass(direction, kinds, thickness, geometry, u2, v2, extension)
    relative_after = ((acted2 - before) ** 2)[kinds == CORE].sum()
    assert relative_after < 0.97 * relative_before  # measured 0.958 and 0.913
