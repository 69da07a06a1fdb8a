"""Basal resistance: the implicit Coulomb and viscous projection of (39)'s first line.

Basal Coulomb friction (31a)/(31b) is a multivalued sign at rest, so it is applied
as a projection after the explicit update (DESIGN section 3):

    |u| <- max(0, |u*| - dt * a) / (1 + dt * b)

with ``a`` the Coulomb deceleration and ``b`` the basal viscous drag rate
``3 v_f mu / (rho h^2)`` of (39), ``h = cos(theta) H``. Material whose driving
impulse is below the Coulomb capacity ends the step exactly at rest.
"""

import math

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def coulomb_deceleration(
    u, v, bed_dx, bed_dy, cos_theta, coulomb, static_gravity, curvature_term, gravity
):
    """Deceleration of the horizontal speed by basal Coulomb friction (m/s2).

    Per unit horizontal area the friction is ``(1 - lambda) tan(phi_bed) g_eff H
    u / (c |V|)`` (DESIGN section 2), where ``|V|`` is the along-bed speed and
    ``g_eff = g_0 (1 + u^T (grad grad b) u / g)`` carries the centripetal normal
    stress of (31b); it is clipped at zero on convex beds where the mass would
    leave the bed. Only the direction of ``(u, v)`` matters.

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
    vertical = u * bed_dx + v * bed_dy
    along_bed = math.sqrt(speed2 + vertical * vertical)
    direction_factor = math.sqrt(speed2) / (cos_theta * along_bed)
    normal = max(0.0, 1.0 + curvature_term / gravity)
    return coulomb * static_gravity * normal * direction_factor


@njit(cache=True, inline="always", error_model="numpy")
def project_velocity(u, v, dt, deceleration, drag_rate):
    """Apply ``|u| <- max(0, |u| - dt a) / (1 + dt b)`` to the vector ``(u, v)``.

    Examples
    --------
    >>> project_velocity(3.0, 4.0, 1.0, 2.0, 0.0)
    (1.8, 2.4)
    >>> project_velocity(0.3, 0.4, 1.0, 2.0, 0.0)
    (0.0, 0.0)
    >>> project_velocity(1.0, 0.0, 1.0, 0.0, 1.0)
    (0.5, 0.0)
    """
    speed = math.sqrt(u * u + v * v)
    if speed <= 0.0:
        return 0.0, 0.0
    reduced = speed - dt * deceleration
    if reduced <= 0.0:
        return 0.0, 0.0
    scale = reduced / ((1.0 + dt * drag_rate) * speed)
    return u * scale, v * scale
