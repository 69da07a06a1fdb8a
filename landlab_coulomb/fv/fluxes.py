"""Face fluxes with hydrostatic reconstruction (Audusse et al. 2004).

One kernel serves both directions: ``direction=0`` computes the x faces between
``(r, c)`` and ``(r, c + 1)``; ``direction=1`` the y faces between ``(r, c)`` and
``(r + 1, c)``. Each face stores

- ``mass``: the mass flux ``H u_n`` (m2/s);
- ``momentum_left``/``momentum_right``: the normal-momentum flux seen by each side.
  They differ by the hydrostatic-reconstruction corrections, which carry the bed
  slope, and each side uses its own ``g_0`` (DESIGN section 2: a face-averaged
  ``g`` inside a conservative flux would add the ill-posed ``(H^2/2) grad g``);
- ``tangential``: tangential momentum upwinded on the mass flux (HLLC contact);
- ``scalar``: passive scalars (``p_bed``) upwinded the same way.
"""

from numba import njit, prange

from . import CORE, GHOST, OPEN
from .riemann import hll_flux, wall_momentum_flux


@njit(cache=True, inline="always", error_model="numpy")
def _is_cell(kind):
    return kind == CORE or kind == GHOST


@njit(cache=True, inline="always", error_model="numpy")
def _clear(face_mass, face_left, face_right, face_tangential, face_scalar, r, c):
    face_mass[r, c] = 0.0
    face_left[r, c] = 0.0
    face_right[r, c] = 0.0
    face_tangential[r, c] = 0.0
    for k in range(face_scalar.shape[0]):
        face_scalar[k, r, c] = 0.0


@njit(cache=True, inline="always", error_model="numpy")
def held_at_rest(dry, other_dry, riemann, own, coulomb, gravity, thickness, spacing):
    """Whether a cell at rest stays held on this face by its Coulomb capacity.

    The capacity ``(1 - lambda) tan(phi_bed) g_0 H dx`` (per unit face length and
    density) must absorb the difference between the Riemann momentum flux and
    the cell's own hydrostatic pressure; facing a dry cell, the whole own
    pressure (a free face), so that a cliff stands only while
    ``H / dx <= 2 (1 - lambda) tan(phi_bed)``. A dry cell has nothing to hold.

    Examples
    --------
    >>> held_at_rest(False, True, 0.0, 5.0, 0.5, 10.0, 1.0, 1.0)
    True
    >>> held_at_rest(False, True, 0.0, 5.0, 0.4, 10.0, 1.0, 1.0)
    False
    """
    if dry:
        return True
    excess = own if other_dry else abs(riemann - own)
    return excess <= coulomb * gravity * thickness * spacing


@njit(cache=True, parallel=True, error_model="numpy")
def face_fluxes(
    direction, order, state, bed, kinds, slopes, slope_s, static_gravity, coulomb,
    dry_thickness, spacing, region, faces, face_scalar,
):  # fmt: skip
    """Fluxes through the faces on the high side of the region's cells.

    ``state`` is ``(H, u, v, scalars)``, ``slopes`` ``(H, eta, u, v)`` slopes,
    ``faces`` the output ``(mass, momentum_left, momentum_right, tangential)``.

    ``spacing`` is the cell size normal to the faces, used to turn a cell's
    Coulomb capacity into a flux for the static-face rule.
    """
    thickness, u, v, scalars = state
    slope_h, slope_eta, slope_u, slope_v = slopes
    face_mass, face_left, face_right, face_tangential = faces
    r0, r1, c0, c1 = region
    dr = direction
    dc = 1 - direction
    half = 0.5 if order == 2 else 0.0
    nrows, ncols = thickness.shape
    ns = scalars.shape[0]
    for r in prange(r0, r1):
        for c in range(c0, c1):
            rr = r + dr
            cr = c + dc
            if rr >= nrows or cr >= ncols:
                continue
            k_left = kinds[r, c]
            k_right = kinds[rr, cr]
            left_is_cell = _is_cell(k_left)
            right_is_cell = _is_cell(k_right)
            if not (left_is_cell or right_is_cell) or (
                thickness[r, c] <= 0.0 and thickness[rr, cr] <= 0.0
            ):
                # Nothing crosses a face between two empty cells (most of the
                # margin around the wet region).
                _clear(
                    face_mass, face_left, face_right, face_tangential, face_scalar, r, c
                )
                continue
            if direction == 0:
                un_l, ut_l, un_r, ut_r = u[r, c], v[r, c], u[rr, cr], v[rr, cr]
                sn_l, st_l = slope_u[0, r, c], slope_v[0, r, c]
                sn_r, st_r = slope_u[0, rr, cr], slope_v[0, rr, cr]
            else:
                un_l, ut_l, un_r, ut_r = v[r, c], u[r, c], v[rr, cr], u[rr, cr]
                sn_l, st_l = slope_v[1, r, c], slope_u[1, r, c]
                sn_r, st_r = slope_v[1, rr, cr], slope_u[1, rr, cr]
            static_l = u[r, c] == 0.0 and v[r, c] == 0.0
            static_r = u[rr, cr] == 0.0 and v[rr, cr] == 0.0
            # Reconstructed face states: left cell's high side, right cell's low side.
            h_l = thickness[r, c] + half * slope_h[dr, r, c]
            h_r = thickness[rr, cr] - half * slope_h[dr, rr, cr]
            eta_l = bed[r, c] + thickness[r, c] + half * slope_eta[dr, r, c]
            eta_r = bed[rr, cr] + thickness[rr, cr] - half * slope_eta[dr, rr, cr]
            vn_l = 0.0 if static_l else un_l + half * sn_l
            vn_r = 0.0 if static_r else un_r - half * sn_r
            g_l = static_gravity[r, c]
            g_r = static_gravity[rr, cr]

            if left_is_cell and right_is_cell:
                b_star = max(eta_l - h_l, eta_r - h_r)
                hs_l = max(0.0, eta_l - b_star)
                hs_r = max(0.0, eta_r - b_star)
                if hs_l <= dry_thickness:
                    vn_l = 0.0
                if hs_r <= dry_thickness:
                    vn_r = 0.0
                g_face = 0.5 * (g_l + g_r)
                mass, momentum = hll_flux(hs_l, vn_l, hs_r, vn_r, g_face)
                left = momentum + 0.5 * (g_l * h_l * h_l - g_face * hs_l * hs_l)
                right = momentum + 0.5 * (g_r * h_r * h_r - g_face * hs_r * hs_r)
                # Cells at rest that their Coulomb capacity holds (DESIGN 3,
                # static-interface rule and faces at rest).
                dry_l = thickness[r, c] <= dry_thickness
                dry_r = thickness[rr, cr] <= dry_thickness
                own_l = 0.5 * g_l * h_l * h_l
                own_r = 0.5 * g_r * h_r * h_r
                holds_l = static_l and held_at_rest(
                    dry_l, dry_r, left, own_l, coulomb[r, c], g_l, thickness[r, c],
                    spacing,
                )  # fmt: skip
                holds_r = static_r and held_at_rest(
                    dry_r, dry_l, right, own_r, coulomb[rr, cr], g_r,
                    thickness[rr, cr], spacing,
                )  # fmt: skip
                # Static-interface rule: no mass crosses a face between two cells
                # at rest that their friction holds, or the upwind diffusion of h
                # in the HLL flux makes a stable pile creep. At first order,
                # whose Riemann pressure overloads thin rims, none crosses any
                # face between two cells at rest.
                if static_l and static_r and (order == 1 or (holds_l and holds_r)):
                    mass = 0.0
                if holds_l and holds_r:
                    if order == 2:
                        # Each side keeps its own hydrostatic pressure: the
                        # Riemann pressure would blow a thin rim cell off a
                        # stable pile.
                        left = own_l
                        right = own_r
                elif holds_l and not dry_l:
                    # A held cell is rigid for its moving neighbour, which feels
                    # at most the pressure of a wall. Otherwise the pile's
                    # pressure blasts a thin neighbour (-3.7 m/s within 0.14 s
                    # beside a 1 m cliff). The held cell feels the Riemann
                    # pressure, which may set it moving.
                    right = min(right, wall_momentum_flux(h_r, -vn_r, g_r))
                elif holds_r and not dry_r:
                    left = min(left, wall_momentum_flux(h_l, vn_l, g_l))
                if mass == 0.0:
                    # A dry side that receives no mass receives no momentum.
                    if dry_l:
                        left = 0.0
                    if dry_r:
                        right = 0.0
                face_mass[r, c] = mass
                face_left[r, c] = left
                face_right[r, c] = right
                if mass >= 0.0:
                    face_tangential[r, c] = mass * (ut_l + half * st_l)
                    for k in range(ns):
                        face_scalar[k, r, c] = mass * (
                            scalars[k, r, c] + half * slope_s[dr, k, r, c]
                        )
                else:
                    face_tangential[r, c] = mass * (ut_r - half * st_r)
                    for k in range(ns):
                        face_scalar[k, r, c] = mass * (
                            scalars[k, rr, cr] - half * slope_s[dr, k, rr, cr]
                        )
                continue

            _clear(face_mass, face_left, face_right, face_tangential, face_scalar, r, c)
            if left_is_cell and k_left == CORE:
                other = k_right
                h_face, vn_out, g_cell = h_l, vn_l, g_l
            elif right_is_cell and k_right == CORE:
                other = k_left
                h_face, vn_out, g_cell = h_r, -vn_r, g_r
            else:
                continue
            if other == OPEN and vn_out > 0.0:
                # Open boundary: transmissive outflow, never inflow.
                mass = h_face * vn_out
                momentum = mass * vn_out + 0.5 * g_cell * h_face * h_face
                if left_is_cell:
                    face_mass[r, c] = mass
                    face_left[r, c] = momentum
                    face_tangential[r, c] = mass * (ut_l + half * st_l)
                    for k in range(ns):
                        face_scalar[k, r, c] = mass * (
                            scalars[k, r, c] + half * slope_s[dr, k, r, c]
                        )
                else:
                    face_mass[r, c] = -mass
                    face_right[r, c] = momentum
                    face_tangential[r, c] = -mass * (ut_r - half * st_r)
                    for k in range(ns):
                        face_scalar[k, r, c] = -mass * (
                            scalars[k, rr, cr] - half * slope_s[dr, k, rr, cr]
                        )
            else:
                # Closed wall (or an open face the flow does not leave through).
                pressure = wall_momentum_flux(h_face, vn_out, g_cell)
                if left_is_cell:
                    face_left[r, c] = pressure
                else:
                    face_right[r, c] = pressure
