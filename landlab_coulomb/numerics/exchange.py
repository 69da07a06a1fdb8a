"""Inter-cell Coulomb stresses: earth pressure (24)/(25) and transverse shear (30).

Both are applied as bounded momentum exchanges between neighbouring cells after the
hyperbolic (k = 1) update and before basal friction (DESIGN section 3):

- **Earth pressure.** At each face the deviatoric pressure Pi lies in
  [(k_act - 1) P, (k_pass - 1) P], with P = (1 - lambda) g_0 H^2 / 2 the face's
  depth-integrated solid pressure (per unit density). Pi is the value that stops
  the normal strain across the face, clipped to that interval: the active limit
  while the face still extends, the passive limit while it still compresses,
  otherwise the value that locks it. An explicit switch on the sign of the strain
  rate chatters at grid scale and makes a collapsing column thicken under
  refinement (``docs/earth_pressure_stability.md``); it is kept only for that
  study.
- **Transverse Coulomb shear.** (30) depth-integrated: at most
  k P sin(phi_int) on the face, opposing the tangential velocity difference, and
  capped so that it can at most equalise the two velocities. It conserves
  momentum, never adds kinetic energy and needs no sgn(dv/dy). At a closed wall
  the same stress acts against the cell's slip.

Each exchange is computed from the post-flux velocities independently per face
(Jacobi); the caps use a quarter of the equalising impulse, since a velocity
component receives exchanges through four faces, which makes each update a convex
combination of pairwise equalisations.
"""

from numba import njit, prange

from . import CLOSED, CORE, GHOST

# Fraction of the equalising (locking) impulse that one face may exchange.
RELAXATION = 0.25


@njit(cache=True, inline="always", error_model="numpy")
def _is_cell(kind):
    return kind == CORE or kind == GHOST


@njit(cache=True, inline="always", error_model="numpy")
def locked_deviatoric_pressure(jump, mobility, dt, spacing, lower, upper):
    """Deviatoric face pressure that stops the normal velocity jump, clipped.

    ``jump`` is ``u_n(right) - u_n(left)`` (m/s), ``mobility`` is
    ``1/H_left + 1/H_right`` (1/m); the pressure ``Pi`` (m3/s2) changes the jump
    by ``dt Pi mobility / spacing``.

    Examples
    --------
    An extending face that the active limit cannot stop gets the active limit:

    >>> locked_deviatoric_pressure(1.0, 2.0, 0.1, 1.0, -0.5, 2.0)
    -0.5

    A slowly compressing face is locked (a quarter of the equalising value):

    >>> locked_deviatoric_pressure(-0.01, 2.0, 0.1, 1.0, -0.5, 2.0)
    0.0125
    """
    target = -RELAXATION * jump * spacing / (dt * mobility)
    return min(max(target, lower), upper)


@njit(cache=True, inline="always", error_model="numpy")
def capped_shear_impulse(jump, mobility, capacity):
    """Impulse (m2/s) on the left cell from a tangential jump ``u_t(R) - u_t(L)``.

    At most ``capacity`` (the stress times dt / spacing) and at most the quarter
    of the equalising impulse; the right cell receives the opposite.

    Examples
    --------
    >>> capped_shear_impulse(2.0, 1.0, 10.0), capped_shear_impulse(-2.0, 1.0, 0.1)
    (0.5, -0.1)
    """
    magnitude = min(capacity, RELAXATION * abs(jump) / mobility)
    return magnitude if jump > 0.0 else -magnitude


@njit(cache=True, parallel=True, error_model="numpy")
def lateral_exchange(
    direction, dt, explicit_switch, thickness, u, v, in_u, in_v, ratio,
    static_gravity, k_active, k_passive, sin_internal_friction, kinds,
    dry_thickness, spacing, r0, r1, c0, c1, normal_impulse, shear_impulse,
):  # fmt: skip
    """Earth-pressure and shear impulses on the faces on the high side of cells.

    ``thickness``, ``u``, ``v`` are the post-flux state; ``in_u``, ``in_v`` the
    stage input (a face between two cells at rest there keeps k = 1 and no shear,
    like the static-interface rule). ``ratio`` is lambda, or ``None``-like zeros.
    Results, per face (m2/s): ``normal_impulse`` is taken from the left cell's and
    given to the right cell's normal momentum; ``shear_impulse`` is given to the
    left cell's tangential momentum and taken from the right's.
    """
    dr = direction
    dc = 1 - direction
    nrows, ncols = thickness.shape
    for r in prange(r0, r1):
        for c in range(c0, c1):
            normal_impulse[r, c] = 0.0
            shear_impulse[r, c] = 0.0
            rr = r + dr
            cr = c + dc
            if rr >= nrows or cr >= ncols:
                continue
            left_cell = _is_cell(kinds[r, c])
            right_cell = _is_cell(kinds[rr, cr])
            if left_cell and right_cell:
                if (
                    in_u[r, c] == 0.0
                    and in_v[r, c] == 0.0
                    and in_u[rr, cr] == 0.0
                    and in_v[rr, cr] == 0.0
                ):
                    continue
                h_l = thickness[r, c]
                h_r = thickness[rr, cr]
                if h_l <= dry_thickness or h_r <= dry_thickness:
                    continue
                if direction == 0:
                    un_l, ut_l, un_r, ut_r = u[r, c], v[r, c], u[rr, cr], v[rr, cr]
                    jump_in = in_u[rr, cr] - in_u[r, c]
                else:
                    un_l, ut_l, un_r, ut_r = v[r, c], u[r, c], v[rr, cr], u[rr, cr]
                    jump_in = in_v[rr, cr] - in_v[r, c]
                h_face = min(h_l, h_r)
                effective = 1.0 - 0.5 * (ratio[r, c] + ratio[rr, cr])
                g_face = 0.5 * (static_gravity[r, c] + static_gravity[rr, cr])
                pressure = 0.5 * effective * g_face * h_face * h_face
                if pressure <= 0.0:
                    continue
                k_act = 0.5 * (k_active[r, c] + k_active[rr, cr])
                k_pass = 0.5 * (k_passive[r, c] + k_passive[rr, cr])
                mobility = 1.0 / h_l + 1.0 / h_r
                if explicit_switch:
                    k = k_act if jump_in > 0.0 else k_pass
                    deviatoric = (k - 1.0) * pressure
                else:
                    deviatoric = locked_deviatoric_pressure(
                        un_r - un_l, mobility, dt, spacing,
                        (k_act - 1.0) * pressure, (k_pass - 1.0) * pressure,
                    )  # fmt: skip
                    k = 1.0 + deviatoric / pressure
                normal_impulse[r, c] = dt * deviatoric / spacing
                sin_phi = 0.5 * (
                    sin_internal_friction[r, c] + sin_internal_friction[rr, cr]
                )
                capacity = dt * k * pressure * sin_phi / spacing
                shear_impulse[r, c] = capped_shear_impulse(
                    ut_r - ut_l, mobility, capacity
                )
                continue
            # A closed wall resists the slip of the core cell beside it.
            if left_cell and kinds[r, c] == CORE and kinds[rr, cr] == CLOSED:
                rc, cc, sign = r, c, 1.0
            elif right_cell and kinds[rr, cr] == CORE and kinds[r, c] == CLOSED:
                rc, cc, sign = rr, cr, -1.0
            else:
                continue
            if in_u[rc, cc] == 0.0 and in_v[rc, cc] == 0.0:
                continue
            h = thickness[rc, cc]
            if h <= dry_thickness:
                continue
            slip = v[rc, cc] if direction == 0 else u[rc, cc]
            pressure = 0.5 * (1.0 - ratio[rc, cc]) * static_gravity[rc, cc] * h * h
            capacity = dt * pressure * sin_internal_friction[rc, cc] / spacing
            # The wall is the other side at rest: jump = 0 - slip seen from the
            # cell's side; the stored impulse goes to the left cell.
            impulse = capped_shear_impulse(-slip, 1.0 / h, capacity)
            shear_impulse[r, c] = impulse if sign > 0.0 else -impulse
