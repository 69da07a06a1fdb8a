"""Face fluxes with hydrostatic reconstruction (Audusse et al. 2004), and their
divergence in a cell.

One kernel serves both directions: ``direction=0`` computes the x faces between
``(r, c)`` and ``(r, c + 1)``; ``direction=1`` the y faces between ``(r, c)`` and
``(r + 1, c)``, into a :class:`~landlab_coulomb.state.FaceFluxes`:

- ``mass``: the mass flux ``H u_n`` (m2/s);
- ``momentum_low``/``momentum_high``: the normal-momentum flux seen by each side.
  They differ by the hydrostatic-reconstruction corrections, which carry the bed
  slope, and each side uses its own ``g_0``
  (``docs/decisions/per-cell-gravity-in-fluxes.md``);
- ``tangential``: tangential momentum upwinded on the mass flux (HLLC contact);
- ``scalars``: transported scalars (``p_bed``) upwinded the same way.

Cells at rest that their Coulomb capacity holds exchange no mass, and feel their
own hydrostatic pressure (``docs/decisions/static-face-rule.md``).
"""

from numba import njit, prange

from ..physics.gravity import hydrostatic_pressure, reconstruction_correction
from ..raster.neighbours import CORE, OPEN, carries_flow, is_wet
from .riemann import hll_flux, wall_momentum_flux


# Helpers take the arrays of a FaceFluxes one by one: numba loses writes made
# through a tuple's arrays inside a parallel loop (docs/decisions/named-state.md).
@njit(cache=True, inline="always", error_model="numpy")
def _clear(face_mass, face_low, face_high, face_tangential, face_scalars, r, c):
    face_mass[r, c] = 0.0
    face_low[r, c] = 0.0
    face_high[r, c] = 0.0
    face_tangential[r, c] = 0.0
    for k in range(face_scalars.shape[0]):
        face_scalars[k, r, c] = 0.0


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


@njit(cache=True, inline="always", error_model="numpy")
def below_repose(rise, spacing, coulomb_low, coulomb_high):
    """Whether the free surface between two wet cells at rest, rising by
    ``rise`` over ``spacing``, is no steeper than either cell's effective
    friction coefficient ``(1 - lambda) tan(phi_bed)``: the static limit of
    (39) with ``k = 1``, ``|grad eta| <= (1 - lambda) tan(phi_bed)``, which
    friction holds whatever the thicknesses.

    Examples
    --------
    >>> below_repose(-0.3, 1.0, 0.7, 0.7)  # a plateau and its 1 cm rim
    True
    >>> below_repose(-0.3, 0.25, 0.7, 0.7)
    False
    """
    return abs(rise) <= spacing * min(coulomb_low, coulomb_high)


@njit(cache=True, inline="always", error_model="numpy")
def _upwind_scalars(
    face_tangential, face_scalars, tangential, tangential_slope, scalars,
    scalar_slopes, direction, half, mass, from_low, r, c, rr, cr,
):  # fmt: skip
    """Tangential momentum and scalars carried by ``mass`` from its upwind side:
    ``(r, c)`` if ``from_low``, else ``(rr, cr)``."""
    if from_low:
        face_tangential[r, c] = mass * (
            tangential[r, c] + half * tangential_slope[direction, r, c]
        )
        for k in range(scalars.shape[0]):
            face_scalars[k, r, c] = mass * (
                scalars[k, r, c] + half * scalar_slopes[direction, k, r, c]
            )
    else:
        face_tangential[r, c] = mass * (
            tangential[rr, cr] - half * tangential_slope[direction, rr, cr]
        )
        for k in range(scalars.shape[0]):
            face_scalars[k, r, c] = mass * (
                scalars[k, rr, cr] - half * scalar_slopes[direction, k, rr, cr]
            )


@njit(cache=True, inline="always", error_model="numpy")
def face_columns(spans, direction, r, c0, c1):
    """``range`` bounds of the faces of row ``r`` (of ``direction``) that the
    cells of the row ``spans`` read: both sides of each cell along a row; the
    cells of rows ``r`` and ``r + 1`` across."""
    if direction == 0:
        return max(c0, spans[r, 0] - 1), min(c1, spans[r, 1])
    first, stop = spans[r, 0], spans[r, 1]
    if r + 1 < spans.shape[0]:
        first, stop = min(first, spans[r + 1, 0]), max(stop, spans[r + 1, 1])
    return max(c0, first), min(c1, stop)


@njit(cache=True, parallel=True, error_model="numpy")
def face_fluxes(
    direction, state, bed, kinds, slopes, coefficients, parameters, spacing, region,
    spans, faces,
):  # fmt: skip
    """Fluxes through the faces on the high side of the region's cells, those
    that the cells of the row ``spans`` read (:func:`face_columns`).

    ``spacing`` is the cell size normal to the faces, used to turn a cell's
    Coulomb capacity into a flux for the static-face rule.
    """
    # Arrays out of their containers before the loop
    # (docs/decisions/named-state.md).
    thickness, u, v, scalars = state
    slope_h, slope_eta, slope_u, slope_v, slope_s = slopes
    g0, _, coulomb = coefficients
    face_mass, face_low, face_high, face_tangential, face_scalars = faces
    dry_thickness = parameters.dry_thickness
    order = parameters.order
    r0, r1, c0, c1 = region
    dr = direction
    dc = 1 - direction
    half = 0.5 if order == 2 else 0.0
    nrows, ncols = thickness.shape
    if direction == 0:
        normal, normal_slope, tangential, tangential_slope = u, slope_u, v, slope_v
    else:
        normal, normal_slope, tangential, tangential_slope = v, slope_v, u, slope_u
    for r in prange(r0, r1):
        first, stop = face_columns(spans, direction, r, c0, c1)
        for c in range(first, stop):
            rr = r + dr
            cr = c + dc
            if rr >= nrows or cr >= ncols:
                continue
            k_left = kinds[r, c]
            k_right = kinds[rr, cr]
            left_is_cell = carries_flow(k_left)
            right_is_cell = carries_flow(k_right)
            if not (left_is_cell or right_is_cell) or (
                thickness[r, c] <= 0.0 and thickness[rr, cr] <= 0.0
            ):
                # Nothing crosses a face between two empty cells (most of the
                # margin around the wet region).
                _clear(
                    face_mass, face_low, face_high, face_tangential, face_scalars, r, c
                )
                continue
            static_l = u[r, c] == 0.0 and v[r, c] == 0.0
            static_r = u[rr, cr] == 0.0 and v[rr, cr] == 0.0
            # Reconstructed face states: left cell's high side, right cell's low side.
            h_l = thickness[r, c] + half * slope_h[dr, r, c]
            h_r = thickness[rr, cr] - half * slope_h[dr, rr, cr]
            eta_l = bed[r, c] + thickness[r, c] + half * slope_eta[dr, r, c]
            eta_r = bed[rr, cr] + thickness[rr, cr] - half * slope_eta[dr, rr, cr]
            vn_l = 0.0 if static_l else normal[r, c] + half * normal_slope[dr, r, c]
            vn_r = 0.0 if static_r else normal[rr, cr] - half * normal_slope[dr, rr, cr]
            g_l = g0[r, c]
            g_r = g0[rr, cr]

            if left_is_cell and right_is_cell:
                b_star = max(eta_l - h_l, eta_r - h_r)
                hs_l = max(0.0, eta_l - b_star)
                hs_r = max(0.0, eta_r - b_star)
                # Only an empty face has no velocity: a thinner-than-dry one
                # still carries its cell's mass away
                # (docs/decisions/face-velocity-of-thin-cells.md).
                if hs_l <= 0.0:
                    vn_l = 0.0
                if hs_r <= 0.0:
                    vn_r = 0.0
                g_face = 0.5 * (g_l + g_r)
                mass, momentum = hll_flux(hs_l, vn_l, hs_r, vn_r, g_face)
                left = momentum + reconstruction_correction(g_l, h_l, g_face, hs_l)
                right = momentum + reconstruction_correction(g_r, h_r, g_face, hs_r)
                dry_l = not is_wet(thickness[r, c], dry_thickness)
                dry_r = not is_wet(thickness[rr, cr], dry_thickness)
                own_l = hydrostatic_pressure(g_l, h_l)
                own_r = hydrostatic_pressure(g_r, h_r)
                rise = (bed[rr, cr] + thickness[rr, cr]) - (bed[r, c] + thickness[r, c])
                if (
                    static_l and static_r and not (dry_l or dry_r)
                    and below_repose(rise, spacing, coulomb[r, c], coulomb[rr, cr])
                ):  # fmt: skip
                    # A pile at rest below its repose slope stays at rest: no
                    # mass crosses, and each side feels its own pressure (at
                    # first order with its half of g_0 H grad(eta), which
                    # order 2 has in the bed force;
                    # docs/decisions/pile-below-repose.md).
                    face_mass[r, c] = 0.0
                    face_low[r, c] = own_l
                    face_high[r, c] = own_r
                    if order == 1:
                        face_low[r, c] += 0.5 * g_l * thickness[r, c] * rise
                        face_high[r, c] -= 0.5 * g_r * thickness[rr, cr] * rise
                    face_tangential[r, c] = 0.0
                    for k in range(face_scalars.shape[0]):
                        face_scalars[k, r, c] = 0.0
                    continue
                # A neighbour whose free surface lies below the cell's bed (its
                # reconstructed depth is dry) is a free face, as a dry one is
                # (docs/decisions/free-face-below-the-bed.md).
                free_l = dry_r or not is_wet(hs_r, dry_thickness)
                free_r = dry_l or not is_wet(hs_l, dry_thickness)
                holds_l = static_l and held_at_rest(
                    dry_l, free_l, left, own_l, coulomb[r, c], g_l, thickness[r, c],
                    spacing,
                )  # fmt: skip
                holds_r = static_r and held_at_rest(
                    dry_r, free_r, right, own_r, coulomb[rr, cr], g_r,
                    thickness[rr, cr], spacing,
                )  # fmt: skip
                # Static-interface rule (docs/decisions/static-face-rule.md).
                if holds_l and holds_r:
                    mass = 0.0
                if holds_l and holds_r:
                    if order == 2:
                        left = own_l
                        right = own_r
                elif holds_l and not dry_l:
                    # docs/decisions/held-cell-is-a-wall.md
                    if free_l:
                        mass = min(mass, 0.0)
                    right = min(right, wall_momentum_flux(h_r, -vn_r, g_r))
                elif holds_r and not dry_r:
                    if free_r:
                        mass = max(mass, 0.0)
                    left = min(left, wall_momentum_flux(h_l, vn_l, g_l))
                if mass == 0.0:
                    # docs/decisions/no-momentum-without-mass.md
                    if dry_l:
                        left = 0.0
                    if dry_r:
                        right = 0.0
                face_mass[r, c] = mass
                face_low[r, c] = left
                face_high[r, c] = right
                _upwind_scalars(
                    face_tangential, face_scalars, tangential, tangential_slope,
                    scalars, slope_s, dr, half, mass, mass >= 0.0, r, c, rr, cr,
                )  # fmt: skip
                continue

            _clear(face_mass, face_low, face_high, face_tangential, face_scalars, r, c)
            if left_is_cell and k_left == CORE:
                other = k_right
                h_face, vn_out, g_cell, eta_face = h_l, vn_l, g_l, eta_l
                rc_, cc_ = r, c
            elif right_is_cell and k_right == CORE:
                other = k_left
                h_face, vn_out, g_cell, eta_face = h_r, -vn_r, g_r, eta_r
                rc_, cc_ = rr, cr
            else:
                continue
            mass = 0.0
            if other == OPEN and vn_out > 0.0:
                # The outflow ghost continues the cell's reconstruction (its
                # free-surface slope, which takes the bed's beyond the edge, and
                # its thickness and velocity); the face is the interior one
                # between the cell and its ghost (docs/decisions/open-edges.md).
                slope = slope_eta[dr, rc_, cc_]
                outward = 1.0 if left_is_cell else -1.0
                eta_ghost = eta_face + outward * (1.0 - 2.0 * half) * slope
                b_star = max(eta_face - h_face, eta_ghost - h_face)
                hs_cell = max(0.0, eta_face - b_star)
                hs_ghost = max(0.0, eta_ghost - b_star)
                mass, momentum = hll_flux(hs_cell, vn_out, hs_ghost, vn_out, g_cell)
                momentum += reconstruction_correction(g_cell, h_face, g_cell, hs_cell)
            if mass > 0.0:
                if left_is_cell:
                    face_low[r, c] = momentum
                else:
                    mass = -mass
                    face_high[r, c] = momentum
                face_mass[r, c] = mass
                _upwind_scalars(
                    face_tangential, face_scalars, tangential, tangential_slope,
                    scalars, slope_s, dr, half, mass, left_is_cell, r, c, rr, cr,
                )  # fmt: skip
            else:
                # Closed wall (or an open face the flow does not leave through).
                pressure = wall_momentum_flux(h_face, vn_out, g_cell)
                if left_is_cell:
                    face_low[r, c] = pressure
                else:
                    face_high[r, c] = pressure


@njit(cache=True, inline="always", error_model="numpy")
def flux_divergence(faces_x, faces_y, limiter, r, c, dx, dy):
    """Divergence of the limited mass and momentum fluxes in cell ``(r, c)``:
    ``(div(H u), div(H u u) + pressure_x, ... _y)``; ``limiter`` holds the
    :func:`~.positivity.upwind_limiters` of its four faces (east, west, north,
    south)."""
    se, sw, sn, ss = limiter
    div_h = (faces_x.mass[r, c] * se - faces_x.mass[r, c - 1] * sw) / dx + (
        faces_y.mass[r, c] * sn - faces_y.mass[r - 1, c] * ss
    ) / dy
    div_qx = (
        faces_x.momentum_low[r, c] * se - faces_x.momentum_high[r, c - 1] * sw
    ) / dx + (faces_y.tangential[r, c] * sn - faces_y.tangential[r - 1, c] * ss) / dy
    div_qy = (
        faces_x.tangential[r, c] * se - faces_x.tangential[r, c - 1] * sw
    ) / dx + (
        faces_y.momentum_low[r, c] * sn - faces_y.momentum_high[r - 1, c] * ss
    ) / dy
    return div_h, div_qx, div_qy


@njit(cache=True, inline="always", error_model="numpy")
def scalar_flux_divergence(faces_x, faces_y, limiter, k, r, c, dx, dy):
    """Divergence of scalar ``k``'s limited flux in cell ``(r, c)``."""
    se, sw, sn, ss = limiter
    return (faces_x.scalars[k, r, c] * se - faces_x.scalars[k, r, c - 1] * sw) / dx + (
        faces_y.scalars[k, r, c] * sn - faces_y.scalars[k, r - 1, c] * ss
    ) / dy


@njit(cache=True, inline="always", error_model="numpy")
def add_outflow(outflow, faces_x, faces_y, limiter, kinds, r, c, dx, dy):
    """``outflow`` plus the volume rate (m3/s) leaving cell ``(r, c)`` through
    its open faces."""
    se, sw, sn, ss = limiter
    if kinds[r, c + 1] == OPEN:
        outflow += faces_x.mass[r, c] * se * dy
    if kinds[r, c - 1] == OPEN:
        outflow -= faces_x.mass[r, c - 1] * sw * dy
    if kinds[r + 1, c] == OPEN:
        outflow += faces_y.mass[r, c] * sn * dx
    if kinds[r - 1, c] == OPEN:
        outflow -= faces_y.mass[r - 1, c] * ss * dx
    return outflow
