"""One Runge-Kutta stage (``landlab_coulomb.fv.stage``): :func:`explicit_update`
followed by :func:`basal_update`, as the stepper calls them without internal
stresses.

Every expected value below is computed by hand (closed-form algebra written out in
the test), not by re-running the kernel's own code path.
"""

import math

import numpy as np
import pytest

from landlab_coulomb.fv.fluxes import face_fluxes
from landlab_coulomb.fv.positivity import draining_factors
from landlab_coulomb.fv.stage import basal_update, explicit_update, prepare_stage
from landlab_coulomb.parameters import Materials, Parameters
from landlab_coulomb.physics.basal_rheology import COULOMB
from landlab_coulomb.raster.neighbours import CLOSED, CORE
from landlab_coulomb.raster.wet_region import all_columns
from landlab_coulomb.state import (
    BedGeometry,
    CellCoefficients,
    FlowState,
    no_sources,
    zeros_bed_geometry,
    zeros_faces,
    zeros_slopes,
)

G = 9.80665


def _kinds_with_perimeter(shape, perimeter):
    kinds = np.full(shape, CORE, dtype=np.int8)
    kinds[0, :] = kinds[-1, :] = kinds[:, 0] = kinds[:, -1] = perimeter
    return kinds


def _parameters(order=2):
    return Parameters(
        order=order, curvature=True, pressure_mode=False, first_term=False,
        density=2000.0, gravity=G, dry_thickness=1e-6, dx=1.0, dy=1.0,
        diffusivity=0.0, drag_coefficient=0.0, viscosity=0.0,
        denominator_floor=0.5, rheology=COULOMB,
    )  # fmt: skip


def _materials(shape, tan_phi=0.0):
    return Materials(
        np.full(shape, tan_phi), np.ones(shape), np.ones(shape), np.zeros(shape)
    )


def _slopes(state, kinds, tan_phi=0.0):
    """prepare_stage of ``state`` on a flat bed; ``(slopes, coefficients)``."""
    shape = kinds.shape
    zeros = np.zeros(shape)
    geometry = BedGeometry(zeros, zeros, zeros, zeros, zeros, np.ones(shape))
    slopes = zeros_slopes(shape, 0)
    coefficients = CellCoefficients(np.zeros(shape), np.zeros(shape), np.zeros(shape))
    prepare_stage(
        state, zeros, kinds, geometry, _materials(shape, tan_phi), _parameters(),
        (0, shape[0], 0, shape[1]), all_columns(shape), slopes, coefficients,
    )  # fmt: skip
    return slopes, coefficients


def _faces(direction, order, state, kinds, slopes, coefficients):
    shape = kinds.shape
    faces = zeros_faces(shape, 0)
    face_fluxes(
        direction, state, np.zeros(shape), kinds, slopes, coefficients,
        _parameters(order), 1.0, (0, shape[0], 0, shape[1]), all_columns(shape),
        faces,
    )  # fmt: skip
    return faces


def _stage(a0, a1, dt, order, base, state_in, state_out, kinds, sl, co, fx, fy,
           factor):  # fmt: skip
    """explicit_update then basal_update (friction projected with a1 dt) on a flat
    bed; returns ``(rate, moved, clipped, outflow)``."""
    shape = kinds.shape
    region = (0, shape[0], 0, shape[1])
    geometry = zeros_bed_geometry(shape)
    materials = _materials(shape)
    parameters = _parameters(order)
    stage_coefficients = CellCoefficients(
        co.normal_gravity, np.zeros(shape), np.zeros(shape)
    )
    moved, clipped, outflow = explicit_update(
        a0, a1, dt, False, base, state_in, state_out, kinds, factor, fx, fy, sl, co,
        stage_coefficients, materials, geometry, parameters, no_sources(), region,
        all_columns(shape),
    )  # fmt: skip
    rate, moving = basal_update(
        a1 * dt, state_in, state_out, kinds, geometry, stage_coefficients,
        materials, parameters, region, all_columns(shape),
    )  # fmt: skip
    return rate, moved + moving, clipped, outflow


def _run_stage(h, u, v, kinds, dt, order=2, tan_phi=0.0):
    """One first stage (slopes, fluxes, draining factors, update) on a flat bed."""
    shape = h.shape
    state = FlowState(h, u, v, np.zeros((0, *shape)))
    sl, co = _slopes(state, kinds, tan_phi=tan_phi)
    fx = _faces(0, order, state, kinds, sl, co)
    fy = _faces(1, order, state, kinds, sl, co)
    factor = np.ones(shape)
    draining_factors(h, kinds, fx.mass, fy.mass, dt, 1.0, 1.0,
                     (0, shape[0], 0, shape[1]), all_columns(shape),
                     all_columns(shape), factor)  # fmt: skip
    out = FlowState(
        np.zeros(shape), np.zeros(shape), np.zeros(shape), np.zeros((0, *shape))
    )
    result = _stage(0.0, 1.0, dt, order, state, state, out, kinds, sl, co, fx, fy,
                    factor)  # fmt: skip
    return out[0], out[1], out[2], result, (fx, fy)


@pytest.mark.parametrize("order", [1, 2])
def test_stage_single_moving_cell(order):
    """One wet cell (H = 1, u = 1) on a flat closed 7 x 7 grid, g = 9.80665.

    With a = sqrt(g) the HLL mass fluxes against dry neighbours are, by hand:
    east  s = (1 - a, 1 + 2a):  F = s_r (1 - s_l) / (s_r - s_l) = (1 + 2a) a / 3a
    west  s = (1 - 2a, 1 + a):  F = s_l (s_r - 1) / (s_r - s_l) = (1 - 2a) / 3
    north/south (normal speed 0):  +-2a/3.
    The cell keeps 1 - dt (F_e - F_w + 4a/3); each neighbour gets its share;
    the total over core cells is conserved to round-off and nothing flows out.
    """
    shape = (7, 7)
    kinds = _kinds_with_perimeter(shape, CLOSED)
    h = np.zeros(shape)
    u = np.zeros(shape)
    v = np.zeros(shape)
    h[3, 3] = 1.0
    u[3, 3] = 1.0
    a = math.sqrt(G)
    east = (1.0 + 2.0 * a) / 3.0
    west = (1.0 - 2.0 * a) / 3.0
    side = 2.0 * a / 3.0
    dt = 0.02
    out_h, out_u, out_v, (rate, moved, clipped, outflow), (fx, fy) = _run_stage(
        h, u, v, kinds, dt, order=order
    )
    assert fx.mass[3, 3] == pytest.approx(east, rel=1e-14)
    assert fx.mass[3, 2] == pytest.approx(west, rel=1e-14)
    assert fy.mass[3, 3] == pytest.approx(side, rel=1e-14)
    assert fy.mass[2, 3] == pytest.approx(-side, rel=1e-14)
    assert out_h[3, 3] == pytest.approx(1.0 - dt * (east - west + 2 * side), rel=1e-14)
    assert out_h[3, 4] == pytest.approx(dt * east, rel=1e-14)
    assert out_h[3, 2] == pytest.approx(-dt * west, rel=1e-14)
    assert out_h[4, 3] == pytest.approx(dt * side, rel=1e-14)
    assert out_h[2, 3] == pytest.approx(dt * side, rel=1e-14)
    assert out_h.sum() == pytest.approx(1.0, rel=1e-15)
    assert (out_h >= 0.0).all()
    assert outflow == 0.0 and clipped == 0 and moved >= 5
    assert rate > 0.0
    # Symmetry about the x axis: v mirrors, u equal.
    assert out_v[4, 3] == pytest.approx(-out_v[2, 3], rel=1e-14)
    assert out_u[4, 3] == pytest.approx(out_u[2, 3], rel=1e-14)


def test_stage_rk2_conserves_mass():
    """A full SSP-RK2 step (stage 2 averages with the base state, writing over
    it as the solver does) of a single moving wet cell conserves the core volume
    to round-off; walls let nothing out."""
    shape = (7, 7)
    kinds = _kinds_with_perimeter(shape, CLOSED)
    h = np.zeros(shape)
    u = np.zeros(shape)
    v = np.zeros(shape)
    h[3, 3] = 2.0
    u[3, 3] = -0.7
    v[3, 3] = 0.4
    dt = 0.03
    h1, u1, v1, *_ = _run_stage(h, u, v, kinds, dt)
    s0 = np.zeros((0, *shape))
    state1 = FlowState(h1, u1, v1, s0)
    sl, co = _slopes(state1, kinds)
    fx = _faces(0, 2, state1, kinds, sl, co)
    fy = _faces(1, 2, state1, kinds, sl, co)
    factor = np.ones(shape)
    columns = all_columns(shape)
    draining_factors(
        h1, kinds, fx.mass, fy.mass, dt, 1.0, 1.0, (0, 7, 0, 7), columns, columns,
        factor,
    )  # fmt: skip
    # out aliases base, as in the solver
    base = FlowState(h.copy(), u.copy(), v.copy(), s0)
    _, _, _, outflow = _stage(
        0.5, 0.5, dt, 2, base, state1, base, kinds, sl, co, fx, fy, factor
    )
    h2, u2, v2 = base[:3]
    assert h1.sum() == pytest.approx(2.0, rel=1e-15)
    assert h2.sum() == pytest.approx(2.0, rel=1e-15)
    assert (h2 >= 0.0).all() and outflow == 0.0
    assert np.all(np.isfinite(u2)) and np.all(np.isfinite(v2))
