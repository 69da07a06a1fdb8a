"""The one-pass field scan against the numpy masks it replaced."""

import numpy as np
import pytest

from landlab_coulomb.raster import field_scan
from landlab_coulomb.raster.neighbours import CLOSED, CORE, OPEN

MAX_SPEED = 1000.0


def _reference(kinds, z, h, u, v, p, age, wz, wh, wp):
    """The checks as whole-array numpy expressions."""
    core, usable = kinds == CORE, kinds != CLOSED

    def bad(values, low, high):
        values = values[core]
        return bool(np.any(~np.isfinite(values) | (values < low) | (values > high)))

    out = np.zeros(field_scan.RESULT_SIZE, dtype=bool)
    out[field_scan.BAD_BED] = not np.all(np.isfinite(z[usable]))
    out[field_scan.BAD_THICKNESS] = bad(h, 0.0, np.inf)
    out[field_scan.BAD_X_VELOCITY] = bad(u, -MAX_SPEED, MAX_SPEED)
    out[field_scan.BAD_Y_VELOCITY] = bad(v, -MAX_SPEED, MAX_SPEED)
    out[field_scan.BAD_PRESSURE] = bad(p, 0.0, np.inf)
    out[field_scan.BAD_AGE] = bad(age, 0.0, np.inf)
    out[field_scan.PRESSURE_EDITED] = bool(np.any(core & (p != wp)))
    out[field_scan.THICKNESS_EDITED] = bool(np.any(core & (h != wh)))
    out[field_scan.BED_EDITED] = not np.array_equal(z, wz)
    out[field_scan.MOVING] = bool(np.any(u[core] != 0.0) or np.any(v[core] != 0.0))
    return out


@pytest.mark.parametrize("seed", range(40))
def test_scan_matches_the_numpy_checks(seed):
    rng = np.random.default_rng(seed)
    shape = (7, 9)
    kinds = rng.choice([CORE, CORE, CORE, CLOSED, OPEN], size=shape).astype(np.int8)
    fields = [rng.uniform(0.0, 2.0, shape) for _ in range(6)]
    fields[2] = np.zeros(shape) if seed % 3 == 0 else fields[2] - 1.0  # velocities
    fields[3] = np.zeros(shape) if seed % 3 == 0 else fields[3] - 1.0
    written = [f.copy() for f in (fields[0], fields[1], fields[4])]
    # A few bad or edited values, on random nodes of random fields.
    for _ in range(seed % 4):
        target = fields[rng.integers(6)]
        r, c = rng.integers(shape[0]), rng.integers(shape[1])
        target[r, c] = rng.choice([np.nan, np.inf, -1.0, 2e3, 0.5])
    found = field_scan.scan_fields(kinds, *fields, *written, MAX_SPEED)
    expected = _reference(kinds, *fields, *written)
    assert found.tolist() == expected.tolist()


def test_absent_fields_are_neither_checked_nor_edited():
    kinds = np.full((3, 4), CORE, dtype=np.int8)
    h = np.ones((3, 4))
    none = field_scan.ABSENT
    found = field_scan.scan_fields(kinds, h, h, none, none, none, none, h, h, h, 1.0)
    assert not found.any()
