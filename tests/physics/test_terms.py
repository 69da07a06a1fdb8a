"""The per-cell terms of (39) that the stage calls, each against a hand
computation: gravity along the bed, the lateral viscous force, the sources and
basal resistance through the rheology seam."""

import math

import numpy as np
import pytest

from landlab_coulomb.parameters import Parameters
from landlab_coulomb.physics.basal_rheology import COULOMB, resist_basal_motion
from landlab_coulomb.physics.coulomb_friction import centripetal_term
from landlab_coulomb.physics.gravity import (
    bed_slope_force,
    free_surface_tilt,
    reconstructed_bed_slope,
)
from landlab_coulomb.physics.lateral_viscosity import (
    kinematic_viscosity,
    lateral_viscous_force,
    stable_step,
)
from landlab_coulomb.physics.sources import add_mass_and_momentum, add_scalar
from landlab_coulomb.raster.neighbours import CLOSED, CORE
from landlab_coulomb.state import FlowState, Sources, zeros_bed_geometry

G = 9.80665


def _parameters(viscosity=0.0, curvature=False, dry=1e-6, dx=1.0, dy=2.0):
    return Parameters(
        order=2, curvature=curvature, pressure_mode=False, first_term=False,
        density=2000.0, gravity=G, dry_thickness=dry, dx=dx, dy=dy,
        diffusivity=0.0, drag_coefficient=0.0, viscosity=viscosity,
        denominator_floor=0.5, rheology=COULOMB,
    )  # fmt: skip


@pytest.mark.parametrize("order", [1, 2])
def test_bed_slope_force(order):
    """-g_0 H grad(b), with the stage's input H in a wet cell at order 2 (the
    after-flux H in a cell wetted during the stage) and only the change of H at
    order 1 (the rest of the bed force is in the fluxes)."""
    g0, h_in, h_after, bx, by = 9.0, 2.0, 2.5, -0.5, 0.25
    fx, fy = bed_slope_force(order, g0, h_in, h_after, bx, by, 1e-6)
    weight = h_in if order == 2 else h_after - h_in
    assert fx == pytest.approx(-g0 * weight * bx, rel=1e-15)
    assert fy == pytest.approx(-g0 * weight * by, rel=1e-15)
    assert fx > 0.0 > fy  # downhill is +x and -y here
    # A cell wetted during the stage: the arriving mass.
    fx, _ = bed_slope_force(order, g0, 1e-7, h_after, bx, by, 1e-6)
    weight = h_after if order == 2 else h_after - 1e-7
    assert fx == pytest.approx(-g0 * weight * bx, rel=1e-15)


def test_reconstructed_bed_slope_and_tilt():
    """In a wet cell the bed slope is (eta - H difference) / dx and the tilt
    b_x d(eta)/dx; in a dry one the bed gradient and b_x^2."""
    assert reconstructed_bed_slope(1.0, 0.3, 0.1, 9.0, 2.0, 1e-6) == pytest.approx(0.1)
    assert reconstructed_bed_slope(0.0, 0.3, 0.1, 0.7, 2.0, 1e-6) == 0.7
    assert free_surface_tilt(1.0, 0.5, 0.4, 2.0, 1e-6) == pytest.approx(0.1)
    assert free_surface_tilt(1e-7, 0.5, 0.4, 2.0, 1e-6) == 0.25


def _viscous_scene(shape=(7, 7), bx=0.0, by=0.0):
    rows, cols = np.indices(shape).astype(float)
    kinds = np.full(shape, CORE, dtype=np.int8)
    kinds[0, :] = kinds[-1, :] = kinds[:, 0] = kinds[:, -1] = CLOSED
    geometry = zeros_bed_geometry(shape)
    geometry.slope_x[:] = bx
    geometry.slope_y[:] = by
    geometry.cos_theta[:] = 1.0 / math.sqrt(1.0 + bx * bx + by * by)
    return rows, cols, kinds, geometry


def test_lateral_viscous_force_of_a_quadratic_profile():
    """u = x^2 + 3 y^2 on a flat bed: lap(u) = 2 + 6 = 8 exactly (dx = 1, dy = 2),
    times (v_f mu / rho) H; v has none. A dry cell feels nothing."""
    rows, cols, kinds, geometry = _viscous_scene()
    x, y = cols * 1.0, rows * 2.0
    thickness = np.full(kinds.shape, 1.5)
    state = FlowState(
        thickness, x**2 + 3 * y**2, np.ones(kinds.shape), np.zeros((0,) + kinds.shape)
    )
    nu = kinematic_viscosity(0.4, 0.5, 2000.0)
    fx, fy = lateral_viscous_force(state, kinds, geometry, _parameters(nu), 3, 3)
    assert fx == pytest.approx(nu * 1.5 * 8.0, rel=1e-12)
    assert fy == 0.0
    thickness[3, 3] = 0.0
    assert lateral_viscous_force(state, kinds, geometry, _parameters(nu), 3, 3) == (
        0.0,
        0.0,
    )


def test_lateral_viscous_force_along_a_plane():
    """On a plane of gradient (b_x, 0) the along-bed Laplacian of u = x^2 is
    (1 - cos^2 b_x^2) 2 = 2 cos^2: the bed-parallel distance is x / cos."""
    bx = math.tan(math.radians(30.0))
    rows, cols, kinds, geometry = _viscous_scene(bx=bx)
    state = FlowState(
        np.ones(kinds.shape),
        cols**2,
        np.zeros(kinds.shape),
        np.zeros((0,) + kinds.shape),
    )
    fx, _ = lateral_viscous_force(
        state, kinds, geometry, _parameters(1.0, dy=1.0), 3, 3
    )
    assert fx == pytest.approx(2.0 * 0.75, rel=1e-12)


def test_viscous_stable_step():
    assert stable_step(0.5, 1.0, 2.0) == pytest.approx(0.9 / (2 * 0.5 * 1.25))


def test_sources_add_rates_times_dt():
    shape = (3, 3)
    rates = np.arange(9.0).reshape(shape)
    sources = Sources(True, rates, 2 * rates, 3 * rates, np.stack([rates, -rates]))
    h, qx, qy = add_mass_and_momentum(sources, 1, 2, 0.5, 1.0, 2.0, 3.0)
    assert (h, qx, qy) == (1.0 + 2.5, 2.0 + 5.0, 3.0 + 7.5)
    assert add_scalar(sources, 1, 1, 2, 0.5, 4.0) == 4.0 - 2.5
    off = sources._replace(active=False)
    assert add_mass_and_momentum(off, 1, 2, 0.5, 1.0, 2.0, 3.0) == (1.0, 2.0, 3.0)
    assert add_scalar(off, 1, 1, 2, 0.5, 4.0) == 4.0


def test_resist_basal_motion_coulomb():
    """Flat bed, tan(phi) (1 - lambda) = 0.5: the speed drops by 0.5 g0 dt; a
    cell whose impulse is below the capacity stops; a dry cell has no
    velocity."""
    geometry = zeros_bed_geometry((3, 3))
    p = _parameters()
    u, v = resist_basal_motion(p, geometry, 1, 1, 1.0, 3.0, 4.0, 0.0, 0.0, 0.5, G, 0.1)
    assert math.hypot(u, v) == pytest.approx(5.0 - 0.5 * G * 0.1, rel=1e-14)
    assert u / v == pytest.approx(0.75)
    assert resist_basal_motion(p, geometry, 1, 1, 1.0, 0.3, 0.4, 0, 0, 0.5, G, 0.2) == (
        0.0,
        0.0,
    )
    assert resist_basal_motion(
        p, geometry, 1, 1, 1e-7, 3.0, 4.0, 0, 0, 0.5, G, 0.1
    ) == (
        0.0,
        0.0,
    )


def test_centripetal_term_and_curvature_in_friction():
    """u^T (grad grad b) u = b_xx u^2 + b_yy v^2 + 2 b_xy u v; on a concave bed
    (b_xx > 0) it raises the normal stress and so the friction."""
    geometry = zeros_bed_geometry((3, 3))
    geometry.curvature_xx[1, 1] = 0.02
    geometry.curvature_yy[1, 1] = -0.01
    geometry.curvature_xy[1, 1] = 0.005
    assert centripetal_term(geometry, 1, 1, 3.0, 2.0) == pytest.approx(
        0.02 * 9 - 0.01 * 4 + 2 * 0.005 * 6
    )
    flat = resist_basal_motion(
        _parameters(), geometry, 1, 1, 1.0, 10.0, 0.0, 10.0, 0.0, 0.5, G, 0.1
    )
    curved = resist_basal_motion(
        _parameters(curvature=True),
        geometry,
        1,
        1,
        1.0,
        10.0,
        0.0,
        10.0,
        0.0,
        0.5,
        G,
        0.1,
    )
    # Normal stress factor 1 + b_xx u^2 / g = 1 + 2 / g.
    assert 10.0 - curved[0] == pytest.approx(
        (10.0 - flat[0]) * (1 + 2.0 / G), rel=1e-12
    )
