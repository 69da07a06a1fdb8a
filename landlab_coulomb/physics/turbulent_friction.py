"""Voellmy's turbulent basal resistance, ``tau = rho g |V|^2 / xi``: an option
beside the Coulomb friction of (31), not a term of (39).

Voellmy (1955) and Salm (1993) add this velocity-squared resistance to the
Coulomb friction; ``xi`` (m/s2) is the turbulence coefficient. In the
horizontal frame of ``docs/theory.md`` it decelerates the horizontal speed
``s = |u|`` by ``beta s^2``. It is applied implicitly after the Coulomb
projection (``docs/decisions/voellmy-turbulent-resistance.md``): the speed
``R`` left by that projection becomes the root ``s`` of

    s = R - dt beta s^2,

so that a cell the Coulomb friction stops stays stopped, and a moving one
approaches its terminal speed without overshoot at any step.
"""

import math

from numba import njit

from .kinematics import along_bed_speed


@njit(cache=True, inline="always", error_model="numpy")
def turbulent_coefficient(
    u, v, bed_dx, bed_dy, cos_theta, thickness, inverse_turbulence_coefficient,
    gravity,
):  # fmt: skip
    """``beta`` (1/m): the turbulent deceleration of the horizontal speed ``s``
    is ``beta s^2``.

    Per unit horizontal area the resistance is ``tau / c`` along the bed,
    against ``V``; its horizontal part is that times ``|u| / |V|``, and divided
    by ``rho H`` it decelerates ``s`` by ``g |V| |u| / (xi h)``, ``h = c H``
    the bed-normal thickness. So ``beta = g (|V| / |u|) / (xi h)``, which
    depends on the direction of ``(u, v)`` only. ``thickness`` is the vertical
    ``H``; ``inverse_turbulence_coefficient`` is ``1 / xi`` (s2/m). At rest
    there is no direction and no resistance: 0.

    Examples
    --------
    Along the fall line of a 30 degree plane ``|V| = |u| / c``, so ``beta =
    g / (xi c h) = g / (xi c^2 H)``:

    >>> import math
    >>> t = math.tan(math.radians(30.0)); c = math.cos(math.radians(30.0))
    >>> beta = turbulent_coefficient(2.0, 0.0, -t, 0.0, c, 1.0, 1 / 500, 9.8)
    >>> round(beta / (9.8 / (500 * c * c)), 12)
    1.0
    >>> turbulent_coefficient(0.0, 0.0, -t, 0.0, c, 1.0, 1 / 500, 9.8)
    0.0
    """
    speed = math.sqrt(u * u + v * v)
    if speed <= 0.0:
        return 0.0
    speed_ratio = along_bed_speed(u, v, bed_dx, bed_dy) / speed
    bed_normal_thickness = cos_theta * thickness
    return gravity * inverse_turbulence_coefficient * speed_ratio / bed_normal_thickness


@njit(cache=True, inline="always", error_model="numpy")
def turbulent_projection(u, v, beta_dt):
    """The velocity ``(u, v)`` after the implicit turbulent deceleration over a
    step: the speed ``s`` solving ``s = R - beta_dt s^2``, ``R = |(u, v)|``,
    direction kept.

    The root is written ``2 R / (1 + sqrt(1 + 4 beta_dt R))``, which has no
    cancellation for small ``beta_dt R`` (the textbook form subtracts two
    nearly equal numbers there). ``beta_dt`` 0 returns ``(u, v)`` unchanged.

    Examples
    --------
    ``R = 2``, ``beta_dt = 0.25``: ``s^2 + 4 s - 8 = 0``, ``s = 2 sqrt(3) - 2``:

    >>> u, v = turbulent_projection(1.2, 1.6, 0.25)
    >>> round(math.hypot(u, v), 12) == round(2.0 * math.sqrt(3.0) - 2.0, 12)
    True
    >>> round(u / v, 12)
    0.75
    >>> turbulent_projection(1.2, 1.6, 0.0)
    (1.2, 1.6)
    """
    speed = math.sqrt(u * u + v * v)
    scale = 2.0 / (1.0 + math.sqrt(1.0 + 4.0 * beta_dt * speed))
    return u * scale, v * scale
