"""Transverse Coulomb shear, (30): the solid's shear stress between columns.

On each face the tangential force (per unit face length and density) is
bounded by the depth-integrated (30),

    |T| <= sin(phi_int) k P cos(theta),

with ``k P = P + F`` from the face's earth-pressure force ``F`` and ``cos(theta)``
because (30)'s ``rho g_z h^2`` is written on the bed-normal thickness
``h = cos(theta) H``. It is applied in the dissipative form, as the bounded
projection of :mod:`.internal_stress`: it moves momentum from faster to slower
columns and never adds kinetic energy (``docs/theory.md``, the erratum).

(30) resists shear in the fall-line frame (``s`` down the fall line, ``n``
across it), not in the grid's. A pure normal strain rate of that frame,
``eps_ss`` along ``s`` and ``eps_nn`` across, has the grid shear rates

    du/dy = dv/dx = (eps_ss - eps_nn) sin(alpha) cos(alpha)        (alpha: s to x)

so a face's tangential velocity difference carries ``spacing`` times that
much extension, which (30) must not resist. :func:`frame_extension_rate` gives
it from the velocity gradient of a cell, :func:`frame_extension_field` on the
wet cells, and the projection targets it instead of zero, clamped to the
face's trial strain so that the force still opposes the relative motion
(``docs/decisions/earth-pressure-metric.md``).
"""

import math

from numba import njit, prange

from ..raster.neighbours import CORE, GHOST, is_wet
from ..raster.wet_region import columns_of

#: Bed slope (tan theta) from which the fall line is the shear's frame; below
#: it the extension offset fades as ``|grad b|^2 / FRAME_SLOPE^2`` to 0 on flat
#: ground, where the fall line is undefined.
FRAME_SLOPE = math.tan(math.radians(5.0))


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


@njit(cache=True, inline="always", error_model="numpy")
def frame_extension_rate(slope_x, slope_y, du_dx, du_dy, dv_dx, dv_dy):
    """The grid shear rate (1/s) that the fall-line frame's normal strain makes.

    With ``p, q = slope_x, slope_y``, ``m = p^2 + q^2`` and the frame's normal
    strain rates ``eps_ss - eps_nn = cos(2 alpha)(du/dx - dv/dy) + sin(2
    alpha)(du/dy + dv/dx)``,

        R = w (p q / m) [(p^2 - q^2)(du/dx - dv/dy) + 2 p q (du/dy + dv/dx)] / m,

    ``(eps_ss - eps_nn) sin(alpha) cos(alpha)`` weighted by ``w = min(1, m /
    FRAME_SLOPE^2)``. Exactly 0 where the fall line is along a grid axis
    (``p q = 0``) and on flat ground; continuous as ``m -> 0`` (``|R| <= m /
    FRAME_SLOPE^2 (|du/dx - dv/dy| + |du/dy + dv/dx|) / 2``); 0 for an
    isotropic gradient (a radially spreading pile) in any frame.

    Examples
    --------
    A uniform extension ``eps = 0.1`` along a 35 degree fall line at
    ``alpha = 30`` degrees to x: the whole of ``dv/dx`` is extension.

    >>> import math
    >>> a, slope, eps = math.radians(30.0), math.tan(math.radians(35.0)), 0.1
    >>> c, s = math.cos(a), math.sin(a)
    >>> rate = frame_extension_rate(
    ...     -slope * c, -slope * s, eps * c * c, eps * c * s, eps * c * s, eps * s * s
    ... )
    >>> round(rate, 12), round(eps * c * s, 12)
    (0.043301270189, 0.043301270189)
    >>> frame_extension_rate(-0.7, 0.0, 0.1, 0.2, 0.3, 0.4)
    0.0
    >>> frame_extension_rate(0.0, 0.0, 0.1, 0.2, 0.3, 0.4)
    0.0
    """
    pq = slope_x * slope_y
    if pq == 0.0:
        return 0.0
    m = slope_x * slope_x + slope_y * slope_y
    weight = min(1.0, m / (FRAME_SLOPE * FRAME_SLOPE))
    difference = (slope_x * slope_x - slope_y * slope_y) * (du_dx - dv_dy) + (
        2.0 * pq * (du_dy + dv_dx)
    )
    return weight * (pq / m) * (difference / m)


@njit(cache=True, inline="always", error_model="numpy")
def _flow_neighbour(kinds, thickness, dry_thickness, r, c, dr, dc):
    """``(row, col, wet)`` of the neighbour ``(r + dr, c + dc)``: a looped
    ghost stands for its twin (whose velocity is current during a stage), and
    ``wet`` says whether it is a wet core cell."""
    nrows, ncols = kinds.shape
    r2, c2 = r + dr, c + dc
    if not (0 <= r2 < nrows and 0 <= c2 < ncols):
        return r2, c2, False
    if kinds[r2, c2] == GHOST:
        if dc != 0:
            c2 = ncols - 2 if c2 == 0 else 1
        else:
            r2 = nrows - 2 if r2 == 0 else 1
    wet = kinds[r2, c2] == CORE and is_wet(thickness[r2, c2], dry_thickness)
    return r2, c2, wet


@njit(cache=True, inline="always", error_model="numpy")
def _derivative(field, kinds, thickness, dry_thickness, r, c, dr, dc, spacing):
    """Centred difference of ``field`` along ``(dr, dc)`` at a wet cell,
    one-sided beside a cell that is not wet core, 0 if neither side is."""
    rb, cb, back = _flow_neighbour(kinds, thickness, dry_thickness, r, c, -dr, -dc)
    ra, ca, ahead = _flow_neighbour(kinds, thickness, dry_thickness, r, c, dr, dc)
    if back and ahead:
        return 0.5 * (field[ra, ca] - field[rb, cb]) / spacing
    if ahead:
        return (field[ra, ca] - field[r, c]) / spacing
    if back:
        return (field[r, c] - field[rb, cb]) / spacing
    return 0.0


@njit(cache=True, parallel=True, error_model="numpy")
def frame_extension_field(
    kinds, thickness, x_velocity, y_velocity, slope_x, slope_y, dry_thickness,
    dx, dy, region, spans, out,
):  # fmt: skip
    """:func:`frame_extension_rate` on the region's wet core cells within the
    row ``spans`` (0 on the others there), from the cell-centred velocity
    gradient over wet core neighbours (:func:`_derivative`). Written to
    ``out`` in place."""
    r0, r1, c0, c1 = region
    for r in prange(r0, r1):
        first, stop = columns_of(spans, r, c0, c1)
        for c in range(first, stop):
            out[r, c] = 0.0
            if kinds[r, c] != CORE or not is_wet(thickness[r, c], dry_thickness):
                continue
            if slope_x[r, c] * slope_y[r, c] == 0.0:
                continue
            u, v, h, dry = x_velocity, y_velocity, thickness, dry_thickness
            out[r, c] = frame_extension_rate(
                slope_x[r, c], slope_y[r, c],
                _derivative(u, kinds, h, dry, r, c, 0, 1, dx),
                _derivative(u, kinds, h, dry, r, c, 1, 0, dy),
                _derivative(v, kinds, h, dry, r, c, 0, 1, dx),
                _derivative(v, kinds, h, dry, r, c, 1, 0, dy),
            )  # fmt: skip
