"""The basal rheology seam: which resistance the bed applies, (31) and beyond.

A basal rheology maps a cell's trial velocity after the explicit update to its
velocity after basal resistance over ``dt``, implicitly, so that a cell whose
driving impulse the bed can hold ends the step exactly at rest. The rheology is
chosen by an integer, ``Parameters.rheology``; a new one is one more module
and one more branch of :func:`basal_resistance`.

- :data:`COULOMB`: the effective-stress Coulomb friction of (31a)/(31b),
  :mod:`.coulomb_friction`.
- :data:`VOELLMY`: that friction plus Voellmy's turbulent resistance
  ``rho g |V|^2 / xi``, :mod:`.turbulent_friction`, applied implicitly after
  the Coulomb projection (``docs/decisions/voellmy-turbulent-resistance.md``).

The basal viscous drag ``3 v_f mu v / h`` of (39) is integrated separately over
the whole step, :mod:`.basal_drag`.
"""

from numba import njit

from ..raster.neighbours import is_wet
from .coulomb_friction import centripetal_term, coulomb_deceleration, project_velocity
from .turbulent_friction import turbulent_coefficient, turbulent_projection

COULOMB = 0
VOELLMY = 1

RHEOLOGIES = {"coulomb": COULOMB, "voellmy": VOELLMY}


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
    slope_x, slope_y = geometry.slope_x[r, c], geometry.slope_y[r, c]
    cos_theta = geometry.cos_theta[r, c]
    impulse = dt * coulomb_deceleration(
        u_trial, v_trial, slope_x, slope_y, cos_theta, friction_coefficient, g0,
        curvature, parameters.gravity,
    )  # fmt: skip
    u, v = project_velocity(u_trial, v_trial, 1.0, impulse)
    if parameters.rheology == VOELLMY:
        # On the speed R = s* - dt a_c the Coulomb projection leaves, so that
        # together they solve s = s* - dt a_c - dt beta s^2, and a cell it
        # stops stays stopped.
        beta = turbulent_coefficient(
            u_trial, v_trial, slope_x, slope_y, cos_theta, thickness,
            parameters.inverse_turbulence_coefficient, parameters.gravity,
        )  # fmt: skip
        u, v = turbulent_projection(u, v, dt * beta)
    # The impulse stays the Coulomb friction's alone: a turbulent resistance
    # vanishes at rest, so it holds nothing there (the rest test, rest.py).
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
