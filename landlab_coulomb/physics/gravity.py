"""Gravity and the lateral pressure of (39): ``rho g_x h`` and ``-h d(sigma)/dx``.

On the horizontal raster (``docs/theory.md``) the static basal normal stress
per unit mass and vertical thickness is

    g_0 = g / (1 + grad(b) . grad(eta)),   eta = b + H,

and gravity with the hydrostatic lateral pressure is ``-g_0 H grad(eta)``
per unit horizontal area. The finite volumes split it in the well-balanced way
of the hydrostatic reconstruction (Audusse et al. 2004): the pressure
``g_0 H^2 / 2`` of each face state (:func:`hydrostatic_pressure`), each side's
correction between its own and the reconstructed state
(:func:`reconstruction_correction`), and the bed-slope force of the mass in the
cell (:func:`bed_slope_force`). Each cell applies its own ``g_0``
(``docs/decisions/per-cell-gravity-in-fluxes.md``).
"""

from numba import njit

from ..raster.neighbours import is_wet


@njit(cache=True, inline="always", error_model="numpy")
def free_surface_tilt(
    thickness, bed_slope, free_surface_difference, spacing, dry_thickness
):
    """One axis's term of ``grad(b) . grad(eta)``: with the reconstructed
    free-surface difference in a wet cell; mass arriving in a dry cell is taken
    as parallel to the bed."""
    if is_wet(thickness, dry_thickness):
        return bed_slope * free_surface_difference / spacing
    return bed_slope * bed_slope


@njit(cache=True, inline="always", error_model="numpy")
def normal_gravity(gravity, tilt_x, tilt_y, bed_slope_squared, denominator_floor):
    """``g_0``, the lateral-pressure gravity of ``-g_0 H grad(eta)``.

    Where the layer thickens up the fall line or not at all
    (``grad(b) . grad(H) <= 0``), ``g_0 = g / (1 + grad(b) . grad(eta))``, the
    denominator floored at ``denominator_floor``
    (``docs/decisions/g0-denominator-floor.md``). Where it thins down the fall
    line (fans, fronts), ``g_0 = g c^2 (1 - c^2 |grad b|^2 grad(b) . grad(H) /
    grad(b) . grad(eta))``, with which ``-g_0 H grad(eta)`` is Savage and
    Hutter's along the fall line at any thickness gradient; the two agree to
    first order in ``grad(H)``, and the second stays within ``[g c^4, g c^2]``
    where the first would fall to 0 at a steep front
    (``docs/decisions/g0-at-fronts.md``).

    Examples
    --------
    A layer parallel to a 45 degree bed (``grad(b) . grad(eta) = 1``):

    >>> normal_gravity(10.0, 1.0, 0.0, 1.0, 0.5)
    5.0

    A very steep front on it tends to ``g cos^4 = g / 4``:

    >>> round(normal_gravity(10.0, 1e9, 0.0, 1.0, 0.5), 6)
    2.5
    """
    tilt = tilt_x + tilt_y
    thinning = tilt - bed_slope_squared
    if thinning <= 0.0:
        return gravity / max(1.0 + tilt, denominator_floor)
    cos2 = 1.0 / (1.0 + bed_slope_squared)
    return gravity * cos2 * (1.0 - cos2 * bed_slope_squared * thinning / tilt)


@njit(cache=True, inline="always", error_model="numpy")
def bed_normal_gravity(gravity, cos_theta):
    """``g cos^2(theta)``: the static basal normal stress per unit mass and
    vertical thickness that friction sees. The lateral pressure acts along the
    bed and does not load it (Savage and Hutter), so unlike ``g_0`` it carries
    no ``grad(H)`` (``docs/decisions/friction-normal-stress.md``).

    Examples
    --------
    >>> round(bed_normal_gravity(10.0, 0.5**0.5), 12)  # 45 degrees
    5.0
    """
    return gravity * cos_theta * cos_theta


@njit(cache=True, error_model="numpy")
def static_normal_stress(density, g0, thickness):
    """``sigma_0 = rho g_0 H`` (Pa), the static basal normal stress; scalars or
    arrays.

    Examples
    --------
    >>> static_normal_stress(2000.0, 9.0, 2.0)
    36000.0
    """
    return density * g0 * thickness


@njit(cache=True, inline="always", error_model="numpy")
def hydrostatic_pressure(g0, thickness):
    """``g_0 H^2 / 2``: the depth-integrated hydrostatic pressure per density.

    Examples
    --------
    >>> hydrostatic_pressure(10.0, 2.0)
    20.0
    """
    return 0.5 * g0 * thickness * thickness


@njit(cache=True, inline="always", error_model="numpy")
def reconstruction_correction(g_cell, thickness, g_face, thickness_at_face):
    """A side's pressure correction ``(g_cell H^2 - g_face H*^2) / 2`` between its
    own face state ``H`` and the hydrostatically reconstructed ``H*``: it carries
    the bed step, and ``g_cell`` differs from the face's mean ``g_face``.

    Examples
    --------
    >>> reconstruction_correction(10.0, 2.0, 10.0, 1.0)
    15.0
    """
    return 0.5 * (
        g_cell * thickness * thickness - g_face * thickness_at_face * thickness_at_face
    )


@njit(cache=True, inline="always", error_model="numpy")
def bed_slope_force(
    order, g0, thickness_in, thickness_after_flux, bed_slope_x, bed_slope_y,
    dry_thickness,
):  # fmt: skip
    """Force of gravity along the bed on a cell, ``-g_0 H grad(b)`` per unit
    area and density (m2/s2), the cell part of ``-g_0 H grad(eta)``.

    At second order ``H`` is the stage's input thickness in a cell that was wet,
    so the source is evaluated at the same time level as the fluxes (the stage
    is then a forward-Euler step and SSP-RK2 second order in time,
    ``docs/decisions/gravity-at-stage-input.md``); a cell wetted during the
    stage takes the mass that arrived, so that new front cells are driven as
    well as braked. At first order the bed force of the mass already there is
    in the fluxes, and only the change of ``H`` is added
    (``docs/decisions/gravity-with-friction.md``).

    Examples
    --------
    >>> bed_slope_force(2, 10.0, 2.0, 2.5, -0.5, 0.0, 1e-6)[0]  # wet: H in
    10.0
    >>> bed_slope_force(2, 10.0, 0.0, 2.5, -0.5, 0.0, 1e-6)[0]  # wetted: H after
    12.5
    """
    if order != 2:
        weight = thickness_after_flux - thickness_in
    elif is_wet(thickness_in, dry_thickness):
        weight = thickness_in
    else:
        weight = thickness_after_flux
    return -(g0 * weight * bed_slope_x), -(g0 * weight * bed_slope_y)


@njit(cache=True, inline="always", error_model="numpy")
def reconstructed_bed_slope(
    thickness, slope_free_surface, slope_thickness, bed_slope, spacing, dry_thickness
):
    """The bed slope the fluxes saw in a cell: free-surface minus thickness
    difference (exact on planes, well-balanced at rest); for a cell that was
    dry, the bed gradient under the arriving mass."""
    if is_wet(thickness, dry_thickness):
        return (slope_free_surface - slope_thickness) / spacing
    return bed_slope
