"""Lateral viscous stresses of (39), ``v_f mu h lap(v)``, written along the bed.

``G^-1 = I - cos^2(theta) grad(b) grad(b)^T`` is the inverse metric of the bed,
so the operator ``G^-1 : grad grad u`` is exact on planes of any slope and
azimuth (``docs/theory.md``); times ``v_f mu H / rho`` it is (39)'s ``v_f mu h
lap(v)`` per unit horizontal area. Closed walls are no-slip, open boundaries and
the flow margin free-slip. The term is explicit: it limits the step to
:func:`stable_step`.
"""

from numba import njit

from ..raster.neighbours import CLOSED, OPEN, flow_neighbour, is_wet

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
def _neighbour_velocity(u, thickness, kinds, rn, cn, own, dry_thickness):
    """Velocity beside a cell: the mirror value at a closed wall (no-slip), the
    cell's own at an open boundary and at the flow margin (free slip)."""
    kind = kinds[rn, cn]
    if kind == CLOSED:
        return -own
    if kind == OPEN or not is_wet(thickness[rn, cn], dry_thickness):
        return own
    return u[rn, cn]


@njit(cache=True, inline="always", error_model="numpy")
def lateral_viscous_acceleration(
    u, thickness, kinds, geometry, dry_thickness, dx, dy, r, c
):
    """``G^-1 : grad grad u`` (1/(m s)) of one velocity component at a cell."""
    own = u[r, c]
    east = _neighbour_velocity(u, thickness, kinds, r, c + 1, own, dry_thickness)
    west = _neighbour_velocity(u, thickness, kinds, r, c - 1, own, dry_thickness)
    north = _neighbour_velocity(u, thickness, kinds, r + 1, c, own, dry_thickness)
    south = _neighbour_velocity(u, thickness, kinds, r - 1, c, own, dry_thickness)
    u_xx = (east - 2.0 * own + west) / (dx * dx)
    u_yy = (north - 2.0 * own + south) / (dy * dy)
    bx = geometry.slope_x[r, c]
    by = geometry.slope_y[r, c]
    c2 = geometry.cos_theta[r, c] ** 2
    u_xy = 0.0
    if bx * by != 0.0:
        wet = True
        for rn, cn in ((r + 1, c + 1), (r + 1, c - 1), (r - 1, c + 1), (r - 1, c - 1)):
            if not flow_neighbour(kinds, rn, cn) or not is_wet(
                thickness[rn, cn], dry_thickness
            ):
                wet = False
        if wet:
            u_xy = (
                (u[r + 1, c + 1] - u[r + 1, c - 1])
                - (u[r - 1, c + 1] - u[r - 1, c - 1])
            ) / (4.0 * dx * dy)
    return (
        (1.0 - c2 * bx * bx) * u_xx
        + (1.0 - c2 * by * by) * u_yy
        - 2.0 * c2 * bx * by * u_xy
    )


@njit(cache=True, inline="always", error_model="numpy")
def lateral_viscous_force(state, kinds, geometry, parameters, r, c):
    """``(v_f mu / rho) H G^-1 : grad grad u`` (m2/s2) on cell ``(r, c)``: the
    lateral viscous force per unit area and density, both components; zero in
    a dry cell or without viscosity."""
    h = state.thickness[r, c]
    viscosity = parameters.viscosity
    if not (viscosity > 0.0 and is_wet(h, parameters.dry_thickness)):
        return 0.0, 0.0
    scale = viscosity * h
    dry, dx, dy = parameters.dry_thickness, parameters.dx, parameters.dy
    return (
        scale * lateral_viscous_acceleration(
            state.x_velocity, state.thickness, kinds, geometry, dry, dx, dy, r, c
        ),
        scale * lateral_viscous_acceleration(
            state.y_velocity, state.thickness, kinds, geometry, dry, dx, dy, r, c
        ),
    )  # fmt: skip
