"""Earth pressure k_act/pass (24)/(25) and transverse Coulomb shear (30).

Both are internal stresses of the granular solid that resist the relative motion
of neighbouring columns, bounded by Coulomb failure. They are applied as an
implicit, bounded inter-cell projection after the explicit stage update and
before basal friction (DESIGN section 3; derivation in ``docs/numerics.md``):

- **normal** (earth pressure): on each face the deviatoric force ``F`` (the
  depth-integrated lateral stress minus the hydrostatic part already in the HLL
  flux, per unit face length and density) lies in ``[(k_act - 1) P, (k_pass - 1)
  P]``, ``P = (1 - lambda) g_0 H^2 / 2``. It acts on the velocity component normal
  to the face.
- **shear**: on each face the tangential force lies in ``[-tau, tau]``,
  ``tau = sin(phi_int) cos(theta) k P`` with ``k = 1 + F / P`` from the normal
  solve: the depth-integrated (30), whose ``rho g_z h^2`` is ``cos(theta)`` times
  ``g_0 H^2`` on a plane. It acts on the tangential velocity component.

Along one grid row (or column) the cells form a chain. With ``s_j = dt / (H_j
dx)`` the post-step velocity is ``u_j = u*_j + s_j (F_{j-1/2} - F_{j+1/2})``. The
forces solve the box-constrained convex problem

    min_F  1/2 F^T A F + F^T d*,   lower <= F <= upper,

``A`` the tridiagonal M-matrix of the chain and ``d* = D u*`` the strain
increments ``u_j - u_{j-1}`` before the projection. Its optimality conditions are
the Coulomb rules on every face: at the lower bound only if the face still
extends (or slides one way), at the upper bound only if it still compresses (or
slides the other way), in between only if the face locks. The projection
conserves momentum and never adds kinetic energy. It is solved exactly by a
primal-dual active-set iteration (Hintermueller, Ito & Kunisch 2002) with one
tridiagonal solve per iteration.

A closed neighbour is an immovable wall; a dry, open or looped neighbour ends the
chain freely. Material at rest is projected like the rest: a locked face takes
whatever k in [k_act, k_pass] holds it, which is what static Coulomb material
can do (k = 1 there lets a deposit creep; ``docs/numerics.md``).
"""

import numpy as np
from numba import njit, prange

from . import CLOSED, CORE

EARTH_PRESSURE_IMPLICIT = 0
EARTH_PRESSURE_EXPLICIT_SWITCH = 1

# Rows of a chain's scratch space: step, strain, initial strain, bounds (2),
# explicit part, forces, active set, and the 8 rows of bounded_chain_forces.
_SCRATCH_ROWS = 16

# Relative round-off accepted in the optimality conditions; sweeps of the
# fallback. The active-set iteration may take up to 4 per face before it: where
# a first solve overshoots many bounds it releases them a few at a time.
_ROUND_OFF = 1e-10
_FALLBACK_SWEEPS = 200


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
    """Face forces of a chain of ``n`` cells by the bounded projection.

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


@njit(cache=True, inline="always", error_model="numpy")
def _solid_pressure(thickness, ratio, static_gravity, r, c):
    """``P = (1 - lambda) g_0 H^2 / 2``: depth-integrated solid pressure per density."""
    h = thickness[r, c]
    return 0.5 * (1.0 - ratio[r, c]) * static_gravity[r, c] * h * h


@njit(cache=True, parallel=True, error_model="numpy")
def internal_stress_pass(
    direction, shear, mode, thickness, ratio, static_gravity, kinds,
    k_active, k_passive, sin_internal_friction, cos_theta, velocity, start_velocity,
    normal_force, shear_force, normal_active, shear_active, dt, dry_thickness,
    spacing, region,
):  # fmt: skip
    """Project one velocity component along the chains of one direction.

    ``direction`` 0: chains along rows, faces ``(r, c)|(r, c + 1)`` stored at
    ``[r, c]``; 1: along columns, faces ``(r, c)|(r + 1, c)``. ``shear`` False:
    earth pressure on the normal component, writing the face forces to
    ``normal_force``; True: transverse shear on the tangential component, with
    ``tau = sin(phi_int) cos(theta) (P + F)`` from the ``normal_force`` of the
    same faces.
    ``mode`` selects the implicit projection or, for stability studies only,
    the explicit sign switch on the strain of ``start_velocity`` (not used for
    shear). ``velocity`` is updated in place on the region's core cells.
    ``normal_force``/``shear_force`` and ``normal_active``/``shear_active`` keep
    each face's last forces and active sets, which start the next projection.

    Returns the number of chains whose active-set iteration did not settle.
    """
    r0, r1, c0, c1 = region
    if direction == 0:
        lines, first, last = (r0, r1), c0, c1
    else:
        lines, first, last = (c0, c1), r0, r1
    unsettled = np.zeros(lines[1] - lines[0], dtype=np.int64)
    for line in prange(lines[0], lines[1]):
        scratch = np.empty((_SCRATCH_ROWS, last - first + 2))
        position = first
        while position < last:
            if not _in_chain(
                kinds, thickness, dry_thickness, direction, line, position
            ):
                position += 1
                continue
            start = position
            while position < last and _in_chain(
                kinds, thickness, dry_thickness, direction, line, position
            ):
                position += 1
            unsettled[line - lines[0]] += _project_chain(
                direction, shear, mode, line, start, position, thickness, ratio,
                static_gravity, kinds, k_active, k_passive,
                sin_internal_friction, cos_theta, velocity, start_velocity,
                normal_force, shear_force, normal_active, shear_active, dt,
                spacing, scratch,
            )  # fmt: skip
    return unsettled.sum()


@njit(cache=True, inline="always", error_model="numpy")
def _face_pressure(thickness, ratio, static_gravity, ra, ca, rb, cb):
    """Harmonic mean of the two cells' ``P``: second order where ``P`` is smooth,
    and at most twice the thinner cell's, so that a thick cell cannot blow a
    thin neighbour away (the role of the hydrostatic reconstruction for k = 1)."""
    pa = _solid_pressure(thickness, ratio, static_gravity, ra, ca)
    pb = _solid_pressure(thickness, ratio, static_gravity, rb, cb)
    total = pa + pb
    return 2.0 * pa * pb / total if total > 0.0 else 0.0


@njit(cache=True, inline="always", error_model="numpy")
def _cell(direction, line, position):
    """(row, column) of ``position`` along grid line ``line``."""
    return (line, position) if direction == 0 else (position, line)


@njit(cache=True, inline="always", error_model="numpy")
def _in_chain(kinds, thickness, dry_thickness, direction, line, position):
    """Whether the cell at ``position`` of grid line ``line`` is a wet core cell."""
    r, c = _cell(direction, line, position)
    return kinds[r, c] == CORE and thickness[r, c] > dry_thickness


@njit(cache=True, error_model="numpy")
def _project_chain(
    direction, shear, mode, line, start, stop, thickness, ratio, static_gravity,
    kinds, k_active, k_passive, sin_internal_friction, cos_theta, velocity,
    start_velocity, normal_force, shear_force, normal_active, shear_active, dt,
    spacing, scratch,
):  # fmt: skip
    """Bounds, strains and the projection of the chain of cells ``start:stop``.

    Where ``k_act > 1`` (phi_bed near or above phi_int) the part ``(k_act - 1)
    P`` of the normal force is not a resistance but an extra pressure; it is
    applied as it is, and only the rest, ``[0, (k_pass - k_act) P]``, is
    projected, so that the projected bounds always contain 0.
    """
    n = stop - start
    nf = n + 1
    step = scratch[0, :n]
    strain, initial = scratch[1, :nf], scratch[2, :nf]
    lower, upper = scratch[3, :nf], scratch[4, :nf]
    base, force, active = scratch[5, :nf], scratch[6, :nf], scratch[7, :nf]
    work = scratch[8:]
    for j in range(n):
        r, c = _cell(direction, line, start + j)
        step[j] = dt / (thickness[r, c] * spacing)
    # Face f lies between chain cells f - 1 and f, at positions start - 1 + f
    # and start + f, and is stored at the first; the outside of face 0 and of
    # face n is a wall only if it is a closed node.
    for f in range(nf):
        ra, ca = _cell(direction, line, start - 1 + f)
        rb, cb = _cell(direction, line, start + f)
        lower[f] = upper[f] = base[f] = 0.0
        if f == 0 or f == n:
            rw, cw = (ra, ca) if f == 0 else (rb, cb)
            rc, cc = (rb, cb) if f == 0 else (ra, ca)
            if kinds[rw, cw] != CLOSED:
                continue
            pressure = _solid_pressure(thickness, ratio, static_gravity, rc, cc)
            k_act, k_pass = k_active[rc, cc], k_passive[rc, cc]
            sin_phi = sin_internal_friction[rc, cc]
            cos_bed = cos_theta[rc, cc]
        else:
            pressure = _face_pressure(thickness, ratio, static_gravity, ra, ca, rb, cb)
            k_act = 0.5 * (k_active[ra, ca] + k_active[rb, cb])
            k_pass = 0.5 * (k_passive[ra, ca] + k_passive[rb, cb])
            sin_phi = 0.5 * (
                sin_internal_friction[ra, ca] + sin_internal_friction[rb, cb]
            )
            cos_bed = 0.5 * (cos_theta[ra, ca] + cos_theta[rb, cb])
        if shear:
            # (30) acts on the bed-normal thickness h = cos(theta) H.
            tau = sin_phi * cos_bed * max(pressure + normal_force[ra, ca], 0.0)
            lower[f] = -tau
            upper[f] = tau
        else:
            base[f] = max(k_act - 1.0, 0.0) * pressure
            lower[f] = min(k_act - 1.0, 0.0) * pressure
            upper[f] = (k_pass - 1.0) * pressure - base[f]
    for j in range(n):
        r, c = _cell(direction, line, start + j)
        velocity[r, c] += step[j] * (base[j] - base[j + 1])
    for f in range(nf):
        low_r, low_c = _cell(direction, line, start - 1 + f)
        high_r, high_c = _cell(direction, line, start + f)
        low = velocity[low_r, low_c] if f > 0 else 0.0
        high = velocity[high_r, high_c] if f < n else 0.0
        strain[f] = high - low
        if mode == EARTH_PRESSURE_EXPLICIT_SWITCH:
            low = start_velocity[low_r, low_c] if f > 0 else 0.0
            high = start_velocity[high_r, high_c] if f < n else 0.0
            initial[f] = high - low
        # The last forces on these faces start the iteration.
        if shear:
            force[f] = shear_force[low_r, low_c]
            active[f] = shear_active[low_r, low_c]
        else:
            force[f] = normal_force[low_r, low_c] - base[f]
            active[f] = normal_active[low_r, low_c]
    unsettled = 0
    if shear or mode == EARTH_PRESSURE_IMPLICIT:
        if bounded_chain_forces(step, strain, lower, upper, force, active, work) < 0:
            unsettled = 1
    else:
        for f in range(nf):
            if initial[f] > 0.0:
                force[f] = lower[f]
            elif initial[f] < 0.0:
                force[f] = upper[f]
            else:
                force[f] = 0.0
    for j in range(n):
        r, c = _cell(direction, line, start + j)
        velocity[r, c] += step[j] * (force[j] - force[j + 1])
    for f in range(nf):
        r, c = _cell(direction, line, start - 1 + f)
        if shear:
            shear_force[r, c] = force[f]
            shear_active[r, c] = active[f]
        else:
            normal_force[r, c] = base[f] + force[f]
            normal_active[r, c] = active[f]
    return unsettled
