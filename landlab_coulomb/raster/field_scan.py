"""One pass over the grid's fields between calls: are they valid, and what did
the user change?

:class:`~landlab_coulomb.CoulombMixtureFlow` checks and re-reads its fields at
every call, since users may edit them in between. Done with numpy masks that
took a dozen passes over the raster, a call cost 125 ms on a 2048 x 2048 DEM
whatever the size of the flow. :func:`scan_fields` does it in one pass
(``docs/decisions/field-scan.md``).
"""

import math

import numpy as np
from numba import njit, prange

from .neighbours import CLOSED, CORE

#: Indices of :func:`scan_fields`' result: the invalid fields, in the order in
#: which their errors are raised; then what changed since the component wrote
#: the fields.
(
    BAD_BED, BAD_THICKNESS, BAD_X_VELOCITY, BAD_Y_VELOCITY, BAD_PRESSURE, BAD_AGE,
    PRESSURE_EDITED, THICKNESS_EDITED, BED_EDITED, MOVING,
) = range(10)  # fmt: skip
RESULT_SIZE = 10

#: Stands for a field that is not on the grid.
ABSENT = np.zeros((0, 0))


@njit(cache=True, inline="always", error_model="numpy")
def _not_in(value, low, high):
    """Not finite, or outside ``[low, high]``."""
    return not (math.isfinite(value) and low <= value <= high)


@njit(cache=True, parallel=True, error_model="numpy")
def scan_fields(
    kinds, bed, thickness, x_velocity, y_velocity, pressure, age, written_bed,
    written_thickness, written_pressure, max_speed,
):  # fmt: skip
    """Which checks fail and what changed, over the whole raster.

    ``x_velocity``, ``y_velocity``, ``pressure`` and ``age`` may be empty
    (:data:`ABSENT`: a field not on the grid; nothing to check, nothing
    changed), so that one compiled kernel serves every call. Returns a
    boolean array indexed by this module's constants:

    - ``BAD_BED``: a bed that is not finite where a node is not closed;
    - ``BAD_THICKNESS``, ``BAD_PRESSURE``, ``BAD_AGE``: a value on a core node
      that is not finite or is negative; ``BAD_X_VELOCITY``,
      ``BAD_Y_VELOCITY``: not finite or faster than ``max_speed``;
    - ``PRESSURE_EDITED``, ``THICKNESS_EDITED``: a core node that differs from
      what the component wrote; ``BED_EDITED``: any node (NaN differs from
      itself, as in ``np.array_equal``); ``MOVING``: a core node with a
      velocity other than 0.

    Examples
    --------
    >>> import numpy as np
    >>> kinds = np.full((3, 3), CORE, dtype=np.int8)
    >>> h = np.ones((3, 3))
    >>> none = ABSENT
    >>> found = scan_fields(kinds, h, h, none, none, none, none, h, h, h, 1e3)
    >>> int(found.sum())
    0
    >>> h2 = h.copy()
    >>> h2[1, 1] = -1.0
    >>> found = scan_fields(kinds, h, h2, none, none, none, none, h, h, h, 1e3)
    >>> bool(found[BAD_THICKNESS]), bool(found[THICKNESS_EDITED])
    (True, True)
    """
    nrows, ncols = kinds.shape
    rows = np.zeros((nrows, RESULT_SIZE), dtype=np.bool_)
    has_u, has_v = x_velocity.size > 0, y_velocity.size > 0
    has_p, has_age = pressure.size > 0, age.size > 0
    for r in prange(nrows):
        # Local flags: a store to the array in the inner loop would be slower.
        bad_z = bad_h = bad_u = bad_v = bad_p = bad_a = False
        new_z = new_h = new_p = moving = False
        for c in range(ncols):
            kind = kinds[r, c]
            z = bed[r, c]
            new_z |= z != written_bed[r, c]
            bad_z |= kind != CLOSED and not math.isfinite(z)
            if kind != CORE:
                continue
            h = thickness[r, c]
            bad_h |= _not_in(h, 0.0, np.inf)
            new_h |= h != written_thickness[r, c]
            if has_u:
                u = x_velocity[r, c]
                bad_u |= _not_in(u, -max_speed, max_speed)
                moving |= u != 0.0
            if has_v:
                v = y_velocity[r, c]
                bad_v |= _not_in(v, -max_speed, max_speed)
                moving |= v != 0.0
            if has_p:
                p = pressure[r, c]
                bad_p |= _not_in(p, 0.0, np.inf)
                new_p |= p != written_pressure[r, c]
            if has_age:
                bad_a |= _not_in(age[r, c], 0.0, np.inf)
        found = rows[r]
        found[BAD_BED], found[BAD_THICKNESS] = bad_z, bad_h
        found[BAD_X_VELOCITY], found[BAD_Y_VELOCITY] = bad_u, bad_v
        found[BAD_PRESSURE], found[BAD_AGE] = bad_p, bad_a
        found[PRESSURE_EDITED], found[THICKNESS_EDITED] = new_p, new_h
        found[BED_EDITED], found[MOVING] = new_z, moving
    result = np.zeros(RESULT_SIZE, dtype=np.bool_)
    for r in range(nrows):
        for k in range(RESULT_SIZE):
            result[k] |= rows[r, k]
    return result
