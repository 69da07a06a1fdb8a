"""A box-constrained convex quadratic problem with a tridiagonal M-matrix.

Physics-free: given ``n`` cells of step ``s_j > 0`` in a chain, and on its
``n + 1`` faces the strains ``d*`` and bounds ``lower <= F <= upper``, find

    min_F  1/2 F^T A F + F^T d*,   lower <= F <= upper,

where ``A`` is tridiagonal with ``A_ff = s_{f-1} + s_f`` and ``A_{f,f+1} =
-s_f``, so that ``d* + A F`` is the strain after the forces act (``u_j = u*_j +
s_j (F_j - F_{j+1})``). The optimality conditions are those of a contact
problem: a face at its lower bound only if its post-step strain is >= 0, at its
upper bound only if <= 0, strictly inside only if it is 0. It is solved exactly
by a primal-dual active-set iteration (Hintermueller, Ito & Kunisch 2002) with
one tridiagonal solve per iteration, from a warm start, with a projected
Gauss-Seidel fallback that never raises the objective
(``docs/decisions/bounded-line-projection.md``).
:mod:`landlab_coulomb.physics.internal_stress` uses it for earth pressure and
transverse shear.
"""

import numpy as np
from numba import njit

# Relative round-off accepted in the optimality conditions; sweeps of the
# fallback. The active-set iteration may take up to 4 per face before it: where
# a first solve overshoots many bounds it releases them a few at a time.
_ROUND_OFF = 1e-10
_FALLBACK_SWEEPS = 200

#: Scratch rows that :func:`bounded_chain_forces` needs.
WORK_ROWS = 8


@njit(cache=True, error_model="numpy")
def _tridiagonal_solve(sub, diag, sup, rhs, out):
    """Thomas algorithm; ``diag`` and ``rhs`` are overwritten."""
    n = diag.shape[0]
    for i in range(1, n):
        w = sub[i] / diag[i - 1]
        diag[i] -= w * sup[i - 1]
        rhs[i] -= w * rhs[i - 1]
    out[n - 1] = rhs[n - 1] / diag[n - 1]
    for i in range(n - 2, -1, -1):
        out[i] = (rhs[i] - sup[i] * out[i + 1]) / diag[i]


@njit(cache=True, error_model="numpy")
def bounded_chain_forces(step, strain, lower, upper, force, active, work):
    """Forces on the faces of a chain of ``n`` cells: the bounded problem's solution.

    Parameters
    ----------
    step : ndarray, shape (n,)
        ``s_j = dt / inertia_j`` of each cell (> 0).
    strain : ndarray, shape (n + 1,)
        ``u_j - u_{j-1}`` before the projection on faces ``0..n``; face 0 is the
        chain's low end and face ``n`` its high end, whose outside neighbour is
        immovable.
    lower, upper : ndarray, shape (n + 1,)
        Bounds of each face's force; ``lower == upper`` fixes it.
    force : ndarray, shape (n + 1,)
        On input a first guess (clipped to the bounds; the last step's forces
        make the iteration short), on output the forces.
    active : ndarray, shape (n + 1,)
        The active set: -1 at the lower bound, 1 at the upper one, 0 locked.
        On input a first guess (any other value: none), used with ``force``; on
        output the final set (2 where the iteration did not settle).
    work : ndarray, shape (8, n + 1) or wider
        Scratch space.

    Returns
    -------
    int
        Active-set iterations, or -1 if the iteration did not settle; the
        forces are then those of a projected Gauss-Seidel fallback, which
        never add kinetic energy.

    Examples
    --------
    Two columns, 2 and 1 m/s, each of inertia 1 (``s = dt = 1``), whose shared
    face may carry at most 0.2: the faster one gives 0.2 to the slower.

    >>> import numpy as np
    >>> step = np.array([1.0, 1.0])
    >>> strain = np.array([0.0, -1.0, 0.0])
    >>> bound = np.array([0.0, 0.2, 0.0])
    >>> force, active, work = np.zeros(3), np.full(3, 2.0), np.empty((8, 3))
    >>> _ = bounded_chain_forces(step, strain, -bound, bound, force, active, work)
    >>> [round(float(f), 12) + 0.0 for f in force]
    [0.0, 0.2, 0.0]

    With a larger capacity the face locks: the impulse equalises the two.

    >>> force[:], active[:], bound[1] = 0.0, 2.0, 2.0
    >>> _ = bounded_chain_forces(step, strain, -bound, bound, force, active, work)
    >>> [round(float(f), 12) + 0.0 for f in force]
    [0.0, 0.5, 0.0]
    """
    nf = strain.shape[0]
    n = nf - 1
    between_walls = lower[0] < upper[0] and lower[n] < upper[n]
    diag0, state, new_state = work[4, :nf], work[5, :nf], work[6, :nf]
    previous = work[7, :nf]
    for f in range(nf):
        left = step[f - 1] if f > 0 else 0.0
        right = step[f] if f < n else 0.0
        diag0[f] = left + right
        force[f] = min(max(force[f], lower[f]), upper[f])
    guess = _objective(strain, force, diag0, step) <= 0.0
    if not guess:
        # A first guess worse than no force at all is no help.
        for f in range(nf):
            force[f] = min(max(0.0, lower[f]), upper[f])
    _classify(strain, force, diag0, step, lower, upper, new_state)
    for f in range(nf):
        # The last active set is a better start than the clipped last forces,
        # whose bounds have moved a little.
        known = active[f] == -1.0 or active[f] == 0.0 or active[f] == 1.0
        if guess and known and lower[f] < upper[f]:
            new_state[f] = active[f]
    for f in range(nf):
        state[f] = previous[f] = 2.0  # no earlier states
    for iteration in range(1, 4 * nf + 21):
        # A state that comes back after two iterations is a cycle between two
        # active sets that each hold one of two faces at its bound with zero
        # strain (degenerate, as between two walls): the optimum holds both.
        cycle = True
        for f in range(nf):
            if new_state[f] != previous[f]:
                cycle = False
                break
        all_free = True
        for f in range(nf):
            previous[f] = state[f]
            if not (cycle and new_state[f] == 0.0):
                state[f] = new_state[f]
            if state[f] != 0.0:
                all_free = False
        if between_walls and all_free:
            _lock_between_walls(step, strain, lower, upper, force)
        else:
            _solve_active_set(step, strain, lower, upper, state, diag0, work, force)
        if _optimal(strain, force, diag0, step, lower, upper, state):
            for f in range(nf):
                active[f] = state[f]
            return iteration
        _classify(strain, force, diag0, step, lower, upper, new_state)
        unchanged = True
        for f in range(nf):
            if new_state[f] != state[f]:
                unchanged = False
                break
        if unchanged:
            break
    _projected_gauss_seidel(strain, diag0, step, lower, upper, force)
    for f in range(nf):
        active[f] = 2.0
    return -1


@njit(cache=True, error_model="numpy")
def _objective(strain, force, diag0, step):
    """``1/2 F^T A F + F^T d*``: the kinetic-energy change the forces make
    (per density; the projection's objective)."""
    nf = strain.shape[0]
    total = 0.0
    for f in range(nf):
        g = _post_step_strain(strain, force, diag0, step, f, nf - 1)
        total += 0.5 * force[f] * (g + strain[f])
    return total


@njit(cache=True, error_model="numpy")
def _projected_gauss_seidel(strain, diag0, step, lower, upper, force):
    """Fallback where the active-set iteration does not settle: projected
    Gauss-Seidel from no force, which lowers the objective at every update, so
    the kinetic energy never grows (the answer is approximate)."""
    nf = strain.shape[0]
    for f in range(nf):
        force[f] = min(max(0.0, lower[f]), upper[f])
    for _ in range(_FALLBACK_SWEEPS):
        for f in range(nf):
            if lower[f] == upper[f]:
                continue
            g = _post_step_strain(strain, force, diag0, step, f, nf - 1)
            force[f] = min(max(force[f] - g / diag0[f], lower[f]), upper[f])


@njit(cache=True, error_model="numpy")
def _solve_active_set(step, strain, lower, upper, state, diag0, work, force):
    """Forces with the faces of ``state`` != 0 at their bounds and the others
    locked (zero post-step strain): one tridiagonal solve."""
    nf = strain.shape[0]
    n = nf - 1
    sub, diag, sup, rhs = work[0, :nf], work[1, :nf], work[2, :nf], work[3, :nf]
    for f in range(nf):
        if state[f] == 0:
            sub[f] = -step[f - 1] if f > 0 else 0.0
            diag[f] = diag0[f]
            sup[f] = -step[f] if f < n else 0.0
            rhs[f] = -strain[f]
        else:
            sub[f] = 0.0
            diag[f] = 1.0
            sup[f] = 0.0
            rhs[f] = lower[f] if state[f] < 0 else upper[f]
    _tridiagonal_solve(sub, diag, sup, rhs, force)


@njit(cache=True, error_model="numpy")
def _lock_between_walls(step, strain, lower, upper, force):
    """Every face locked between two walls: all cells stop, and the forces are
    fixed up to a uniform pressure ``c``, which moves nothing. ``c`` is the value
    nearest 0 (k = 1) that keeps every force within its bounds, if any does."""
    nf = strain.shape[0]
    velocity = 0.0
    force[0] = 0.0
    for j in range(nf - 1):
        velocity += strain[j]
        force[j + 1] = force[j] + velocity / step[j]
    low = -np.inf
    high = np.inf
    for f in range(nf):
        low = max(low, lower[f] - force[f])
        high = min(high, upper[f] - force[f])
    shift = min(max(0.0, low), high) if low <= high else 0.5 * (low + high)
    for f in range(nf):
        force[f] += shift


@njit(cache=True, inline="always", error_model="numpy")
def _post_step_strain(strain, force, diag0, step, f, n):
    """``g_f = d*_f + (A F)_f``: face f's strain after the projection."""
    g = strain[f] + diag0[f] * force[f]
    if f > 0:
        g -= step[f - 1] * force[f - 1]
    if f < n:
        g -= step[f] * force[f + 1]
    return g


@njit(cache=True, error_model="numpy")
def _optimal(strain, force, diag0, step, lower, upper, state):
    """Whether the forces of ``state`` meet the Coulomb rules to round-off.

    Tested directly rather than by an unchanged active set: where a bound is
    reached exactly with zero strain (a cell locked between two walls), round-off
    would otherwise flip that face between two equally good states forever.
    """
    nf = strain.shape[0]
    n = nf - 1
    strain_tol, force_tol = _tolerances(strain, force, diag0, lower, upper)
    for f in range(nf):
        if lower[f] == upper[f]:
            continue
        g = _post_step_strain(strain, force, diag0, step, f, n)
        if force[f] < lower[f] - force_tol or force[f] > upper[f] + force_tol:
            return False
        if state[f] < 0 and g < -strain_tol:
            return False
        if state[f] > 0 and g > strain_tol:
            return False
        if state[f] == 0 and abs(g) > strain_tol:
            return False
    return True


@njit(cache=True, inline="always", error_model="numpy")
def _tolerances(strain, force, diag0, lower, upper):
    """Round-off scales of the post-step strain and of the forces: the strain
    sums terms as large as ``A_ff |F_f|``, which grow along a locked chain."""
    strain_scale = 0.0
    force_scale = 0.0
    for f in range(strain.shape[0]):
        strain_scale = max(strain_scale, abs(strain[f]), diag0[f] * abs(force[f]))
        force_scale = max(force_scale, abs(lower[f]), abs(upper[f]))
    return _ROUND_OFF * strain_scale, _ROUND_OFF * force_scale


@njit(cache=True, inline="always", error_model="numpy")
def _classify(strain, force, diag0, step, lower, upper, new_state):
    """Next active set from ``F - g / A_ff`` (``g = d* + A F``: the post-step
    strain): -1 at the lower bound, 1 at the upper one, 0 locked."""
    nf = strain.shape[0]
    n = nf - 1
    for f in range(nf):
        if lower[f] == upper[f]:
            new_state[f] = -1
            continue
        g = _post_step_strain(strain, force, diag0, step, f, n)
        trial = force[f] - g / diag0[f]
        if trial < lower[f]:
            new_state[f] = -1
        elif trial > upper[f]:
            new_state[f] = 1
        else:
            new_state[f] = 0


# -- the cyclic chain -----------------------------------------------------------
#
# A periodic line of n cells has n faces: face f lies between cells f - 1
# (mod n) and f, and ``u_j = u*_j + s_j (F_j - F_{j+1})`` with F_n = F_0. ``A``
# is then cyclic tridiagonal and singular: a uniform F moves nothing
# (``docs/decisions/cyclic-chains.md``).


@njit(cache=True, error_model="numpy")
def bounded_cycle_forces(step, strain, lower, upper, force, active, work):
    """Forces on the ``n`` faces of a cyclic chain of ``n >= 2`` cells: the
    bounded problem's solution.

    As :func:`bounded_chain_forces`, with face ``f`` between cells ``f - 1``
    (mod ``n``) and ``f``, so that ``step``, ``strain``, ``lower``, ``upper``,
    ``force`` and ``active`` all have shape ``(n,)``; there is no end face.
    With one face at a bound the problem is an open chain between that face's
    two sides, solved as a tridiagonal system; with every face locked all cells
    reach the inertia-weighted mean velocity and the forces are fixed up to a
    uniform value, the one nearest 0 within the bounds if any is.

    Examples
    --------
    Two cells of a ring at 2 and 1 m/s exchange momentum through both their
    faces; each face carries at most 0.2:

    >>> import numpy as np
    >>> step = np.array([1.0, 1.0])
    >>> strain = np.array([1.0, -1.0])  # u_0 - u_1, u_1 - u_0
    >>> bound = np.array([0.2, 0.2])
    >>> force, active, work = np.zeros(2), np.full(2, 2.0), np.empty((8, 2))
    >>> _ = bounded_cycle_forces(step, strain, -bound, bound, force, active, work)
    >>> [round(float(f), 12) + 0.0 for f in force]
    [-0.2, 0.2]
    """
    n = strain.shape[0]
    diag0, state, new_state = work[4, :n], work[5, :n], work[6, :n]
    previous = work[7, :n]
    for f in range(n):
        diag0[f] = step[f - 1] + step[f]  # step[-1]: the last cell
        force[f] = min(max(force[f], lower[f]), upper[f])
    guess = _cyclic_objective(strain, force, diag0, step) <= 0.0
    if not guess:
        for f in range(n):
            force[f] = min(max(0.0, lower[f]), upper[f])
    _cyclic_classify(strain, force, diag0, step, lower, upper, new_state)
    for f in range(n):
        known = active[f] == -1.0 or active[f] == 0.0 or active[f] == 1.0
        if guess and known and lower[f] < upper[f]:
            new_state[f] = active[f]
    for f in range(n):
        state[f] = previous[f] = 2.0
    for iteration in range(1, 4 * n + 21):
        cycle = True
        for f in range(n):
            if new_state[f] != previous[f]:
                cycle = False
                break
        all_free = True
        for f in range(n):
            previous[f] = state[f]
            if not (cycle and new_state[f] == 0.0):
                state[f] = new_state[f]
            if state[f] != 0.0:
                all_free = False
        if all_free:
            _lock_cycle(step, strain, lower, upper, force)
        else:
            _solve_cyclic_active_set(
                step, strain, lower, upper, state, diag0, work, force
            )
        if _cyclic_optimal(strain, force, diag0, step, lower, upper, state):
            for f in range(n):
                active[f] = state[f]
            return iteration
        _cyclic_classify(strain, force, diag0, step, lower, upper, new_state)
        unchanged = True
        for f in range(n):
            if new_state[f] != state[f]:
                unchanged = False
                break
        if unchanged:
            break
    _cyclic_projected_gauss_seidel(strain, diag0, step, lower, upper, force)
    for f in range(n):
        active[f] = 2.0
    return -1


@njit(cache=True, inline="always", error_model="numpy")
def _cyclic_post_step_strain(strain, force, diag0, step, f, n):
    """``g_f = d*_f + (A F)_f`` on a cycle: face f's strain after the projection."""
    high = f + 1 if f + 1 < n else 0
    return (
        strain[f] + diag0[f] * force[f] - step[f - 1] * force[f - 1]
        - step[f] * force[high]
    )  # fmt: skip


@njit(cache=True, error_model="numpy")
def _cyclic_objective(strain, force, diag0, step):
    """``1/2 F^T A F + F^T d*`` on a cycle (the kinetic-energy change)."""
    n = strain.shape[0]
    total = 0.0
    for f in range(n):
        g = _cyclic_post_step_strain(strain, force, diag0, step, f, n)
        total += 0.5 * force[f] * (g + strain[f])
    return total


@njit(cache=True, error_model="numpy")
def _cyclic_projected_gauss_seidel(strain, diag0, step, lower, upper, force):
    """The fallback of :func:`_projected_gauss_seidel` on a cycle."""
    n = strain.shape[0]
    for f in range(n):
        force[f] = min(max(0.0, lower[f]), upper[f])
    for _ in range(_FALLBACK_SWEEPS):
        for f in range(n):
            if lower[f] == upper[f]:
                continue
            g = _cyclic_post_step_strain(strain, force, diag0, step, f, n)
            force[f] = min(max(force[f] - g / diag0[f], lower[f]), upper[f])


@njit(cache=True, error_model="numpy")
def _solve_cyclic_active_set(step, strain, lower, upper, state, diag0, work, force):
    """Forces with the faces of ``state`` != 0 at their bounds and the others
    locked, at least one at a bound: the faces after the first bound face
    ``k``, in order ``k + 1 .. k + n - 1``, form an open tridiagonal system
    with ``F_k`` on both ends."""
    n = strain.shape[0]
    k = 0
    while state[k] == 0:
        k += 1
    force[k] = lower[k] if state[k] < 0 else upper[k]
    m = n - 1
    sub, diag, sup, rhs = work[0, :m], work[1, :m], work[2, :m], work[3, :m]
    for i in range(m):
        f = k + 1 + i
        if f >= n:
            f -= n
        if state[f] == 0:
            sub[i] = -step[f - 1]
            diag[i] = diag0[f]
            sup[i] = -step[f]
            rhs[i] = -strain[f]
            if i == 0:
                rhs[i] += step[f - 1] * force[k]
                sub[i] = 0.0
            if i == m - 1:
                rhs[i] += step[f] * force[k]
                sup[i] = 0.0
        else:
            sub[i] = 0.0
            diag[i] = 1.0
            sup[i] = 0.0
            rhs[i] = lower[f] if state[f] < 0 else upper[f]
    _tridiagonal_solve(sub, diag, sup, rhs, rhs)
    for i in range(m):
        f = k + 1 + i
        if f >= n:
            f -= n
        force[f] = rhs[i]


@njit(cache=True, error_model="numpy")
def _lock_cycle(step, strain, lower, upper, force):
    """Every face of a cycle locked: all cells reach the inertia-weighted mean
    velocity, and the forces are fixed up to a uniform ``c``, which moves
    nothing; ``c`` is the value nearest 0 that keeps every force within its
    bounds, if any does."""
    n = strain.shape[0]
    # Velocities relative to cell 0, and their mean weighted by 1 / s_j.
    velocity = 0.0
    weighted = 0.0
    weight = 0.0
    for j in range(n):
        if j > 0:
            velocity += strain[j]
        weighted += velocity / step[j]
        weight += 1.0 / step[j]
    mean = weighted / weight
    velocity = 0.0
    force[0] = 0.0
    for j in range(n - 1):
        if j > 0:
            velocity += strain[j]
        force[j + 1] = force[j] + (velocity - mean) / step[j]
    low = -np.inf
    high = np.inf
    for f in range(n):
        low = max(low, lower[f] - force[f])
        high = min(high, upper[f] - force[f])
    shift = min(max(0.0, low), high) if low <= high else 0.5 * (low + high)
    for f in range(n):
        force[f] += shift


@njit(cache=True, error_model="numpy")
def _cyclic_optimal(strain, force, diag0, step, lower, upper, state):
    """:func:`_optimal` on a cycle."""
    n = strain.shape[0]
    strain_tol, force_tol = _tolerances(strain, force, diag0, lower, upper)
    for f in range(n):
        if lower[f] == upper[f]:
            continue
        g = _cyclic_post_step_strain(strain, force, diag0, step, f, n)
        if force[f] < lower[f] - force_tol or force[f] > upper[f] + force_tol:
            return False
        if state[f] < 0 and g < -strain_tol:
            return False
        if state[f] > 0 and g > strain_tol:
            return False
        if state[f] == 0 and abs(g) > strain_tol:
            return False
    return True


@njit(cache=True, error_model="numpy")
def _cyclic_classify(strain, force, diag0, step, lower, upper, new_state):
    """:func:`_classify` on a cycle."""
    n = strain.shape[0]
    for f in range(n):
        if lower[f] == upper[f]:
            new_state[f] = -1
            continue
        g = _cyclic_post_step_strain(strain, force, diag0, step, f, n)
        trial = force[f] - g / diag0[f]
        if trial < lower[f]:
            new_state[f] = -1
        elif trial > upper[f]:
            new_state[f] = 1
        else:
            new_state[f] = 0
