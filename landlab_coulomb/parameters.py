"""The component's parameters: their checks, and the named tuples kernels read.

:class:`Parameters` holds the scalars of the scheme and :class:`Materials` the
node arrays of the material, both built once by
:class:`~landlab_coulomb.CoulombMixtureFlow` from its checked arguments.
"""

import math
from collections import namedtuple

import numpy as np

from .analytic import earth_pressure_coefficients

#: The scalars every kernel may read. ``order`` (1 or 2) of the reconstruction;
#: ``curvature``: the centripetal term of (31b); ``pressure_mode``: the first
#: scalar is ``p_bed`` (True) or ``lambda``; ``first_term``: (63) by its first
#: term; ``density`` (kg/m3); ``gravity`` (m/s2); ``dry_thickness`` (m); ``dx``,
#: ``dy`` (m); ``diffusivity`` ``D`` (m2/s); ``drag_coefficient`` ``3 v_f mu /
#: rho`` and ``viscosity`` ``v_f mu / rho`` (m2/s, 0 without lateral viscosity);
#: ``denominator_floor`` of ``g_0``; ``rheology``, a
#: :mod:`~landlab_coulomb.physics.basal_rheology` constant; ``rough_walls``:
#: closed nodes carry the transverse shear (30) (default False: free-slip,
#: ``docs/decisions/free-slip-closed-walls.md``);
#: ``inverse_turbulence_coefficient``: ``1 / xi`` (s2/m) of the Voellmy
#: rheology, read by it alone (default 0: no turbulent resistance).
Parameters = namedtuple(
    "Parameters",
    "order curvature pressure_mode first_term density gravity dry_thickness dx dy "
    "diffusivity drag_coefficient viscosity denominator_floor rheology rough_walls "
    "inverse_turbulence_coefficient",
    defaults=(False, 0.0),
)

#: Node arrays of the material: ``tan(phi_bed)``, ``k_act`` and ``k_pass`` of
#: (24)/(25) (1 with hydrostatic earth pressure) and ``sin(phi_int)`` (0 then).
Materials = namedtuple(
    "Materials", "tan_bed_friction k_active k_passive sin_internal_friction"
)

#: Floor of ``1 + grad(b) . grad(eta)`` in ``g_0``, so that ``g_0 <= 2 g``
#: (``docs/decisions/g0-denominator-floor.md``).
DENOMINATOR_FLOOR = 0.5


def unit_interval(x):
    return (0.0 <= x) & (x <= 1.0)


def check_choice(value, name, choices):
    """Raise a ValueError naming ``name`` unless ``value`` is one of ``choices``.

    Examples
    --------
    >>> check_choice("series", "pore_pressure_diffusion", ("series", "first_term"))
    >>> check_choice(3, "order", (1, 2))
    Traceback (most recent call last):
    ...
    ValueError: order: must be one of (1, 2), not 3
    """
    if value not in choices:
        raise ValueError(f"{name}: must be one of {choices}, not {value!r}")


def checked_number(value, name, allowed, is_allowed):
    """``float(value)``, or a ValueError naming the parameter and its range.

    Strings and booleans are refused: ``"0.5"`` or ``True`` is a mistake, not a
    number.

    Examples
    --------
    >>> checked_number(0.5, "cfl", "(0, 1)", lambda x: 0 < x < 1)
    0.5
    >>> checked_number(2.0, "cfl", "(0, 1)", lambda x: 0 < x < 1)
    Traceback (most recent call last):
    ...
    ValueError: cfl: must be in (0, 1), not 2.0
    >>> checked_number("0.5", "cfl", "(0, 1)", lambda x: 0 < x < 1)
    Traceback (most recent call last):
    ...
    ValueError: cfl: must be a number in (0, 1), not '0.5'
    """
    if isinstance(value, (str, bytes, bool, np.bool_)):
        raise ValueError(f"{name}: must be a number in {allowed}, not {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(
            f"{name}: must be a number in {allowed}, not {value!r}"
        ) from None
    if not math.isfinite(number) or not is_allowed(number):
        raise ValueError(f"{name}: must be in {allowed}, not {value!r}")
    return number


#: Largest friction angle accepted (degrees): k_pass of (24) grows without bound
#: as phi_int nears 90 degrees, and with it the wave speed of the time step.
MAX_FRICTION_ANGLE = 70.0


def checked_flag(value, name):
    """``value`` as a bool, or a ValueError unless it is one (``"no"`` is not).

    Examples
    --------
    >>> checked_flag(np.True_, "curvature")
    True
    >>> checked_flag("no", "curvature")
    Traceback (most recent call last):
    ...
    ValueError: curvature: must be True or False, not 'no'
    """
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name}: must be True or False, not {value!r}")
    return bool(value)


def node_values(value, name, number_of_nodes, allowed, is_allowed, shape=None):
    """A float or an array of one value per node, as a new float array (of
    ``shape`` if given); a ValueError naming the parameter and its ``allowed``
    range unless every value is finite and passes ``is_allowed`` (vectorised).

    Examples
    --------
    >>> node_values(2.0, "cohesion", 3, "[0, inf) Pa", lambda x: x >= 0)
    array([2., 2., 2.])
    >>> node_values([1.0, -1.0, 0.0], "cohesion", 3, "[0, inf) Pa", lambda x: x >= 0)
    Traceback (most recent call last):
    ...
    ValueError: cohesion: must be in [0, inf) Pa on every node
    """
    problem = (
        f"{name}: must be a number or an array of one number per node, "
        f"in {allowed}, not {value!r}"
    )
    if isinstance(value, (str, bytes, bool, np.bool_)):
        raise ValueError(problem)
    try:
        values = np.asarray(value)
        if values.dtype.kind not in "iuf":
            raise TypeError
        values = values.astype(float)
    except (TypeError, ValueError):
        raise ValueError(problem) from None
    if values.ndim == 0:
        values = np.full(number_of_nodes, float(values))
    elif values.shape != (number_of_nodes,):
        raise ValueError(
            f"{name}: must be a number or an array of one value per node "
            f"({number_of_nodes}), not shape {values.shape}"
        )
    if not np.all(np.isfinite(values)) or not np.all(is_allowed(values)):
        raise ValueError(f"{name}: must be in {allowed} on every node")
    return values.reshape(shape) if shape is not None else values


def tangent_of_angle(angle, name, number_of_nodes, shape):
    """tan of an angle in degrees given as a float or a node array, as ``shape``.

    Examples
    --------
    >>> tangent_of_angle(45.0, "bed_friction_angle", 4, (2, 2)).round(12)
    array([[1., 1.],
           [1., 1.]])
    """
    degrees = node_values(
        angle, name, number_of_nodes,
        f"[0, {MAX_FRICTION_ANGLE:g}] degrees (steeper angles make the "
        "earth-pressure wave speed and the time step impractical)",
        lambda a: (a >= 0.0) & (a <= MAX_FRICTION_ANGLE), shape,
    )  # fmt: skip
    return np.tan(np.radians(degrees))


def lateral_stress_materials(tan_bed_friction, tan_internal_friction, coulomb):
    """:class:`Materials` from the friction tangents; ``coulomb`` False gives the
    hydrostatic closure (``k = 1``, no transverse shear)."""
    shape = tan_bed_friction.shape
    if coulomb:
        k_act, k_pass = earth_pressure_coefficients(
            np.degrees(np.arctan(tan_internal_friction)),
            np.degrees(np.arctan(tan_bed_friction)),
        )
        return Materials(
            tan_bed_friction,
            np.broadcast_to(k_act, shape).copy(),
            np.broadcast_to(k_pass, shape).copy(),
            np.sin(np.arctan(tan_internal_friction)),
        )
    return Materials(tan_bed_friction, np.ones(shape), np.ones(shape), np.zeros(shape))
