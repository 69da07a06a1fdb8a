"""The numba CPU kernel set: parallel over grid rows (``prange``), cached."""

import numpy as np

from ..fv.fluxes import face_fluxes
from ..fv.positivity import draining_factors
from ..fv.stage import basal_update, explicit_update, prepare_stage
from ..physics.basal_drag import basal_drag_step
from ..physics.internal_stress import internal_stress_pass
from ..physics.kinematics import record_maxima
from ..physics.rest import creep_is_held
from ..physics.transverse_shear import frame_extension_field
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
    creep_is_held = staticmethod(creep_is_held)
    record_maxima = staticmethod(record_maxima)
    copy_to_ghosts = staticmethod(copy_to_ghosts)
    wet_bounding_box = staticmethod(wet_bounding_box)

    def earth_pressure_pass(
        self, direction, state_in, state_out, coefficients, kinds, materials,
        geometry, memory, parameters, dt, region, spans, cross,
    ):  # fmt: skip
        """Earth pressure (24)/(25) on the velocity component normal to the
        faces of ``direction``, on the chains within the line ``spans`` (rows
        if ``direction`` is 0, columns if 1), its bed-metric part on the other
        component added to ``cross`` (one array per component); returns the
        unsettled chains.

        The normal pass does not read the frame extension, but it is handed
        the shear's array so that both passes share one compiled kernel (None
        would compile a second one, half a minute of a cold start).
        """
        return _pass(
            direction, False, state_out, coefficients, kinds, materials, geometry,
            memory, parameters, dt, region, spans, cross,
            self._scratch(state_out)[1],
        )  # fmt: skip

    def transverse_shear_pass(
        self, direction, state_out, coefficients, kinds, materials, geometry,
        memory, parameters, dt, region, spans, cross, extension,
    ):  # fmt: skip
        """Transverse shear (30) on the velocity component tangential to the
        faces of ``direction`` (the spans and the metric part as in
        :meth:`earth_pressure_pass`), not resisting the grid shear rates
        ``extension`` that the fall-line frame's normal strain makes
        (:func:`~landlab_coulomb.physics.transverse_shear.frame_extension_field`);
        returns the unsettled chains."""
        return _pass(
            direction, True, state_out, coefficients, kinds, materials, geometry,
            memory, parameters, dt, region, spans, cross, extension,
        )  # fmt: skip

    def _scratch(self, state):
        """``(cross, extension)``: the cross-component increments and the
        frame extension, kept between calls for the raster of ``state``."""
        shape = state.x_velocity.shape
        if getattr(self, "_cross", None) is None or self._cross.shape[1:] != shape:
            self._cross = np.zeros((2, *shape))
            self._extension = np.zeros(shape)
        return self._cross, self._extension

    def internal_stresses(
        self, dt, state_in, state_out, coefficients, kinds, materials, geometry,
        memories, parameters, region, line_spans,
    ):  # fmt: skip
        """Earth pressure along rows and columns, then transverse shear, on the
        trial velocity of ``state_out``, on the chains within ``line_spans``
        (the spans of the rows and of the columns); returns the unsettled
        chains.

        What the bed metric moves across components is added after both
        directions, so that neither direction sees the other's first and a
        transposed scene gets the transposed result
        (``docs/decisions/earth-pressure-metric.md``). For the same reason both
        shear directions take the fall-line frame's extension from the
        velocities after earth pressure (``docs/theory.md``).
        """
        cross, extension = self._scratch(state_out)
        unsettled = 0
        for direction in (0, 1):
            unsettled += self.earth_pressure_pass(
                direction, state_in, state_out, coefficients, kinds, materials,
                geometry, memories[direction], parameters, dt, region,
                line_spans[direction], cross,
            )  # fmt: skip
        _add_cross(state_out, cross, region)
        frame_extension_field(
            kinds, state_out.thickness, state_out.x_velocity, state_out.y_velocity,
            geometry.slope_x, geometry.slope_y, parameters.dry_thickness,
            parameters.dx, parameters.dy, region, line_spans[0], extension,
        )  # fmt: skip
        for direction in (0, 1):
            unsettled += self.transverse_shear_pass(
                direction, state_out, coefficients, kinds, materials, geometry,
                memories[direction], parameters, dt, region, line_spans[direction],
                cross, extension,
            )  # fmt: skip
        _add_cross(state_out, cross, region)
        return unsettled


def _add_cross(state, cross, region):
    """Add the cross-component increments of the region to the velocities and
    clear them."""
    r0, r1, c0, c1 = region
    window = (slice(r0, r1), slice(c0, c1))
    for component, velocity in enumerate((state.x_velocity, state.y_velocity)):
        velocity[window] += cross[component][window]
        cross[component][window] = 0.0


def _pass(
    direction, shear, state, coefficients, kinds, materials, geometry, memory,
    parameters, dt, region, spans, cross, extension,
):  # fmt: skip
    """:func:`internal_stress_pass` on the normal velocity component of the
    faces of ``direction``, or on the tangential one if ``shear``."""
    velocities = (state.x_velocity, state.y_velocity)
    acted = 1 - direction if shear else direction
    return internal_stress_pass(
        direction, shear, state.thickness, coefficients, kinds, materials,
        geometry, velocities[acted], cross[1 - acted], memory, dt,
        parameters.dry_thickness,
        (parameters.dx, parameters.dy)[direction], region, spans,
        parameters.rough_walls, extension,
    )  # fmt: skip
