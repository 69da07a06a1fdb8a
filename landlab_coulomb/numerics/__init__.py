"""Numba kernels of the finite-volume solver, kept apart from the component.

The component in :mod:`landlab_coulomb.coulomb_mixture_flow` owns the state and
calls these kernels; each kernel is small, works on ``(nrows, ncols)`` arrays over
a rectangular region, and has its own tests in ``tests/numerics``. The scheme is
described in ``docs/numerics.md``.
"""

CORE = 0
OPEN = 1
CLOSED = 2
GHOST = 3
