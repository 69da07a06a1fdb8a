"""Shared test set-up."""

import sys
from pathlib import Path

import numba
import numpy as np
import pytest

# Study-only kernels (the explicit switch of earth pressure) live in benchmarks/.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))


@pytest.fixture(autouse=True)
def _one_numba_thread():
    """Run every test on one numba thread, and restore the count afterwards.

    Every kernel writes its own rows only, so results do not depend on the
    thread count (``test_conservation_and_symmetry`` checks that bit for bit).
    On a shared 2-core machine with other jobs running, though, numba's parallel
    regions stall at their barriers: the same 1.5 s slab run took 0.16 to 6.1 s
    with 2 threads and 0.22 s with 1.
    """
    before = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(before)


def msh2021_or_skip():
    """The bundled msh2021 scene, or skip the test where its data is missing."""
    from landlab_coulomb.scenes import msh2021

    try:
        return msh2021()
    except FileNotFoundError as error:
        pytest.skip(f"msh2021 data folder not available: {error}")


def smooth_noise(rng, shape, amplitude, passes=3):
    """Random field smoothed by ``passes`` 5-point averages, scaled to
    ``amplitude`` (periodic, so it also suits looped grids)."""
    a = rng.standard_normal(shape)
    for _ in range(passes):
        a = (
            a
            + np.roll(a, 1, 0)
            + np.roll(a, -1, 0)
            + np.roll(a, 1, 1)
            + np.roll(a, -1, 1)
        ) / 5.0
    return amplitude * a / np.abs(a).max()
