"""The numba CPU kernel set: parallel over grid rows (``prange``), cached."""

from ..fv.fluxes import face_fluxes
from ..fv.positivity import draining_factors
from ..fv.stage import basal_update, explicit_update, prepare_stage
from ..physics.basal_drag import basal_drag_step
from ..physics.internal_stress import internal_stress_pass
from ..physics.kinematics import record_maxima
from ..raster.bed_geometry import bed_geometry
from ..raster.neighbours import copy_to_ghosts
from ..raster.wet_region import wet_bounding_box


class NumbaCPU:
    """The reference kernel set (see :mod:`landlab_coulomb.backends`)."""

    bed_geometry = staticmethod(bed_geometry)
    prepare_stage = staticmethod(prepare_stage)
    face_fluxes = staticmethod(face_fluxes)
    draining_factors = staticmethod(draining_factors)
    explicit_update = staticmethod(explicit_update)
    basal_update = staticmethod(basal_update)
    basal_drag = staticmethod(basal_drag_step)
    record_maxima = staticmethod(record_maxima)
    copy_to_ghosts = staticmethod(copy_to_ghosts)
    wet_bounding_box = staticmethod(wet_bounding_box)

    def earth_pressure_pass(
        self, direction, state_in, state_out, coefficients, kinds, materials,
        geometry, memory, parameters, dt, region,
    ):  # fmt: skip
        """Earth pressure (24)/(25) on the velocity component normal to the
        faces of ``direction``; returns the unsettled chains."""
        return _pass(
            direction, False, state_out, coefficients, kinds, materials, geometry,
            memory, parameters, dt, region,
        )  # fmt: skip

    def transverse_shear_pass(
        self, direction, state_out, coefficients, kinds, materials, geometry,
        memory, parameters, dt, region,
    ):  # fmt: skip
        """Transverse shear (30) on the velocity component tangential to the
        faces of ``direction``; returns the unsettled chains."""
        return _pass(
            direction, True, state_out, coefficients, kinds, materials, geometry,
            memory, parameters, dt, region,
        )  # fmt: skip

    def internal_stresses(
        self, dt, state_in, state_out, coefficients, kinds, materials, geometry,
        memories, parameters, region,
    ):  # fmt: skip
        """Earth pressure along rows and columns, then transverse shear, on the
        trial velocity of ``state_out``; returns the unsettled chains."""
        unsettled = 0
        for direction in (0, 1):
            unsettled += self.earth_pressure_pass(
                direction, state_in, state_out, coefficients, kinds, materials,
                geometry, memories[direction], parameters, dt, region,
            )  # fmt: skip
        for direction in (0, 1):
            unsettled += self.transverse_shear_pass(
                direction, state_out, coefficients, kinds, materials, geometry,
                memories[direction], parameters, dt, region,
            )  # fmt: skip
        return unsettled


def _pass(
    direction, shear, state, coefficients, kinds, materials, geometry, memory,
    parameters, dt, region,
):  # fmt: skip
    """:func:`internal_stress_pass` on the normal velocity component of the
    faces of ``direction``, or on the tangential one if ``shear``."""
    velocities = (state.x_velocity, state.y_velocity)
    velocity = velocities[1 - direction if shear else direction]
    return internal_stress_pass(
        direction, shear, state.thickness, coefficients, kinds, materials,
        geometry, velocity, memory, dt, parameters.dry_thickness,
        (parameters.dx, parameters.dy)[direction], region, parameters.rough_walls,
    )  # fmt: skip
