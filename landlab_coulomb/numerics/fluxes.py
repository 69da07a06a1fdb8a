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
            if not (left_is_cell or right_is_cell):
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
                if static_l and static_r:
                    # Static-interface rule: no mass crosses a face between two
                    # cells at rest. At second order each side keeps its own
                    # hydrostatic pressure when both cells' Coulomb capacity can
                    # absorb the Riemann excess; otherwise a thin rim cell would
                    # be blown off a stable pile.
                    mass = 0.0
                    if order == 2:
                        own_l = 0.5 * g_l * h_l * h_l
                        own_r = 0.5 * g_r * h_r * h_r
                        cap_l = coulomb[r, c] * g_l * thickness[r, c] * spacing
                        cap_r = coulomb[rr, cr] * g_r * thickness[rr, cr] * spacing
                        if abs(left - own_l) <= cap_l and abs(right - own_r) <= cap_r:
                            left = own_l
                            right = own_r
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
