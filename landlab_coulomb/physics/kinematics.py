"""Tangency to the bed: the along-bed speed, and the running maxima that use it.

The velocity is tangent to the bed, so its vertical component is ``u . grad b``
and the along-bed speed is ``|V| = sqrt(|u|^2 + (u . grad b)^2)``
(``docs/theory.md``).
"""

import numpy as np
from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def along_bed_speed(u, v, slope_x, slope_y):
    """``|V|`` of the horizontal velocity ``(u, v)`` on a bed of gradient
    ``(slope_x, slope_y)``; scalars, or arrays when called from Python.

    Examples
    --------
    >>> along_bed_speed(3.0, 0.0, 4.0 / 3.0, 0.0)
    5.0
    """
    vertical = u * slope_x + v * slope_y
    return np.sqrt(u * u + v * v + vertical * vertical)


@njit(cache=True, inline="always", error_model="numpy")
def record_maxima(max_thickness, max_speed, r, c, thickness, u, v, slope_x, slope_y):
    """Raise the running maxima of thickness and along-bed speed at ``(r, c)``.

    The two arrays of a :class:`~landlab_coulomb.state.RunningMaxima` come one by
    one: numba loses writes made through a tuple's arrays inside a parallel loop
    (``docs/decisions/named-state.md``).
    """
    if thickness > max_thickness[r, c]:
        max_thickness[r, c] = thickness
    speed = along_bed_speed(u, v, slope_x, slope_y)
    if speed > max_speed[r, c]:
        max_speed[r, c] = speed
