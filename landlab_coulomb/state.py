"""Named containers of the solver's arrays.

Kernels take these named tuples instead of long argument lists; numba compiles
them as tuples of arrays, so a field is read by name at no cost. Every array is
``(nrows, ncols)`` (node ``[row, col] = [y, x]``), with a leading axis where
noted. ``docs/numerics.md`` maps each container to the terms of (39) that use it.
"""

from collections import namedtuple

import numpy as np

#: The conserved state of one Runge-Kutta stage: vertical thickness ``H`` (m),
#: the horizontal components of the bed-tangent velocity (m/s), and the
#: transported scalars ``(n, nrows, ncols)``: the undrained pore pressure (Pa, or
#: the ratio ``lambda``) and, when pore pressure drains, the drainage age and the
#: deficit ``p_ref - p_bed`` (docs/decisions/drainage-age-mixing.md).
FlowState = namedtuple("FlowState", "thickness x_velocity y_velocity scalars")

#: Bed gradient (``b_x``, ``b_y``), Hessian (``b_xx``, ``b_yy``, ``b_xy``) and
#: ``cos(theta)`` at nodes: the terrain metric every term reads; and the bed
#: gradient that drives mass arriving in a dry cell (``gravity_slope_x``,
#: ``gravity_slope_y``), the same arrays as ``slope_x``, ``slope_y`` unless the
#: metric is switched off (:func:`metric_free_geometry`).
BedGeometry = namedtuple(
    "BedGeometry",
    "slope_x slope_y curvature_xx curvature_yy curvature_xy cos_theta "
    "gravity_slope_x gravity_slope_y",
    defaults=(None, None),
)

#: Limited differences per cell for the MUSCL reconstruction, ``(2, nrows,
#: ncols)`` (axis 0: x then y); ``scalars`` is ``(2, n, nrows, ncols)``.
Slopes = namedtuple("Slopes", "thickness free_surface x_velocity y_velocity scalars")

#: Per-cell coefficients of a stage: the static normal gravity ``g_0`` (m/s2),
#: the pore-pressure ratio ``lambda`` and the effective friction coefficient
#: ``(1 - lambda) tan(phi_bed)``.
CellCoefficients = namedtuple(
    "CellCoefficients", "normal_gravity pore_pressure_ratio friction_coefficient"
)

#: Fluxes through the faces of one direction, stored at the face's low cell: the
#: mass flux ``H u_n`` (m2/s), the normal-momentum flux seen by the low and by the
#: high cell (they differ by the hydrostatic-reconstruction corrections), the
#: tangential-momentum flux, and the scalar fluxes ``(n, nrows, ncols)``.
FaceFluxes = namedtuple(
    "FaceFluxes", "mass momentum_low momentum_high tangential scalars"
)

#: The last internal-stress projection of one direction: per face, the normal
#: (earth-pressure) and shear forces and their active sets (-1, 0, 1; 2: none
#: yet), which start the next projection.
StressMemory = namedtuple(
    "StressMemory", "normal_force shear_force normal_active shear_active"
)

#: Running hazard maxima: vertical thickness (m) and along-bed speed (m/s).
RunningMaxima = namedtuple("RunningMaxima", "thickness speed")

#: Mass sources of a stage, per unit horizontal area and time: thickness (m/s),
#: momentum (m2/s2) and scalar content (scalar units x m/s, one plane per
#: transported scalar); ``active`` False
#: skips them (the default: no source).
Sources = namedtuple("Sources", "active thickness x_momentum y_momentum scalars")


def zeros_state(shape, scalar_count):
    """A :class:`FlowState` of zeros with ``scalar_count`` transported scalars."""
    return FlowState(
        np.zeros(shape), np.zeros(shape), np.zeros(shape),
        np.zeros((scalar_count, *shape)),
    )  # fmt: skip


def zeros_bed_geometry(shape):
    """A flat :class:`BedGeometry` (``cos(theta) = 1``)."""
    slope_x, slope_y = np.zeros(shape), np.zeros(shape)
    return BedGeometry(
        slope_x, slope_y, *(np.zeros(shape) for _ in range(3)), np.ones(shape),
        slope_x, slope_y,
    )  # fmt: skip


def metric_free_geometry(gradient):
    """The :class:`BedGeometry` of the classical shallow-water equations on the
    bed of ``gradient`` (a :class:`BedGeometry` that the bed's gradient is
    written into): every term reads a flat bed (no metric, ``cos(theta) = 1``,
    no curvature), and only the gravity of arriving mass reads the bed's slope
    (``docs/decisions/classical-equations.md``)."""
    shape = gradient.slope_x.shape
    return BedGeometry(
        *(np.zeros(shape) for _ in range(5)), np.ones(shape),
        gradient.slope_x, gradient.slope_y,
    )  # fmt: skip


def zeros_slopes(shape, scalar_count):
    return Slopes(
        *(np.zeros((2, *shape)) for _ in range(4)),
        np.zeros((2, scalar_count, *shape)),
    )


def zeros_faces(shape, scalar_count):
    return FaceFluxes(
        *(np.zeros(shape) for _ in range(4)), np.zeros((scalar_count, *shape))
    )


def new_stress_memory(shape):
    """No forces yet, and no active set (2). The active sets hold -1, 0, 1 or
    2, so one byte each keeps them exactly."""
    return StressMemory(
        np.zeros(shape),
        np.zeros(shape),
        np.full(shape, 2, dtype=np.int8),
        np.full(shape, 2, dtype=np.int8),
    )


def no_sources():
    """The empty source hook."""
    empty = np.zeros((0, 0))
    return Sources(False, empty, empty, empty, np.zeros((0, 0, 0)))
