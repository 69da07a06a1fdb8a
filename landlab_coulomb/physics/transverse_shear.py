"""Transverse Coulomb shear, (30): the solid's shear stress between columns.

On each face the tangential force (per unit face length and density) is
bounded by the depth-integrated (30),

    |T| <= sin(phi_int) k P cos(theta),

with ``k P = P + F`` from the face's earth-pressure force ``F`` and ``cos(theta)``
because (30)'s ``rho g_z h^2`` is written on the bed-normal thickness
``h = cos(theta) H``. It is applied in the dissipative form, as the bounded
projection of :mod:`.internal_stress`: it moves momentum from faster to slower
columns and never adds kinetic energy (``docs/theory.md``, the erratum).
"""

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def shear_force_bound(sin_internal_friction, cos_theta, pressure, normal_force):
    """The largest transverse shear force a face can carry.

    Examples
    --------
    >>> shear_force_bound(0.5, 0.8, 10.0, 5.0)
    6.0
    >>> shear_force_bound(0.5, 0.8, 10.0, -20.0)
    0.0
    """
    return sin_internal_friction * cos_theta * max(pressure + normal_force, 0.0)
