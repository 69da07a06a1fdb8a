"""Lateral viscous stresses of (39), ``v_f mu h lap(v)``, written along the bed.

``G^-1 = I - cos^2(theta) grad(b) grad(b)^T`` is the inverse metric of the bed.
The term is the divergence of a depth-integrated viscous stress,
``(v_f mu / rho) div(H G^-1 grad u)`` per unit horizontal area, applied to each
horizontal velocity component: on a uniform layer it is ``H G^-1 : grad grad
u``, exact on planes of any slope and azimuth (``docs/theory.md``). In finite
volumes it is a sum of face fluxes ``nu H_face (G^-1 grad u) . n``
(:func:`viscous_face_flux`), each computed from the same values by the two
cells it separates, so it conserves momentum to round-off and, on a flat bed,
only dissipates energy (``docs/decisions/lateral-viscosity-divergence.md``).
Closed walls are no-slip, open boundaries and the flow margin free (no flux).
The term is explicit: it limits the step to :func:`stable_step`.
"""

from numba import njit

from ..raster.bed_geometry import face_cross_metric, face_normal_metric
from ..raster.neighbours import CLOSED, flow_neighbour, is_wet

# Fraction of the explicit diffusion limit 1 / (2 nu (1/dx^2 + 1/dy^2)) used.
_SAFETY = 0.9


def kinematic_viscosity(fluid_volume_fraction, fluid_viscosity, density):
    """``v_f mu / rho`` (m2/s), the coefficient of the lateral viscous term.

    Examples
    --------
    >>> kinematic_viscosity(0.5, 0.02, 2000.0)
    5e-06
    """
    return fluid_volume_fraction * fluid_viscosity / density


def stable_step(viscosity, dx, dy):
    """The explicit diffusion limit of the step (s), with a safety factor.

    Examples
    --------
    >>> round(stable_step(0.25, 1.0, 1.0), 12)
    0.9
    """
    return _SAFETY / (2.0 * viscosity * (dx**-2 + dy**-2))


@njit(cache=True, inline="always", error_model="numpy")
def _wet_flow(kinds, thickness, r, c, dry_thickness):
    """Whether node ``(r, c)`` exists, holds flow and is wet."""
    return flow_neighbour(kinds, r, c) and is_wet(thickness[r, c], dry_thickness)


@njit(cache=True, inline="always", error_model="numpy")
def viscous_face_flux(
    u, v, thickness, kinds, slope_x, slope_y, cos_theta, dry_thickness, direction,
    spacing, cross_spacing, r, c, r_own, c_own,
):  # fmt: skip
    """``H_face (G^-1 grad u) . n`` (m3/s2 per unit viscosity) of both velocity
    components ``u`` and ``v`` on the face between ``(r, c)`` and its high
    neighbour along ``direction`` (0: x, the face ``(r, c)|(r, c + 1)``; 1: y,
    ``(r, c)|(r + 1, c)``), for the wet cell ``(r_own, c_own)``, one of the two.

    Between two wet flow cells ``H_face`` is the thinner cell's ``H``, so that
    no cell diffuses velocity faster than ``nu`` and :func:`stable_step` holds
    however thin it is; ``G^-1`` is the mean of the two cells', the normal
    derivative is the difference across the face, and the tangential one
    (needed only where ``G^-1`` has an off-diagonal part) the mean of the two
    cells' centred differences, when all four cells beside the face are wet.
    The value does not depend on which cell asks: the two cells receive equal
    and opposite momentum. At a closed wall (no-slip) the mirror value ``-u``
    with the own cell's ``H`` and ``G^-1``; at an open boundary or a dry
    neighbour no flux.
    """
    dr, dc = (0, 1) if direction == 0 else (1, 0)
    tr, tc = (1, 0) if direction == 0 else (0, 1)
    rh, ch = r + dr, c + dc
    own_low = r_own == r and c_own == c
    ro, co = (rh, ch) if own_low else (r, c)  # the other cell
    slope_n = slope_x if direction == 0 else slope_y
    slope_t = slope_y if direction == 0 else slope_x
    if not flow_neighbour(kinds, ro, co):
        if kinds[ro, co] != CLOSED:
            return 0.0, 0.0
        metric = face_normal_metric(slope_n[r_own, c_own], cos_theta[r_own, c_own])
        scale = -2.0 * thickness[r_own, c_own] * metric / spacing
        if not own_low:
            scale = -scale
        return scale * u[r_own, c_own], scale * v[r_own, c_own]
    if not is_wet(thickness[ro, co], dry_thickness):
        return 0.0, 0.0
    metric = 0.5 * (
        face_normal_metric(slope_n[r, c], cos_theta[r, c])
        + face_normal_metric(slope_n[rh, ch], cos_theta[rh, ch])
    )
    cross = 0.5 * (
        face_cross_metric(slope_n[r, c], slope_t[r, c], cos_theta[r, c])
        + face_cross_metric(slope_n[rh, ch], slope_t[rh, ch], cos_theta[rh, ch])
    )
    flux_u = metric * (u[rh, ch] - u[r, c]) / spacing
    flux_v = metric * (v[rh, ch] - v[r, c]) / spacing
    if cross != 0.0:
        if (
            _wet_flow(kinds, thickness, r + tr, c + tc, dry_thickness)
            and _wet_flow(kinds, thickness, r - tr, c - tc, dry_thickness)
            and _wet_flow(kinds, thickness, rh + tr, ch + tc, dry_thickness)
            and _wet_flow(kinds, thickness, rh - tr, ch - tc, dry_thickness)
        ):
            weight = cross / (4.0 * cross_spacing)
            flux_u += weight * (
                (u[r + tr, c + tc] - u[r - tr, c - tc])
                + (u[rh + tr, ch + tc] - u[rh - tr, ch - tc])
            )
            flux_v += weight * (
                (v[r + tr, c + tc] - v[r - tr, c - tc])
                + (v[rh + tr, ch + tc] - v[rh - tr, ch - tc])
            )
    face_thickness = min(thickness[r, c], thickness[rh, ch])
    return face_thickness * flux_u, face_thickness * flux_v


# Not inlined: inlining its four face fluxes into the stage kernel made that
# kernel take ten minutes to compile (docs/decisions/compile-time.md).
@njit(cache=True, error_model="numpy")
def lateral_viscous_divergence(
    u, v, thickness, kinds, slope_x, slope_y, cos_theta, dry_thickness, dx, dy, r, c
):  # fmt: skip
    """``div(H G^-1 grad u)`` and ``div(H G^-1 grad v)`` (1/s) at cell
    ``(r, c)``: the sums of its four face fluxes (:func:`viscous_face_flux`)."""
    east_u, east_v = viscous_face_flux(
        u, v, thickness, kinds, slope_x, slope_y, cos_theta, dry_thickness, 0, dx,
        dy, r, c, r, c,
    )  # fmt: skip
    west_u, west_v = viscous_face_flux(
        u, v, thickness, kinds, slope_x, slope_y, cos_theta, dry_thickness, 0, dx,
        dy, r, c - 1, r, c,
    )  # fmt: skip
    north_u, north_v = viscous_face_flux(
        u, v, thickness, kinds, slope_x, slope_y, cos_theta, dry_thickness, 1, dy,
        dx, r, c, r, c,
    )  # fmt: skip
    south_u, south_v = viscous_face_flux(
        u, v, thickness, kinds, slope_x, slope_y, cos_theta, dry_thickness, 1, dy,
        dx, r - 1, c, r, c,
    )  # fmt: skip
    return (
        (east_u - west_u) / dx + (north_u - south_u) / dy,
        (east_v - west_v) / dx + (north_v - south_v) / dy,
    )


@njit(cache=True, inline="always", error_model="numpy")
def lateral_viscous_force(state, kinds, geometry, parameters, r, c):
    """``(v_f mu / rho) div(H G^-1 grad u)`` (m2/s2) on cell ``(r, c)``: the
    lateral viscous force per unit area and density, both components; zero in
    a dry cell or without viscosity."""
    h = state.thickness[r, c]
    viscosity = parameters.viscosity
    dry = parameters.dry_thickness
    if not (viscosity > 0.0 and is_wet(h, dry)):
        return 0.0, 0.0
    div_u, div_v = lateral_viscous_divergence(
        state.x_velocity, state.y_velocity, state.thickness, kinds,
        geometry.slope_x, geometry.slope_y, geometry.cos_theta, dry,
        parameters.dx, parameters.dy, r, c,
    )  # fmt: skip
    return viscosity * div_u, viscosity * div_v
