"""The rest test of the Coulomb closure (``landlab_coulomb.physics.rest``).

One core row on a flat bed, g_0 = 10, lambda = 0, dx = 1, 1 m cells, a stage
of dt = 0.1 s: a cell's step is dt / (H dx) = 0.1 per unit force, so the
speed a face can take from it is 0.1 times the force it can add. The face
between two 1 m cells has P = g_0 H^2 / 2 = 5 and, with k_pass = 3, room for
(k_pass - 1) P = 10 of deviatoric force: a speed of 1 m/s, halved by SAFETY.
"""

import numpy as np
import pytest

from landlab_coulomb.parameters import Materials, Parameters
from landlab_coulomb.physics.basal_rheology import COULOMB
from landlab_coulomb.physics.rest import SAFETY, creep_is_held
from landlab_coulomb.raster.neighbours import CLOSED, CORE
from landlab_coulomb.state import (
    BedGeometry,
    CellCoefficients,
    FlowState,
    StressMemory,
)

DT = 0.1


def _row(u, capacity, trial_speed, face_force=0.0):
    """Cells 1..n of a row between closed nodes; ``capacity`` and
    ``trial_speed`` per cell are the last stage's friction record."""
    n = len(u)
    shape = (3, n + 2)
    kinds = np.full(shape, CLOSED, dtype=np.int8)
    kinds[1, 1:-1] = CORE
    thickness = np.zeros(shape)
    thickness[1, 1:-1] = 1.0
    x_velocity = np.zeros(shape)
    x_velocity[1, 1:-1] = u
    state = FlowState(thickness, x_velocity, np.zeros(shape), np.zeros((0, *shape)))
    record = np.zeros((2, *shape))
    record[0, 1, 1:-1] = capacity
    record[1, 1, 1:-1] = trial_speed
    zero = np.zeros(shape)
    geometry = BedGeometry(zero, zero, zero, zero, zero, np.ones(shape))
    coefficients = CellCoefficients(np.full(shape, 10.0), zero, zero)
    materials = Materials(zero, np.full(shape, 0.5), np.full(shape, 3.0), zero)
    normal = np.full(shape, face_force)
    memory = StressMemory(normal, zero, np.full(shape, 2.0), np.full(shape, 2.0))
    parameters = Parameters(
        order=2, curvature=False, pressure_mode=False, first_term=False,
        density=2000.0, gravity=10.0, dry_thickness=1e-6, dx=1.0, dy=1.0,
        diffusivity=0.0, drag_coefficient=0.0, viscosity=0.0,
        denominator_floor=0.5, rheology=COULOMB,
    )  # fmt: skip
    return creep_is_held(
        state, kinds, coefficients, materials, geometry, (memory, memory), record,
        DT, parameters, (1, 2, 1, n + 1),
    )  # fmt: skip


def test_a_creeping_cell_leans_on_its_held_neighbour():
    """Cell 1 creeps at 0.01 m/s towards cell 2, which friction holds with a
    reserve of 0.3 m/s; its own capacity is 0.2 m/s, so its trial speed was
    0.21 and it needs 0.01 of the face: held."""
    assert _row([0.01, 0.0], [0.2, 0.5], [0.21, 0.2])


def test_creep_away_from_the_neighbour_is_not_held():
    """The same cell moving the other way has a wall behind it, not a held
    neighbour: nothing holds it."""
    assert not _row([-0.01, 0.0], [0.2, 0.5], [0.21, 0.2])


def test_a_moving_neighbour_holds_nothing():
    assert not _row([0.01, 1e-9], [0.2, 0.5], [0.21, 0.5])


def test_the_face_bound_of_24_limits_the_support():
    """The face can add at most (k_pass - 1) P = 10 less what it carries, over
    SAFETY: a speed of 0.1 (10 - 8) / SAFETY = 0.1 m/s when it carries 8.
    0.09 m/s is held, 0.11 m/s is not."""
    room = 0.1 * (10.0 - 8.0) / SAFETY
    assert _row([0.9 * room, 0.0], [0.2, 5.0], [0.2 + 0.9 * room, 0.2], 8.0)
    assert not _row([1.1 * room, 0.0], [0.2, 5.0], [0.2 + 1.1 * room, 0.2], 8.0)


def test_the_neighbours_reserve_limits_the_support():
    """The neighbour takes the same speed as the cell it stops (equal
    thickness); with a reserve of 0.05 m/s it stops up to 0.025 m/s."""
    assert _row([0.02, 0.0], [0.2, 0.3], [0.22, 0.25])
    assert not _row([0.03, 0.0], [0.2, 0.3], [0.23, 0.25])


def test_two_cells_leaning_on_one_neighbour_share_its_reserve():
    """Cells 1 and 3 both lean on cell 2 (reserve 0.05 m/s): each alone at
    0.02 m/s would be held, both together ask 0.04 of 0.025."""
    assert _row([0.02, 0.0, 0.0], [0.2, 0.3, 0.2], [0.22, 0.25, 0.2])
    assert not _row([0.02, 0.0, -0.02], [0.2, 0.3, 0.2], [0.22, 0.25, 0.22])


@pytest.mark.parametrize("u", [[0.0, 0.0], [0.0, 0.0, 0.0]])
def test_nothing_moving_is_not_a_rest_found(u):
    """The test answers for creep: with nothing moving there is nothing to
    stop (the stepper's own rule decides)."""
    assert not _row(u, [0.2] * len(u), [0.0] * len(u))
