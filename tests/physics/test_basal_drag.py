"""Basal viscous drag by exponential integration
(``landlab_coulomb.physics.basal_drag``)."""

import math

import numpy as np
import pytest

from landlab_coulomb.parameters import Parameters
from landlab_coulomb.physics.basal_drag import basal_drag_step
from landlab_coulomb.physics.basal_rheology import COULOMB
from landlab_coulomb.raster.neighbours import CLOSED, CORE
from landlab_coulomb.raster.wet_region import all_columns
from landlab_coulomb.state import BedGeometry, FlowState

G = 9.80665


def _kinds_with_perimeter(shape, perimeter):
    kinds = np.full(shape, CORE, dtype=np.int8)
    kinds[0, :] = kinds[-1, :] = kinds[:, 0] = kinds[:, -1] = perimeter
    return kinds


def test_basal_drag_step_pure_decay():
    """No other forcing (u_step = u_old): u <- exp(-b dt) u_old with
    b = 3 v_f mu / (rho h^2), h = cos(theta) H; a cell at rest stays at rest.

    H = 0.5, cos = 0.8 (h = 0.4), coefficient 0.012 m2/s, dt = 2:
    b dt = 0.012 * 2 / 0.16 = 0.15.
    """
    shape = (3, 4)
    kinds = _kinds_with_perimeter(shape, CLOSED)
    h = np.zeros(shape)
    h[1, 1] = h[1, 2] = 0.5
    u = np.zeros(shape)
    v = np.zeros(shape)
    u[1, 1], v[1, 1] = 1.5, -0.5
    old_u, old_v = u.copy(), v.copy()
    geom = BedGeometry(*(np.zeros(shape) for _ in range(5)), np.full(shape, 0.8))
    parameters = Parameters(
        order=2, curvature=True, pressure_mode=False, first_term=False,
        density=2000.0, gravity=G, dry_thickness=1e-6, dx=1.0, dy=1.0,
        diffusivity=0.0, drag_coefficient=0.012, viscosity=0.0,
        denominator_floor=0.5, rheology=COULOMB,
    )  # fmt: skip
    basal_drag_step(
        FlowState(h, u, v, np.zeros((0, *shape))), old_u, old_v, geom, kinds,
        parameters, 2.0, (0, 3, 0, 4), all_columns(shape),
    )  # fmt: skip
    decay = math.exp(-0.15)
    assert u[1, 1] == pytest.approx(1.5 * decay, rel=1e-14)
    assert v[1, 1] == pytest.approx(-0.5 * decay, rel=1e-14)
    assert u[1, 2] == 0.0 and v[1, 2] == 0.0
