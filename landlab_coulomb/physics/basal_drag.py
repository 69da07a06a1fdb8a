"""Basal viscous drag of (39), ``-3 v_f mu v / h``, integrated exponentially.

The drag is linear and stiff as ``h -> 0``
(``docs/decisions/exponential-basal-drag.md``).
"""

import math

from numba import njit, prange

from ..raster.neighbours import CORE, is_wet
from ..raster.wet_region import columns_of


def drag_coefficient(fluid_volume_fraction, fluid_viscosity, density):
    """``3 v_f mu / rho`` (m2/s): the drag deceleration is this times ``v / h^2``.

    Examples
    --------
    >>> round(drag_coefficient(0.5, 0.02, 2000.0), 12)
    1.5e-05
    """
    return 3.0 * fluid_volume_fraction * fluid_viscosity / density


@njit(cache=True, inline="always", error_model="numpy")
def drag_exponent(dt, drag_coefficient, bed_normal_thickness):
    """``b dt``, with ``b = 3 v_f mu / (rho h^2)`` (1/s) and ``h`` the bed-normal
    thickness."""
    return dt * drag_coefficient / (bed_normal_thickness * bed_normal_thickness)


@njit(cache=True, parallel=True, error_model="numpy")
def basal_drag_step(
    state, start_x_velocity, start_y_velocity, geometry, kinds, parameters, dt,
    region, spans,
):  # fmt: skip
    """Basal viscous drag of (39) over one step by exponential integration.

    ``du/dt = F - b u`` with ``b = 3 v_f mu / (rho h^2)``, ``h = cos(theta) H``
    and the rest of the step's forcing ``F`` taken as constant: ``u <- exp(-b dt)
    u_old + phi(b dt) (u_step - u_old)``, ``phi(x) = (1 - exp(-x)) / x``, where
    ``u_step`` is the step taken without drag (``state``'s velocity) and
    ``u_old`` its start. This is exact for the pure decay, for the terminal
    speed and for the approach to it in (46), and stable however stiff the
    drag. A cell that the step brought to rest stays at rest, and the drag
    never reverses the step's direction.
    """
    # Unpacked before the parallel loop: numba loses writes made through a
    # tuple's arrays inside prange (docs/decisions/named-state.md).
    thickness, u, v = state.thickness, state.x_velocity, state.y_velocity
    r0, r1, c0, c1 = region
    for r in prange(r0, r1):
        first, stop = columns_of(spans, r, c0, c1)
        for c in range(first, stop):
            h = thickness[r, c]
            if kinds[r, c] != CORE:
                continue
            if not is_wet(h, parameters.dry_thickness):
                continue
            u_step = u[r, c]
            v_step = v[r, c]
            if u_step == 0.0 and v_step == 0.0:
                continue
            rate = drag_exponent(
                dt, parameters.drag_coefficient, geometry.cos_theta[r, c] * h
            )
            decay = math.exp(-rate)
            weight = -math.expm1(-rate) / rate if rate > 0.0 else 1.0
            u_old = start_x_velocity[r, c]
            v_old = start_y_velocity[r, c]
            u_new = decay * u_old + weight * (u_step - u_old)
            v_new = decay * v_old + weight * (v_step - v_old)
            if u_new * u_step + v_new * v_step <= 0.0:
                u_new = 0.0
                v_new = 0.0
            u[r, c] = u_new
            v[r, c] = v_new
