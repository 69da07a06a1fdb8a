"""The cyclic variant of the bounded tridiagonal problem
(``bounded_cycle_forces``): the forces of a periodic grid line, whose last face
joins its last cell to its first (issue 9, item 4, looped seams)."""

import numpy as np
import pytest

from landlab_coulomb.linalg.bounded_tridiagonal import bounded_cycle_forces


def _velocities(step, velocity, force):
    """u_j = u*_j + s_j (F_j - F_{j+1}), F_n = F_0."""
    return velocity + step * (force - np.roll(force, -1))


def _strain(velocity):
    """Face f: u_f - u_{f-1} (mod n)."""
    return velocity - np.roll(velocity, 1)


def _dense_pgs(step, strain, lower, upper, sweeps=200000, tol=1e-15):
    """The same QP, min 1/2 F^T A F + F^T d*, with the dense cyclic A, by
    projected Gauss-Seidel to convergence."""
    n = step.size
    a = np.zeros((n, n))
    for j in range(n):  # cell j sits between faces j and j + 1
        d = np.zeros(n)
        d[j] += 1.0
        d[(j + 1) % n] -= 1.0
        a += step[j] * np.outer(d, d)
    force = np.clip(np.zeros(n), lower, upper)
    for _ in range(sweeps):
        change = 0.0
        for f in range(n):
            if lower[f] == upper[f]:
                continue
            g = strain[f] + a[f] @ force
            new = min(max(force[f] - g / a[f, f], lower[f]), upper[f])
            change = max(change, abs(new - force[f]))
            force[f] = new
        if change < tol:
            break
    return force


def _random_ring(rng, n, capacity_scale):
    mass = rng.uniform(0.5, 3.0, n)
    step = 0.1 / mass
    velocity = rng.normal(0.0, 1.0, n)
    capacity = capacity_scale * rng.uniform(0.0, 1.0, n)
    shift = rng.uniform(-0.5, 0.5, n) * capacity  # k_act - 1 < 0 < k_pass - 1
    lower = -capacity + shift * (shift < 0)
    upper = capacity + shift * (shift > 0)
    return step, velocity, lower, upper


def _solve(step, velocity, lower, upper, force=None, active=None):
    n = step.size
    force = np.zeros(n) if force is None else force
    active = np.full(n, 2.0) if active is None else active
    iterations = bounded_cycle_forces(
        step, _strain(velocity), lower, upper, force, active, np.empty((8, n))
    )
    return iterations, force, active


@pytest.mark.parametrize("seed", range(20))
@pytest.mark.parametrize("capacity_scale", [0.02, 0.3, 10.0])
def test_against_dense_projected_gauss_seidel(seed, capacity_scale):
    """Velocities after the projection equal those of the dense QP solved by
    projected Gauss-Seidel to convergence (the forces are unique only up to a
    uniform value when every face locks); momentum is conserved to round-off
    and kinetic energy never rises."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 13))
    step, velocity, lower, upper = _random_ring(rng, n, capacity_scale)
    iterations, force, _ = _solve(step, velocity, lower, upper)
    assert iterations > 0
    assert np.all(force >= lower - 1e-12) and np.all(force <= upper + 1e-12)
    after = _velocities(step, velocity, force)
    reference = _velocities(
        step, velocity, _dense_pgs(step, _strain(velocity), lower, upper)
    )
    np.testing.assert_allclose(after, reference, atol=1e-8)
    mass = 1.0 / step
    assert (mass * after).sum() == pytest.approx(
        (mass * velocity).sum(), abs=1e-13 * (mass * np.abs(velocity)).sum()
    )
    assert (mass * after**2).sum() <= (mass * velocity**2).sum() * (1 + 1e-14)


def test_all_locked_ring_moves_with_its_mean():
    """Capacities far above what is needed: every cell ends at the
    inertia-weighted mean velocity, and the uniform part of the forces is the
    one nearest 0 (here 0 is admissible, so the forces are the smallest)."""
    rng = np.random.default_rng(7)
    step, velocity, _, _ = _random_ring(rng, 9, 1.0)
    bound = np.full(9, 1e3)
    iterations, force, active = _solve(step, velocity, -bound, bound)
    assert iterations == 1 and np.all(active == 0.0)
    mass = 1.0 / step
    mean = (mass * velocity).sum() / mass.sum()
    np.testing.assert_allclose(_velocities(step, velocity, force), mean, atol=1e-13)


@pytest.mark.parametrize("seed", range(10))
def test_rotation_of_the_ring_rotates_the_answer(seed):
    """Numbering the ring from another cell changes nothing but the numbering
    (to round-off): the cycle has no ends."""
    rng = np.random.default_rng(100 + seed)
    n = 11
    step, velocity, lower, upper = _random_ring(rng, n, 0.3)
    _, force, _ = _solve(step, velocity, lower, upper)
    after = _velocities(step, velocity, force)
    k = int(rng.integers(1, n))
    r = lambda a: np.roll(a, -k)  # noqa: E731
    _, force_r, _ = _solve(r(step), r(velocity), r(lower), r(upper))
    np.testing.assert_allclose(
        _velocities(r(step), r(velocity), force_r), r(after), atol=1e-12
    )


def test_warm_start_is_one_iteration():
    """The last forces and active set start the iteration: solving again from
    them settles in one iteration, to the same forces."""
    rng = np.random.default_rng(3)
    step, velocity, lower, upper = _random_ring(rng, 12, 0.3)
    _, force, active = _solve(step, velocity, lower, upper)
    again, force2, _ = _solve(step, velocity, lower, upper, force.copy(), active.copy())
    assert again == 1
    np.testing.assert_allclose(force2, force, atol=1e-13)
