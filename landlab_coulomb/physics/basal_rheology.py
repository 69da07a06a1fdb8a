"""The basal rheology seam: which resistance the bed applies, (31) and beyond.

A basal rheology maps a cell's trial velocity after the explicit update to its
velocity after basal resistance over ``dt``, implicitly, so that a cell whose
driving impulse the bed can hold ends the step exactly at rest. The rheology is
chosen by an integer, ``Parameters.rheology``; a new one (a velocity-dependent
turbulent resistance, say) is one more module and one more branch of
:func:`basal_resistance`.

- :data:`COULOMB`: the effective-stress Coulomb friction of (31a)/(31b),
  :mod:`.coulomb_friction`.

The basal viscous drag ``3 v_f mu v / h`` of (39) is integrated separately over
the whole step, :mod:`.basal_drag`.
"""

from numba import njit

from ..raster.neighbours import is_wet
from .coulomb_friction import centripetal_term, coulomb_deceleration, project_velocity

COULOMB = 0

RHEOLOGIES = {"coulomb": COULOMB}


@njit(cache=True, inline="always", error_model="numpy")
def basal_resistance(
    parameters, geometry, r, c, thickness, u_trial, v_trial, u_in, v_in,
    friction_coefficient, g0, dt,
):  # fmt: skip
    """``(u, v, impulse)``: the velocity of cell ``(r, c)`` after basal
    resistance over ``dt``, and the largest speed (m/s) the bed could take from
    it, which is what it holds at rest.

    ``u_in, v_in`` is the stage's input velocity, from which the centripetal
    term of (31b) is taken; a dry cell has no velocity and no impulse.
    """
    if not is_wet(thickness, parameters.dry_thickness):
        return 0.0, 0.0, 0.0
    curvature = 0.0
    if parameters.curvature:
        curvature = centripetal_term(geometry, r, c, u_in, v_in)
    # parameters.rheology == COULOMB: the only rheology so far.
    impulse = dt * coulomb_deceleration(
        u_trial, v_trial, geometry.slope_x[r, c], geometry.slope_y[r, c],
        geometry.cos_theta[r, c], friction_coefficient, g0, curvature,
        parameters.gravity,
    )  # fmt: skip
    u, v = project_velocity(u_trial, v_trial, 1.0, impulse)
    return u, v, impulse


@njit(cache=True, inline="always", error_model="numpy")
def resist_basal_motion(
    parameters, geometry, r, c, thickness, u_trial, v_trial, u_in, v_in,
    friction_coefficient, g0, dt,
):  # fmt: skip
    """Velocity of cell ``(r, c)`` after basal resistance over ``dt``
    (:func:`basal_resistance` without the impulse)."""
    u, v, _ = basal_resistance(
        parameters, geometry, r, c, thickness, u_trial, v_trial, u_in, v_in,
        friction_coefficient, g0, dt,
    )  # fmt: skip
    return u, v
