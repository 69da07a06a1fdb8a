"""The bounded inter-cell projection of earth pressure and transverse shear
(``landlab_coulomb.physics.internal_stress``), and the explicit sign switch it
replaces (``benchmarks/explicit_switch.py``)."""

import numpy as np
import pytest
from explicit_switch import explicit_switch_pass

from landlab_coulomb.parameters import Materials
from landlab_coulomb.physics.internal_stress import internal_stress_pass
from landlab_coulomb.raster.neighbours import CLOSED, CORE, OPEN
from landlab_coulomb.raster.wet_region import all_columns
from landlab_coulomb.state import BedGeometry, CellCoefficients, StressMemory


def _flat(shape, cos_theta):
    """A bed geometry with the given cos(theta) and no slopes (metric 1)."""
    zero = np.zeros(shape)
    return BedGeometry(zero, zero, zero, zero, zero, np.full(shape, cos_theta))


def _strip(h, u, v=None, walls=(False, False), ends=CORE):
    """One core row of cells between two rows of closed nodes (3 x n + 2), its
    ends closed (``walls``) or else ``ends``: dry core cells (free ends) or
    OPEN."""
    n = len(h)
    shape = (3, n + 2)
    kinds = np.full(shape, CLOSED, dtype=np.int8)
    kinds[1, 1:-1] = CORE
    if not walls[0]:
        kinds[1, 0] = ends
    if not walls[1]:
        kinds[1, -1] = ends
    thickness = np.zeros(shape)
    thickness[1, 1:-1] = h
    velocity = np.zeros(shape)
    velocity[1, 1:-1] = u
    other = np.zeros(shape)
    if v is not None:
        other[1, 1:-1] = v
    return kinds, thickness, velocity, other


def _pass(direction, shear, kinds, thickness, velocity, start=None,
          k_act=0.5, k_pass=3.0, sin_phi=0.5, normal=None, dt=0.1,
          cos_theta=1.0, explicit_switch=False):  # fmt: skip
    """One pass with g_0 = 10, lambda = 0, no forces or active set remembered
    but ``normal``; ``explicit_switch`` runs the sign switch on the strain of
    ``start`` instead of the projection (its unsettled count is then None)."""
    shape = kinds.shape
    normal = np.zeros(shape) if normal is None else normal
    coefficients = CellCoefficients(
        np.full(shape, 10.0), np.zeros(shape), np.zeros(shape)
    )
    materials = Materials(
        np.zeros(shape), np.full(shape, k_act), np.full(shape, k_pass),
        np.full(shape, sin_phi),
    )  # fmt: skip
    memory = StressMemory(
        normal, np.zeros(shape), np.full(shape, 2.0), np.full(shape, 2.0)
    )
    region = (1, shape[0] - 1, 1, shape[1] - 1)
    if explicit_switch:
        return explicit_switch_pass(
            direction, thickness, coefficients, kinds, materials,
            _flat(shape, cos_theta), velocity, np.zeros(shape), start, memory, dt,
            1e-6, 1.0, region,
        ), normal  # fmt: skip
    return internal_stress_pass(
        direction, shear, thickness, coefficients, kinds, materials,
        _flat(shape, cos_theta), velocity, np.zeros(shape), memory, dt, 1e-6, 1.0,
        region, all_columns(shape[::-1] if direction else shape), True,
    ), normal  # fmt: skip


def test_pass_active_pull_between_two_spreading_columns():
    """Two 2 m columns (g_0 = 10, lambda = 0) moving apart at -1 and +1 m/s.
    P = g_0 H^2 / 2 = 20 per face; the active force (k_act - 1) P = -10 pulls
    them together by s F = (0.1 / 2) 10 = 0.5 m/s each: still extending, so
    the face stays active. Momentum is conserved."""
    kinds, h, u, _ = _strip([2.0, 2.0], [-1.0, 1.0])
    unsettled, normal = _pass(0, False, kinds, h, u)
    assert unsettled == 0
    np.testing.assert_allclose(u[1, 1:3], [-0.5, 0.5], rtol=1e-14)
    assert normal[1, 1] == pytest.approx(-10.0, rel=1e-14)
    assert normal[1, 0] == 0.0 and normal[1, 2] == 0.0  # free ends


def test_pass_locks_what_the_active_bound_can_stop():
    """The same columns moving apart at -0.2 and +0.2 m/s: the active capacity
    (0.5 m/s each) exceeds what is needed, so the face locks with F = -4."""
    kinds, h, u, _ = _strip([2.0, 2.0], [-0.2, 0.2])
    _, normal = _pass(0, False, kinds, h, u)
    np.testing.assert_allclose(u[1, 1:3], [0.0, 0.0], atol=1e-14)
    assert normal[1, 1] == pytest.approx(-4.0, rel=1e-12)


def test_pass_explicit_switch_overshoots():
    """The explicit switch applies the full active force to the same slow
    pair and reverses the strain: -0.2 + 0.5 = +0.3 (the chatter of
    docs/earth_pressure_stability.md)."""
    kinds, h, u, _ = _strip([2.0, 2.0], [-0.2, 0.2])
    _pass(0, False, kinds, h, u, u.copy(), explicit_switch=True)
    np.testing.assert_allclose(u[1, 1:3], [0.3, -0.3], rtol=1e-12)


def test_pass_passive_push_against_a_wall():
    """A 2 m column moving at 2 m/s into a closed wall: the wall face is
    compressing, so it carries the passive force (k_pass - 1) P = 40, which
    slows the column by s F = 0.05 * 40 = 2 m/s: exactly to rest (the bound is
    reached and the face locks)."""
    kinds, h, u, _ = _strip([2.0], [2.0], walls=(False, True))
    _, normal = _pass(0, False, kinds, h, u)
    assert u[1, 1] == pytest.approx(0.0, abs=1e-12)
    assert normal[1, 1] == pytest.approx(40.0, rel=1e-12)


def test_pass_transverse_shear_two_columns_by_hand():
    """Transverse shear on an x face acts on v. Columns of 2 m and 1 m
    (inertia 2 and 1 per unit face, dt = 0.1) with v = 3 and 0 m/s on a bed
    with cos(theta) = 0.8. The face pressure is the harmonic mean of P = g_0
    H^2 / 2 = 20 and 5, i.e. 8; the normal solve left F = -2 on the face, so
    k P = P + F = 6 and tau = sin(phi_int) cos(theta) k P = 0.5 * 0.8 * 6 =
    2.4. The impulse dt tau = 0.24 is below the locking impulse (2/3) * 3 = 2:
    v becomes 3 - 0.24/2 and 0 + 0.24. Momentum is conserved, kinetic energy
    drops."""
    kinds, h, _, v = _strip([2.0, 1.0], [0.0, 0.0], v=[3.0, 0.0])
    normal = np.zeros(h.shape)
    normal[1, 1] = -2.0
    before = v.copy()
    _pass(0, True, kinds, h, v, normal=normal, cos_theta=0.8)
    np.testing.assert_allclose(v[1, 1:3], [3.0 - 0.12, 0.24], rtol=1e-13)
    assert (h * v).sum() == pytest.approx((h * before).sum(), rel=1e-15)
    assert (h * v**2).sum() < (h * before**2).sum()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_all_four_passes_conserve_momentum_on_a_grid(seed):
    """A random wet patch (some cells dry, some at rest) on a 12 x 14 grid
    with open edges: earth pressure along rows and columns, then transverse
    shear, as the component applies them. Internal forces only: the momentum
    sum(H u), sum(H v) is unchanged to round-off and the kinetic energy does
    not grow."""
    rng = np.random.default_rng(seed)
    shape = (12, 14)
    kinds = np.full(shape, 1, dtype=np.int8)
    kinds[1:-1, 1:-1] = CORE
    h = np.where(rng.random(shape) < 0.8, rng.uniform(0.1, 3.0, shape), 0.0)
    h[kinds != CORE] = 0.0
    u = np.where(h > 0, rng.normal(0, 2, shape), 0.0)
    v = np.where(h > 0, rng.normal(0, 2, shape), 0.0)
    at_rest = (rng.random(shape) < 0.2) & (h > 0)
    u[at_rest] = 0.0
    v[at_rest] = 0.0  # cells at rest take part like the others
    ratio = rng.uniform(0.0, 0.9, shape)
    g0 = rng.uniform(8.0, 10.0, shape)
    k_act = np.full(shape, 0.4)
    k_pass = np.full(shape, 2.5)
    sin_phi = np.full(shape, 0.55)
    normal = [np.zeros(shape), np.zeros(shape)]
    shear_forces = [rng.normal(0.0, 1.0, shape) for _ in range(2)]  # any guess
    active = [[rng.integers(-1, 3, shape).astype(float) for _ in range(2)]] * 2
    coefficients = CellCoefficients(g0, ratio, np.zeros(shape))
    materials = Materials(np.zeros(shape), k_act, k_pass, sin_phi)
    memory = [
        StressMemory(normal[d], shear_forces[d], active[0][d], active[1][d])
        for d in (0, 1)
    ]
    start = (u.copy(), v.copy())
    before = ((h * u).sum(), (h * v).sum(), (h * (u**2 + v**2)).sum())
    region = (1, shape[0] - 1, 1, shape[1] - 1)
    for shear in (False, True):
        for direction in (0, 1):
            component = direction if not shear else 1 - direction
            unsettled = internal_stress_pass(
                direction, shear, h, coefficients, kinds, materials,
                _flat(shape, 0.9), (u, v)[component], (u, v)[1 - component],
                memory[direction], 0.05, 1e-6, 1.0, region,
                all_columns(shape[::-1] if direction else shape), True,
            )  # fmt: skip
            assert unsettled == 0
    scale = (h * (np.abs(start[0]) + np.abs(start[1]))).sum()
    assert abs((h * u).sum() - before[0]) < 1e-13 * scale
    assert abs((h * v).sum() - before[1]) < 1e-13 * scale
    assert (h * (u**2 + v**2)).sum() <= before[2] * (1 + 1e-13)
    assert (h * (u**2 + v**2)).sum() < 0.99 * before[2]


def test_pass_locked_bed_pushes_with_the_extra_pressure():
    """Where phi_bed >= phi_int, (25) gives one k > 1 (here 1.5) for both
    limits: the face carries the extra pressure (k - 1) P = 0.5 * 20 = 10
    whatever the strain, and it pushes two 2 m columns at rest apart by
    s F = 0.05 * 10 = 0.5 m/s each. Where k_act > 1 < k_pass only the part
    above k_act is projected, so the force never falls below (k_act - 1) P."""
    kinds, h, u, _ = _strip([2.0, 2.0], [0.0, 0.0])
    _, normal = _pass(0, False, kinds, h, u, k_act=1.5, k_pass=1.5)
    np.testing.assert_allclose(u[1, 1:3], [-0.5, 0.5], rtol=1e-14)
    assert normal[1, 1] == pytest.approx(10.0, rel=1e-14)
    kinds, h, u, _ = _strip([2.0, 2.0], [-3.0, 3.0])
    _, normal = _pass(0, False, kinds, h, u, k_act=1.2, k_pass=3.0)
    assert normal[1, 1] == pytest.approx(4.0, rel=1e-14)
    np.testing.assert_allclose(u[1, 1:3], [-3.2, 3.2], rtol=1e-14)


def test_pass_open_ends_carry_the_extra_pressure():
    """The same two columns at rest with k = 1.5 between open ends: the open
    faces carry (k - 1) P of their inside cell, 10, as the middle face does,
    so nothing moves (the material continues beyond an open edge); between
    dry ends they are pushed apart (above)."""
    kinds, h, u, _ = _strip([2.0, 2.0], [0.0, 0.0], ends=OPEN)
    _, normal = _pass(0, False, kinds, h, u, k_act=1.5, k_pass=1.5)
    np.testing.assert_array_equal(u[1, 1:3], [0.0, 0.0])
    np.testing.assert_allclose(normal[1, 0:3], [10.0, 10.0, 10.0], rtol=1e-14)
