"""The bounded tridiagonal problem of the inter-cell projection
(``landlab_coulomb.linalg.bounded_tridiagonal``): the chain forces of earth
pressure and transverse shear."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from landlab_coulomb.linalg.bounded_tridiagonal import (
    _projected_gauss_seidel,
    bounded_chain_forces,
)


def _post_strain(step, strain, force):
    """Strain after the projection: u_j = u*_j + s_j (F_j - F_{j+1})."""
    n = step.size
    change = step * (force[:n] - force[1:])
    g = strain.copy()
    g[:n] += change  # cell j is above face j ...
    g[1:] -= change  # ... and below face j + 1
    return g


@pytest.mark.parametrize(
    "masses, speeds, capacity",
    [
        ((2.0, 1.0), (3.0, 0.0), 0.5),  # slides: capacity below the lock
        ((2.0, 1.0), (3.0, 0.0), 5.0),  # locks
        ((1.0, 4.0), (-1.0, 2.0), 0.7),
        ((1.0, 4.0), (-1.0, 2.0), 70.0),
    ],
)
def test_two_columns_by_hand(masses, speeds, capacity):
    """Two columns of inertia m1, m2 with speeds u1, u2 share one face of
    capacity tau (times dt = 1). By hand the impulse is
    J = min(tau, m1 m2 |u1 - u2| / (m1 + m2)) towards the slower one; it at
    most equalises the two, conserves momentum and loses kinetic energy."""
    m = np.array(masses)
    u = np.array(speeds)
    step = 1.0 / m
    strain = np.array([0.0, u[1] - u[0], 0.0])
    bound = np.array([0.0, capacity, 0.0])
    force = np.zeros(3)
    work = np.empty((8, 3))
    assert (
        bounded_chain_forces(
            step, strain, -bound, bound, force, np.full(force.size, 2.0), work
        )
        > 0
    )
    reduced = m[0] * m[1] / m.sum()
    impulse = min(capacity, reduced * abs(u[1] - u[0]))
    expected = np.sign(u[0] - u[1]) * impulse
    assert force[1] == pytest.approx(expected, rel=1e-12, abs=1e-14)
    assert force[0] == 0.0 and force[2] == 0.0
    new = u + step * (force[:2] - force[1:])
    assert (m * new).sum() == pytest.approx((m * u).sum(), rel=1e-14, abs=1e-14)
    assert (m * new**2).sum() <= (m * u**2).sum()
    if capacity >= reduced * abs(u[1] - u[0]):
        assert new[0] == pytest.approx(new[1], rel=1e-12)
    else:
        assert (new[1] - new[0]) * (u[1] - u[0]) > 0.0


def _random_chain(rng, n, walls):
    """A random chain as the component meets them: some cells at rest (zero
    strain on faces between them), bounds that may be symmetric (shear) or
    one-sided, and a random first guess."""
    inertia = 10.0 ** rng.uniform(-2.0, 1.0, n)
    step = rng.uniform(0.01, 1.0) / inertia
    velocity = rng.normal(0.0, 1.0, n) * (rng.random(n) < 0.6)
    strain = np.diff(np.concatenate(([0.0], velocity, [0.0])))
    pressure = 10.0 ** rng.uniform(-2.0, 1.0, n + 1)
    upper = rng.uniform(0.0, 3.0, n + 1) * pressure
    lower = -upper if rng.random() < 0.5 else -rng.uniform(0.0, 1.0, n + 1) * pressure
    for f, is_wall in ((0, walls[0]), (n, walls[1])):
        if not is_wall:
            lower[f] = upper[f] = 0.0
    guess = rng.normal(0.0, 1.0, n + 1) * pressure
    return inertia, step, velocity, strain, lower, upper, guess


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    walls=st.sampled_from([(False, False), (True, False), (True, True)]),
    warm=st.booleans(),
)
def test_chain_forces_satisfy_the_coulomb_rules(seed, walls, warm):
    """100 random chains per example (1-12 cells, some at rest, cold or warm
    start, the warm one with a random active set): the iteration settles every
    time; every face force lies within its bounds; at the lower bound the face
    still extends (post-step strain >= 0), at the upper bound it still
    compresses (<= 0), strictly inside it locks
    (strain 0, to 1e-9 of the strain scale). Internal forces conserve momentum
    (free ends) and the kinetic energy never grows. (An earlier version cycled
    between two walls on about 1 chain in 130, and its fallback then added up
    to 276 times the kinetic energy.)"""
    rng = np.random.default_rng(seed)
    for _ in range(100):
        n = int(rng.integers(1, 13))
        inertia, step, velocity, strain, lower, upper, guess = _random_chain(
            rng, n, walls
        )
        force = guess if warm else np.zeros(n + 1)
        # A warm start also guesses an active set (2: no guess).
        active = rng.integers(-1, 3, n + 1).astype(float)
        if not warm:
            active[:] = 2.0
        work = np.empty((8, n + 1))
        iterations = bounded_chain_forces(
            step, strain, lower, upper, force, active, work
        )
        assert iterations > 0
        assert np.all(force >= lower - 1e-14) and np.all(force <= upper + 1e-14)
        g = _post_strain(step, strain, force)
        tol = 1e-9 * max(np.abs(strain).max(), np.abs(force).max() * step.max(), 1.0)
        free = upper > lower
        at_lower = free & np.isclose(force, lower, rtol=1e-12, atol=1e-14)
        at_upper = free & np.isclose(force, upper, rtol=1e-12, atol=1e-14)
        at_upper &= ~at_lower
        inside = free & ~at_lower & ~at_upper
        assert np.all(g[at_lower] >= -tol)
        assert np.all(g[at_upper] <= tol)
        assert np.all(np.abs(g[inside]) <= tol)
        new = velocity + step * (force[:n] - force[1:])
        if not any(walls):
            momentum = (inertia * velocity).sum()
            assert (inertia * new).sum() == pytest.approx(momentum, abs=1e-12)
        energy = (inertia * velocity**2).sum()
        assert (inertia * new**2).sum() <= energy * (1 + 1e-12) + 1e-300


def test_long_locked_chain_settles_at_once():
    """3000 cells creeping at 1 mm/s against a wall with a large passive
    capacity lock and stop in one iteration. (With a tolerance that ignored the
    round-off of A F, which grows along a locked chain, such chains never met
    the optimality test and took about 4n iterations.)"""
    rng = np.random.default_rng(0)
    n = 3000
    step = rng.uniform(0.005, 0.02, n)
    velocity = 1e-3 * (1.0 + 0.01 * rng.random(n))
    strain = np.diff(np.concatenate(([0.0], velocity, [0.0])))
    lower, upper = np.full(n + 1, -1e3), np.full(n + 1, 1e6)
    lower[0] = upper[0] = 0.0
    force = np.zeros(n + 1)
    work = np.empty((8, n + 1))
    assert (
        bounded_chain_forces(
            step, strain, lower, upper, force, np.full(force.size, 2.0), work
        )
        == 1
    )
    new = velocity + step * (force[:n] - force[1:])
    assert np.abs(new).max() < 1e-12


def test_fallback_never_adds_kinetic_energy():
    """The projected Gauss-Seidel fallback, started from no force, lowers the
    projection's objective (the kinetic-energy change) at every update, so it
    is never above 0, whatever the chain."""
    rng = np.random.default_rng(1)
    for _ in range(500):
        n = int(rng.integers(1, 13))
        walls = (bool(rng.random() < 0.7), bool(rng.random() < 0.7))
        inertia, step, velocity, strain, lower, upper, _ = _random_chain(rng, n, walls)
        diag = np.concatenate(([0.0], step)) + np.concatenate((step, [0.0]))
        force = np.zeros(n + 1)
        _projected_gauss_seidel(strain, diag, step, lower, upper, force)
        assert np.all(force >= lower) and np.all(force <= upper)
        new = velocity + step * (force[:n] - force[1:])
        energy = (inertia * velocity**2).sum()
        assert (inertia * new**2).sum() <= energy * (1 + 1e-12) + 1e-300


def test_chain_between_two_walls_locks():
    """A chain squeezed between two walls with a generous passive capacity
    comes to rest: the singular direction (a uniform force moves nothing) is
    handled."""
    step = np.full(4, 0.5)
    velocity = np.array([1.0, -2.0, 0.5, 3.0])
    strain = np.diff(np.concatenate(([0.0], velocity, [0.0])))
    force = np.zeros(5)
    bound = np.full(5, 100.0)
    work = np.empty((8, 5))
    assert (
        bounded_chain_forces(
            step, strain, -bound, bound, force, np.full(force.size, 2.0), work
        )
        > 0
    )
    new = velocity + step * (force[:4] - force[1:])
    np.testing.assert_allclose(new, 0.0, atol=1e-9)


def test_forces_far_below_the_velocities_keep_their_precision():
    """A channel's cross-stream shear at lambda close to 1: velocities of 0.1
    m/s, bounds of 1e-17. The forces a locked face carries are as small as
    the round-off of the velocities, so a solve that summed velocities from
    the chain's end (a rigid-block solve tried for speed) never settled here;
    the elimination settles at once."""
    n = 20
    velocity = 0.1 * np.sin(np.pi * (np.arange(n) + 0.5) / n)
    strain = np.diff(np.concatenate(([0.0], velocity, [0.0])))
    bound = 2e-17 * np.sin(np.pi * np.arange(n + 1) / n)
    step = np.full(n, 0.8)
    force, active, work = np.zeros(n + 1), np.full(n + 1, 2.0), np.empty((8, n + 1))
    iterations = bounded_chain_forces(step, strain, -bound, bound, force, active, work)
    assert 0 < iterations <= 3
    assert np.all(np.abs(force) <= bound * (1.0 + 1e-9))
