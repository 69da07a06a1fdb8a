"""Where the first-order reconstruction is too coarse to start a layer moving.

At order 1 the hydrostatic reconstruction sees a layer of thickness ``H`` on a
bed that drops ``dz`` per cell as a step: its face depth is ``H - dz``, so the
pressure difference across a cell keeps only a fraction of the driving force
``g H dz / dx`` of the plane (``docs/decisions/order-one-on-coarse-grids.md``).
Where that fraction falls below what friction needs, a layer that should slide
stays at rest. Order 2 reconstructs parallel to the bed and keeps all of it.
"""

import numpy as np


def first_order_driving_fraction(bed_drop, thickness):
    """Fraction of the driving force that order 1 keeps for a layer of
    ``thickness`` on a bed dropping ``bed_drop`` per cell (both m, >= 0).

    Across a cell the face depths are ``H`` and ``max(0, H - dz)``, so the
    pressure difference is ``g (H^2 - max(0, H - dz)^2) / 2`` against the
    plane's ``g H dz``: ``1 - dz / (2 H)`` while ``dz <= H``, then
    ``H / (2 dz)``.

    Examples
    --------
    >>> float(first_order_driving_fraction(0.0, 5.0))
    1.0
    >>> float(first_order_driving_fraction(5.0, 5.0))
    0.5
    >>> round(float(first_order_driving_fraction(5.774, 5.0)), 4)
    0.433
    """
    dz = np.asarray(bed_drop, dtype=float)
    h = np.asarray(thickness, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        fraction = np.where(dz <= h, 1.0 - dz / (2.0 * h), h / (2.0 * dz))
    return np.where(dz > 0.0, fraction, 1.0)


def slopes_at_order_one(bed, thickness, dx, dy):
    """``(full, kept)``: the bed slope ``|grad b|`` of each cell, and the
    slope whose driving force order 1 keeps there, each axis's ``b_x`` scaled
    by :func:`first_order_driving_fraction` of its drop ``dx |b_x|``.

    Parameters
    ----------
    bed, thickness : (rows, cols) arrays
        Bed elevation and vertical thickness (m).
    dx, dy : float
        Cell sizes (m).

    Examples
    --------
    A 5 m layer on a 30 degree plane keeps 43 % of its driving force on 10 m
    cells (a drop of 5.8 m per cell), so with friction of 20 degrees (63 %
    of the slope) it cannot start; on 2.5 m cells it keeps 86 %.

    >>> import math
    >>> slope = math.tan(math.radians(30.0))
    >>> def kept(spacing):
    ...     x = spacing * np.arange(6.0)
    ...     bed = np.tile(-slope * x, (3, 1))
    ...     h = np.full(bed.shape, 5.0)
    ...     full, kept = slopes_at_order_one(bed, h, spacing, spacing)
    ...     return round(float(kept[1, 2] / full[1, 2]), 3)
    >>> kept(10.0), kept(2.5)
    (0.433, 0.856)
    """
    slope_y, slope_x = np.gradient(bed, dy, dx)
    kept_x = slope_x * first_order_driving_fraction(dx * np.abs(slope_x), thickness)
    kept_y = slope_y * first_order_driving_fraction(dy * np.abs(slope_y), thickness)
    return np.hypot(slope_x, slope_y), np.hypot(kept_x, kept_y)
