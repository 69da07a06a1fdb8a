"""The draining-time limiter (Bollermann et al. 2013): no cell is drained below
zero, and no mass is deleted (``docs/decisions/draining-time-limiter.md``)."""

from numba import njit, prange

from ..raster.neighbours import CORE
from ..raster.wet_region import columns_of


@njit(cache=True, parallel=True, error_model="numpy")
def draining_factors(
    thickness, kinds, mass_x, mass_y, dt, dx, dy, region, spans, grown_spans, factor
):  # fmt: skip
    """Scale of each cell's outgoing fluxes so that no cell is drained below zero.

    Conservative, and equal to 1 wherever the CFL condition alone keeps the
    thickness positive. Computed on the region's cells within the row
    ``spans``; the other cells of the ``grown_spans`` (the neighbours those
    cells read) get 1.
    """
    r0, r1, c0, c1 = region
    nrows, ncols = thickness.shape
    ra, rb = max(r0 - 1, 0), min(r1 + 1, nrows)
    ca, cb = max(c0 - 1, 0), min(c1 + 1, ncols)
    for r in prange(ra, rb):
        first, stop = columns_of(grown_spans, r, ca, cb)
        inner_first, inner_stop = columns_of(spans, r, c0, c1)
        for c in range(first, stop):
            factor[r, c] = 1.0
            outside = r < r0 or r >= r1 or c < inner_first or c >= inner_stop
            if outside or kinds[r, c] != CORE:
                continue
            out = (max(mass_x[r, c], 0.0) - min(mass_x[r, c - 1], 0.0)) / dx + (
                max(mass_y[r, c], 0.0) - min(mass_y[r - 1, c], 0.0)
            ) / dy
            out *= dt
            h = thickness[r, c]
            if out > h:
                factor[r, c] = h / out


@njit(cache=True, inline="always", error_model="numpy")
def upwind_limiters(mass_x, mass_y, factor, r, c):
    """The limiter of each face of cell ``(r, c)``, ``(east, west, north,
    south)``: the draining factor of the cell the face's mass leaves."""
    fe = mass_x[r, c]
    fw = mass_x[r, c - 1]
    fn = mass_y[r, c]
    fs = mass_y[r - 1, c]
    return (
        factor[r, c] if fe > 0.0 else factor[r, c + 1],
        factor[r, c - 1] if fw > 0.0 else factor[r, c],
        factor[r, c] if fn > 0.0 else factor[r + 1, c],
        factor[r - 1, c] if fs > 0.0 else factor[r, c],
    )
