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


def dam_break_strip(theta, h0, length, n_up, n_dn, dxi):
    """A 3-row strip in slope coordinates for dam breaks on a plane.

    Closed top and bottom rows, open ends; slope-parallel cells of ``dxi``
    (horizontal spacing ``dxi cos(theta)``), bed ``b = -xi sin(theta)``, the dam
    on the face at ``xi = 0`` with ``n_up`` cells behind it and ``n_dn`` ahead,
    and a reservoir of bed-normal thickness ``h0`` over ``-length < xi < 0``.
    Returns ``(grid, xi)``, ``xi`` the cell centres along the strip.
    """
    from landlab import RasterModelGrid

    th = np.radians(theta)
    cos_t = np.cos(th)
    ncols = n_up + n_dn
    grid = RasterModelGrid((3, ncols), xy_spacing=dxi * cos_t)
    grid.set_closed_boundaries_at_grid_edges(False, True, False, True)
    xi = (np.arange(ncols) - n_up + 0.5) * dxi
    xi_node = np.tile(xi, 3)
    grid.add_field("topographic__elevation", -xi_node * np.sin(th), at="node")
    grid.add_field(
        "mass_flow__thickness",
        np.where((xi_node < 0.0) & (xi_node > -length), h0 / cos_t, 0.0),
        at="node",
    )
    return grid, xi
