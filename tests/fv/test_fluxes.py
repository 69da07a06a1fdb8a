"""Face fluxes with hydrostatic reconstruction (``landlab_coulomb.fv.fluxes``),
the static-interface rule included.

Every expected value below is computed by hand (closed-form algebra written out in
the test), not by re-running the kernel's own code path. Slopes and cell
coefficients come from :func:`~landlab_coulomb.fv.stage.prepare_stage`.
"""

import numpy as np
import pytest

from landlab_coulomb.fv.fluxes import face_fluxes
from landlab_coulomb.fv.riemann import wall_momentum_flux
from landlab_coulomb.fv.stage import prepare_stage
from landlab_coulomb.parameters import Materials, Parameters
from landlab_coulomb.physics.basal_rheology import COULOMB
from landlab_coulomb.raster.neighbours import CLOSED, CORE, OPEN
from landlab_coulomb.raster.wet_region import all_columns
from landlab_coulomb.state import (
    BedGeometry,
    CellCoefficients,
    FlowState,
    zeros_faces,
    zeros_slopes,
)

G = 9.80665


def _kinds_with_perimeter(shape, perimeter=OPEN):
    kinds = np.full(shape, CORE, dtype=np.int8)
    kinds[0, :] = kinds[-1, :] = kinds[:, 0] = kinds[:, -1] = perimeter
    return kinds


def _parameters(order=2, dry=1e-6):
    return Parameters(
        order=order, curvature=True, pressure_mode=False, first_term=False,
        density=2000.0, gravity=G, dry_thickness=dry, dx=1.0, dy=1.0,
        diffusivity=0.0, drag_coefficient=0.0, viscosity=0.0,
        denominator_floor=0.5, rheology=COULOMB,
    )  # fmt: skip


def _slopes(thickness, bed, kinds, bed_dx, bed_dy, u=None, v=None, tan_phi=0.0):
    """prepare_stage on the whole grid (dx = dy = 1); returns ``(slopes,
    coefficients)``."""
    shape = thickness.shape
    u = np.zeros(shape) if u is None else u
    v = np.zeros(shape) if v is None else v
    zeros = np.zeros(shape)
    geometry = BedGeometry(bed_dx, bed_dy, zeros, zeros, zeros, np.ones(shape))
    materials = Materials(
        np.full(shape, tan_phi), np.ones(shape), np.ones(shape), np.zeros(shape)
    )
    slopes = zeros_slopes(shape, 0)
    coefficients = CellCoefficients(np.zeros(shape), np.zeros(shape), np.zeros(shape))
    prepare_stage(
        FlowState(thickness, u, v, np.zeros((0, *shape))), bed, kinds, geometry,
        materials, _parameters(), (0, shape[0], 0, shape[1]), all_columns(shape),
        slopes, coefficients,
    )  # fmt: skip
    return slopes, coefficients


def _faces(direction, order, thickness, u, v, bed, kinds, slopes, coefficients):
    """face_fluxes of one direction on the whole grid, face spacing 1."""
    shape = thickness.shape
    faces = zeros_faces(shape, 0)
    face_fluxes(
        direction, FlowState(thickness, u, v, np.zeros((0, *shape))), bed, kinds,
        slopes, coefficients, _parameters(order), 1.0, (0, shape[0], 0, shape[1]),
        all_columns(shape), faces,
    )  # fmt: skip
    return faces


@pytest.mark.parametrize("order", [1, 2])
def test_face_fluxes_uniform_state(order):
    """Uniform (H, u, v) on a flat bed: every interior face carries the physical
    flux (H u, H u^2 + g H^2/2) on both sides and tangential H u v."""
    shape = (6, 7)
    h = np.full(shape, 1.5)
    u = np.full(shape, 0.8)
    v = np.full(shape, -0.3)
    bed = np.zeros(shape)
    kinds = _kinds_with_perimeter(shape, OPEN)
    sl, co = _slopes(h, bed, kinds, bed, bed, u, v)
    for direction, (un, ut) in enumerate(((0.8, -0.3), (-0.3, 0.8))):
        f = _faces(direction, order, h, u, v, bed, kinds, sl, co)
        inner = (
            (slice(1, -1), slice(1, -2))
            if direction == 0
            else (slice(1, -2), slice(1, -1))
        )
        np.testing.assert_allclose(f.mass[inner], 1.5 * un, rtol=1e-14)
        pressure = 1.5 * un * un + 0.5 * G * 1.5**2
        np.testing.assert_allclose(f.momentum_low[inner], pressure, rtol=1e-14)
        np.testing.assert_allclose(f.momentum_high[inner], pressure, rtol=1e-14)
        np.testing.assert_allclose(f.tangential[inner], 1.5 * un * ut, rtol=1e-14)
        assert np.ptp(f.mass[inner]) == 0.0 and np.ptp(f.momentum_low[inner]) == 0.0


@pytest.mark.parametrize("order", [1, 2])
def test_face_fluxes_lake_at_rest(order):
    """Lake at rest over a rough bed with shorelines and walls: zero mass flux on
    every face and each side's momentum flux its own hydrostatic pressure
    g H_face^2 / 2 (0 on a dry side), to round-off. (With no friction nothing is
    held at rest, so the HLL flux itself must balance: its mass flux is the
    round-off of h*_R - h*_L, below 1e-14.)"""
    rng = np.random.default_rng(7)
    shape = (8, 9)
    bed = rng.uniform(-1.0, 0.6, shape)
    bed[2:5, 5:7] = 1.4  # an island
    h = np.maximum(1.0 - bed, 0.0)
    kinds = _kinds_with_perimeter(shape, CLOSED)
    zeros = np.zeros(shape)
    sl, co = _slopes(h, bed, kinds, zeros, zeros)
    for direction in (0, 1):
        f = _faces(direction, order, h, zeros, zeros, bed, kinds, sl, co)
        assert np.abs(f.mass).max() < 1e-14
        dr, dc = direction, 1 - direction
        half = 0.5 if order == 2 else 0.0
        for r in range(shape[0] - dr):
            for c in range(shape[1] - dc):
                rr, cr = r + dr, c + dc
                if kinds[r, c] == CORE:
                    h_face = h[r, c] + half * sl.thickness[direction, r, c]
                    assert f.momentum_low[r, c] == pytest.approx(
                        0.5 * G * h_face**2, rel=1e-13, abs=1e-13
                    )
                if kinds[rr, cr] == CORE:
                    h_face = h[rr, cr] - half * sl.thickness[direction, rr, cr]
                    assert f.momentum_high[r, c] == pytest.approx(
                        0.5 * G * h_face**2, rel=1e-13, abs=1e-13
                    )


def test_face_fluxes_open_boundary_outflow_only():
    """Open faces let mass out (H u, transmissive) and never in (wall pressure)."""
    shape = (3, 4)
    kinds = np.array([[OPEN] * 4, [OPEN, CORE, CORE, OPEN], [OPEN] * 4], dtype=np.int8)
    h = np.array([[0, 0, 0, 0], [0, 1.0, 2.0, 0], [0, 0, 0, 0]], dtype=float)
    u = np.array([[0, 0, 0, 0], [0, -0.5, 0.5, 0], [0, 0, 0, 0]], dtype=float)
    v = np.zeros(shape)
    bed = np.zeros(shape)
    sl = zeros_slopes(shape, 0)
    co = CellCoefficients(np.full(shape, G), np.zeros(shape), np.zeros(shape))
    f = _faces(0, 1, h, u, v, bed, kinds, sl, co)
    # Right open face of cell (1, 2): outflow H u = 1, momentum H u^2 + g H^2/2.
    assert f.mass[1, 2] == 1.0
    assert f.momentum_low[1, 2] == pytest.approx(0.5 + 0.5 * G * 4.0, rel=1e-15)
    # Left open face of cell (1, 1): u = -0.5 also leaves (mass flux -0.5).
    assert f.mass[1, 0] == -0.5
    # Reverse the velocities: nothing enters; the faces act as walls.
    f = _faces(0, 1, h, -u, v, bed, kinds, sl, co)
    assert f.mass[1, 2] == 0.0 and f.mass[1, 0] == 0.0
    assert f.momentum_low[1, 2] == pytest.approx(wall_momentum_flux(2.0, -0.5, G))


# -- the static-interface rule -----------------------------------------------------


def _static_face(order):
    """A 1 m static column (1, 1) beside a dry static cell (1, 2), flat bed, walls."""
    shape = (3, 4)
    kinds = _kinds_with_perimeter(shape, CLOSED)
    h = np.zeros(shape)
    h[1, 1] = 1.0
    zeros = np.zeros(shape)
    sl, co = _slopes(h, zeros, kinds, zeros, zeros, tan_phi=0.5)
    return _faces(0, order, h, zeros, zeros, zeros, kinds, sl, co)


@pytest.mark.parametrize("order", [1, 2])
def test_static_face_carries_no_mass(order):
    """Both cells exactly at rest: no mass crosses
    (docs/decisions/static-face-rule.md)."""
    f = _static_face(order)
    assert f.mass[1, 1] == 0.0
    assert f.tangential[1, 1] == 0.0


@pytest.mark.parametrize("order", [1, 2])
def test_static_face_gives_a_dry_side_no_momentum(order):
    """A face that carries no mass must not push the dry cell beside it: the dry
    side's normal-momentum flux is its own hydrostatic pressure, 0. Measured:
    g/3 = 3.27 m3/s2 for H = 1 m at both orders
    (docs/decisions/no-momentum-without-mass.md)."""
    f = _static_face(order)
    assert f.momentum_high[1, 1] == 0.0
