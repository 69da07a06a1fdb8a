"""Kernel sets: the boundary between the time stepper and the hardware.

:class:`~landlab_coulomb.stepper.SSPRK2Stepper` does all its work through a
backend, an object with the operations below, each taking the named containers
of :mod:`landlab_coulomb.state`, a region ``(r0, r1, c0, c1)`` and, for the
cell kernels, the row spans within it that hold the flow
(:func:`~landlab_coulomb.raster.wet_region.row_spans`):

- ``bed_geometry(bed, kinds, dx, dy, region, spans, geometry)``;
- ``prepare_stage(state, bed, kinds, geometry, materials, parameters, region,
  spans, slopes, coefficients) -> rate``;
- ``face_fluxes(direction, state, bed, kinds, slopes, coefficients, parameters,
  spacing, region, spans, faces)``;
- ``draining_factors(thickness, kinds, mass_x, mass_y, dt, dx, dy, region,
  spans, grown_spans, factor)``;
- ``explicit_update(...) -> (moved, clipped, outflow)``;
- ``internal_stresses(dt, state_in, state_out, coefficients, kinds, materials,
  geometry, memories, parameters, region) -> unsettled``;
- ``basal_update(..., record=None) -> (rate, moving)``;
- ``basal_drag(...)``;
- ``creep_is_held(state, kinds, coefficients, materials, geometry, memories,
  record, dt, parameters, region) -> bool``;
- ``record_maxima(state, bed, kinds, dx, dy, region, spans, maxima)``;
- ``copy_to_ghosts(array, ghost, twin)`` and ``wet_bounding_box(thickness,
  kinds, row_lo, row_hi, col_lo, col_hi)``.

:class:`~landlab_coulomb.backends.numba_cpu.NumbaCPU` is the reference set. A
second set (a GPU kernel set, say) implements the same operations on its own
arrays and is tested against it with the same scenes.
"""

from .numba_cpu import NumbaCPU

BACKENDS = {"numba-cpu": NumbaCPU}


def get_backend(backend):
    """A backend instance from a name in :data:`BACKENDS` or an instance.

    Examples
    --------
    >>> type(get_backend("numba-cpu")).__name__
    'NumbaCPU'
    >>> get_backend("gpu")
    Traceback (most recent call last):
    ...
    ValueError: backend: must be one of ('numba-cpu',) or a backend instance, not 'gpu'
    """
    if isinstance(backend, str):
        if backend not in BACKENDS:
            raise ValueError(
                f"backend: must be one of {tuple(BACKENDS)} or a backend "
                f"instance, not {backend!r}"
            )
        return BACKENDS[backend]()
    return backend
