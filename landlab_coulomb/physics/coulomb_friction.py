"""Basal Coulomb friction, (31a)/(31b): the first term of (39).

Friction is a multivalued sign at rest, so it is applied as a projection after
the explicit update (``docs/decisions/coulomb-friction-projection.md``):

    |u| <- max(0, |u*| - dt * a)

with ``a`` the Coulomb deceleration. Material whose driving impulse is below the
Coulomb capacity ends the step exactly at rest.
"""

import math

from numba import njit

from .kinematics import along_bed_speed


@njit(cache=True, inline="always", error_model="numpy")
def centripetal_term(geometry, r, c, u, v):
    """``u^T (grad grad b) u`` (m/s2), the centripetal part of the basal normal
    stress of (31b); x and y terms are added as a pair, so that transposition
    is exact."""
    return (
        geometry.curvature_xx[r, c] * u * u + geometry.curvature_yy[r, c] * v * v
    ) + (2.0 * geometry.curvature_xy[r, c] * u * v)


@njit(cache=True, inline="always", error_model="numpy")
def coulomb_deceleration(
    u, v, bed_dx, bed_dy, cos_theta, coulomb, static_gravity, curvature_term, gravity
):
    """Deceleration of the horizontal speed by basal Coulomb friction (m/s2).

    Per unit horizontal area the friction is ``(1 - lambda) tan(phi_bed) g_eff H
    u / (c |V|)`` (``docs/theory.md``), where ``|V|`` is the along-bed speed and
    ``g_eff = g_0 (1 + u^T (grad grad b) u / g)`` carries the centripetal normal
    stress of (31b); it is clipped at zero on convex beds where the mass would
    leave the bed. Only the direction of ``(u, v)`` matters. ``coulomb`` is the
    effective friction coefficient ``(1 - lambda) tan(phi_bed)``.

    Examples
    --------
    Steepest descent on a 30 degree plane, ``tan(phi) = 0.5``, ``g_0 = g cos^2``:

    >>> import math
    >>> t = math.tan(math.radians(30.0)); c = math.cos(math.radians(30.0))
    >>> a = coulomb_deceleration(1.0, 0.0, -t, 0.0, c, 0.5, 9.8 * c * c, 0.0, 9.8)
    >>> round(a, 6) == round(0.5 * 9.8 * c * c, 6)
    True
    """
    speed2 = u * u + v * v
    if speed2 <= 0.0:
        return coulomb * static_gravity
    direction_factor = math.sqrt(speed2) / (
        cos_theta * along_bed_speed(u, v, bed_dx, bed_dy)
    )
    normal = max(0.0, 1.0 + curvature_term / gravity)
    return coulomb * static_gravity * normal * direction_factor


#: Relative size of a residual speed, against the step's friction impulse, that
#: counts as arrest.
ARREST_TOLERANCE = 1e-9


@njit(cache=True, inline="always", error_model="numpy")
def project_velocity(u, v, dt, deceleration):
    """Apply ``|u| <- max(0, |u| - dt a)`` to the vector ``(u, v)``.

    A speed left below :data:`ARREST_TOLERANCE` of the step's friction impulse
    ``dt a`` is arrest: a cell at yield, whose driving impulse equals its
    Coulomb capacity to round-off, stops instead of creeping
    (``docs/decisions/arrest-at-yield.md``).

    Examples
    --------
    >>> u, v = project_velocity(3.0, 4.0, 1.0, 2.0)
    >>> round(u, 12), round(v, 12)
    (1.8, 2.4)
    >>> project_velocity(0.3, 0.4, 1.0, 2.0)
    (0.0, 0.0)
    >>> project_velocity(2.0 + 1e-12, 0.0, 1.0, 2.0)  # at yield
    (0.0, 0.0)
    """
    speed = math.sqrt(u * u + v * v)
    if speed <= 0.0:
        return 0.0, 0.0
    impulse = dt * deceleration
    reduced = speed - impulse
    if reduced <= ARREST_TOLERANCE * impulse:
        return 0.0, 0.0
    scale = reduced / speed
    return u * scale, v * scale


@njit(cache=True, inline="always", error_model="numpy")
def effective_friction_coefficient(pore_pressure_ratio, tan_bed_friction):
    """``(1 - lambda) tan(phi_bed)``: the effective-stress friction coefficient
    of (31a).

    Examples
    --------
    >>> effective_friction_coefficient(0.5, 0.8)
    0.4
    """
    return (1.0 - pore_pressure_ratio) * tan_bed_friction
