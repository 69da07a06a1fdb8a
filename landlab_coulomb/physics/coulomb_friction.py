"""Basal resistance, the first line of (39): Coulomb friction and viscous drag.

Basal Coulomb friction (31a)/(31b) is a multivalued sign at rest, so it is applied
as a projection after the explicit update (DESIGN section 3):

    |u| <- max(0, |u*| - dt * a)

with ``a`` the Coulomb deceleration. Material whose driving impulse is below the
Coulomb capacity ends the step exactly at rest. The basal viscous drag
``3 v_f mu v / h`` is linear and stiff as ``h -> 0``; it is integrated
exponentially over each step (``basal_drag_step``).
"""

import math

from numba import njit, prange

from . import CORE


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
def project_velocity(u, v, dt, deceleration):
    """Apply ``|u| <- max(0, |u| - dt a)`` to the vector ``(u, v)``.

    Examples
    --------
    >>> u, v = project_velocity(3.0, 4.0, 1.0, 2.0)
    >>> round(u, 12), round(v, 12)
    (1.8, 2.4)
    >>> project_velocity(0.3, 0.4, 1.0, 2.0)
    (0.0, 0.0)
    """
    speed = math.sqrt(u * u + v * v)
    if speed <= 0.0:
        return 0.0, 0.0
    reduced = speed - dt * deceleration
    if reduced <= 0.0:
        return 0.0, 0.0
    scale = reduced / speed
    return u * scale, v * scale


@njit(cache=True, parallel=True, error_model="numpy")
def basal_drag_step(
    state, old_u, old_v, geom, kinds, drag_coefficient, dt, dry_thickness, region,
    max_thickness, max_speed,
):  # fmt: skip
    """Basal viscous drag of (39) over one step by exponential integration.

    ``du/dt = F - b u`` with ``b = 3 v_f mu / (rho h^2)``, ``h = cos(theta) H``
    (``drag_coefficient`` is ``3 v_f mu / rho``) and the rest of the step's
    forcing ``F`` taken as constant: ``u <- exp(-b dt) u_old + phi(b dt) (u_step -
    u_old)``, ``phi(x) = (1 - exp(-x)) / x``, where ``u_step`` is the step taken
    without drag. This is exact for the pure decay, for the terminal speed and
    for the approach to it in (46), and stable however stiff the drag. A cell
    that the step brought to rest stays at rest, and the drag never reverses the
    step's direction. Updates the running maxima.
    """
    thickness, u, v, _ = state
    bed_dx, bed_dy = geom[0], geom[1]
    cos_theta = geom[5]
    r0, r1, c0, c1 = region
    for r in prange(r0, r1):
        for c in range(c0, c1):
            h = thickness[r, c]
            if kinds[r, c] != CORE:
                continue
            if h > max_thickness[r, c]:
                max_thickness[r, c] = h
            if h <= dry_thickness:
                continue
            u_step = u[r, c]
            v_step = v[r, c]
            if u_step == 0.0 and v_step == 0.0:
                continue
            h_normal = cos_theta[r, c] * h
            rate = dt * drag_coefficient / (h_normal * h_normal)
            decay = math.exp(-rate)
            weight = -math.expm1(-rate) / rate if rate > 0.0 else 1.0
            u_new = decay * old_u[r, c] + weight * (u_step - old_u[r, c])
            v_new = decay * old_v[r, c] + weight * (v_step - old_v[r, c])
            if u_new * u_step + v_new * v_step <= 0.0:
                u_new = 0.0
                v_new = 0.0
            u[r, c] = u_new
            v[r, c] = v_new
            vertical = u_new * bed_dx[r, c] + v_new * bed_dy[r, c]
            speed = math.sqrt(u_new * u_new + v_new * v_new + vertical * vertical)
            if speed > max_speed[r, c]:
                max_speed[r, c] = speed
