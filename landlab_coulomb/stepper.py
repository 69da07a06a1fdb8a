"""SSP-RK2 time stepping: the CFL step, the redo, and the time accounting.

The stepper owns the solver's working arrays and advances a
:class:`~landlab_coulomb.state.FlowState` on a raster of node kinds through a
backend (:mod:`landlab_coulomb.backends`). It knows nothing of Landlab grids or
fields, so it can be driven, and tested, on plain arrays;
:class:`~landlab_coulomb.CoulombMixtureFlow` binds the grid's fields to it.

One sub-step (``docs/numerics.md``):

1. bed geometry, slopes and cell coefficients on the region; the step from the
   CFL condition and the explicit viscous limit;
2. stage 1 (``a0 = 0, a1 = 1``); if it broke CFL 1, redo it with a smaller step
   (``docs/decisions/cfl-redo.md``);
3. stage 2 (``a0 = a1 = 1/2``); with the Coulomb closure, the rest test of
   the cells it left moving (``docs/decisions/rest-by-static-admissibility.md``);
4. basal viscous drag over the whole step;
5. the new wet box.
"""

import math

import numpy as np

from .backends import get_backend
from .physics import lateral_viscosity
from .physics.pore_pressure import drain_at_rest
from .raster.neighbours import copy_planes_to_ghosts, looped_twins
from .raster.wet_region import (
    MARGIN,
    all_columns,
    face_regions,
    grown,
    is_empty,
    row_spans,
    union,
    update_region,
)
from .state import (
    CellCoefficients,
    FlowState,
    RunningMaxima,
    metric_free_geometry,
    new_stress_memory,
    no_sources,
    zeros_bed_geometry,
    zeros_faces,
    zeros_slopes,
    zeros_state,
)


class SSPRK2Stepper:
    """Second-order strong-stability-preserving Runge-Kutta steps of the flow.

    Parameters
    ----------
    kinds : ndarray of int8, shape (nrows, ncols)
        Node kinds (:mod:`landlab_coulomb.raster.neighbours`).
    parameters : Parameters
        The scheme's scalars (:mod:`landlab_coulomb.parameters`).
    materials : Materials
        The material's node arrays.
    cfl : float
        Courant number in (0, 1).
    internal_stress : bool
        Apply earth pressure and transverse shear (the Coulomb closure).
    backend : str or backend, optional
        The kernel set.
    """

    def __init__(
        self, kinds, parameters, materials, cfl, internal_stress, backend="numba-cpu",
        terrain_metric=True,
    ):  # fmt: skip
        shape = kinds.shape
        self.shape = shape
        self.kinds = kinds
        self.parameters = parameters
        self.materials = materials
        self.cfl = cfl
        self.internal_stress = internal_stress
        self.backend = get_backend(backend)
        self.ghost, self.twin = looped_twins(kinds)
        self.looped = self.ghost.size > 0
        self.sources = no_sources()
        self.source_box = (0, 0, 0, 0)

        # The bed's gradient is written into bed_gradient; with the terrain
        # metric that is the geometry every term reads.
        self.bed_gradient = zeros_bed_geometry(shape)
        self.geometry = (
            self.bed_gradient
            if terrain_metric
            else metric_free_geometry(self.bed_gradient)
        )
        self.coefficients = CellCoefficients(
            np.full(shape, parameters.gravity), np.zeros(shape), np.zeros(shape)
        )
        # Lambda and friction of each stage's output (internal stresses act
        # before basal resistance); g_0 is the stage input's.
        self.stage_coefficients = CellCoefficients(
            self.coefficients.normal_gravity, np.zeros(shape), np.zeros(shape)
        )
        self.factor = np.ones(shape)
        # Only what the chosen terms use (the velocity at the start of a step
        # for the basal drag, the last projection for the internal stresses).
        drag = parameters.drag_coefficient > 0.0
        self.start_velocity = (np.zeros(shape), np.zeros(shape)) if drag else None
        self.stress_memory = (
            (new_stress_memory(shape), new_stress_memory(shape))
            if internal_stress
            else None
        )
        # The last stage's friction capacity and trial speed in each cell (the
        # rest test of the internal stresses).
        self.friction_record = np.zeros((2, *shape)) if internal_stress else None
        # The undrained pore pressure (or ratio), and the drainage age and
        # deficit p_ref - p_bed when pore pressure drains (only then).
        self.scalars = np.zeros((3 if parameters.diffusivity > 0.0 else 1, *shape))
        self.set_scalar_count(0)
        self.bed = None
        self.thickness = self.x_velocity = self.y_velocity = None
        self.maxima = None

        self.time = 0.0
        self.outflow = 0.0
        self.is_at_rest = False
        self.pore_pressure_clips = 0
        self.redone_steps = 0
        self.substeps = 0
        self.unsettled_projections = 0
        self.box = (0, 0, 0, 0)
        # The columns of each row that a sub-step's cell kernels work on: those
        # within MARGIN cells of the flow, and within one more for the slopes,
        # the geometry and the faces (docs/decisions/wet-row-spans.md).
        self.all_columns = all_columns(shape)
        self.spans = self.all_columns.copy()
        self.grown_spans = self.all_columns.copy()
        # The same for the columns, for the internal-stress chains along them.
        self.all_rows = all_columns(shape[::-1])
        self.column_spans = self.all_rows.copy()

    # -- state ------------------------------------------------------------------

    def bind(self, bed, thickness, x_velocity, y_velocity, max_thickness, max_speed):
        """Work on these ``(nrows, ncols)`` arrays (in place)."""
        self.bed = bed
        self.thickness = thickness
        self.x_velocity = x_velocity
        self.y_velocity = y_velocity
        self.maxima = RunningMaxima(max_thickness, max_speed)

    def set_scalar_count(self, count):
        """Transport ``count`` scalars (0, 1 or 3) from now on."""
        shape = self.shape
        self.scalar_count = count
        self.stage_state = zeros_state(shape, count)
        self.slopes = zeros_slopes(shape, count)
        self.faces = (zeros_faces(shape, count), zeros_faces(shape, count))

    @property
    def state(self):
        """The :class:`~landlab_coulomb.state.FlowState` at the start of a step."""
        return FlowState(
            self.thickness, self.x_velocity, self.y_velocity,
            self.scalars[: self.scalar_count],
        )  # fmt: skip

    def copy_to_ghosts(self, *arrays):
        """Looped ghosts take their twins' values, in every plane of each array."""
        if self.looped:
            copy_planes_to_ghosts(arrays, self.ghost, self.twin, self.shape)

    def find_wet_box(self, region=None):
        """The wet bounding box, searched in ``region`` (all of the raster)."""
        region = (0, self.shape[0], 0, self.shape[1]) if region is None else region
        self.box = self.backend.wet_bounding_box(self.thickness, self.kinds, *region)
        self.find_spans()

    def find_spans(self):
        """The row spans of the next sub-step's region; every column of it
        where sources may wet any cell, and on a looped raster, whose flow
        continues across the seam."""
        region = self.region()
        if self.looped or self.sources.active or self.thickness is None:
            self.spans[:] = self.all_columns
            self.grown_spans[:] = self.all_columns
            self.column_spans[:] = self.all_rows
            return
        row_spans(self.thickness, self.kinds, region, MARGIN, self.spans)
        r0, r1, c0, c1 = region
        row_spans(
            self.thickness.T, self.kinds.T, (c0, c1, r0, r1), MARGIN,
            self.column_spans,
        )  # fmt: skip
        row_spans(
            self.thickness, self.kinds, grown(region, self.shape), MARGIN + 1,
            self.grown_spans,
        )  # fmt: skip

    def set_sources(self, sources):
        """Add ``sources`` (a :class:`~landlab_coulomb.state.Sources`) in every
        stage from now on; the cells where any of its rates is not zero are
        updated in every sub-step, wet or not."""
        self.sources = sources
        self.source_box = (0, 0, 0, 0)
        if sources.active:
            rates = (
                sources.thickness, sources.x_momentum, sources.y_momentum,
                *sources.scalars,
            )  # fmt: skip
            rows, cols = np.nonzero(np.any([rate != 0.0 for rate in rates], axis=0))
            if rows.size:
                self.source_box = (
                    int(rows.min()), int(rows.max()) + 1,
                    int(cols.min()), int(cols.max()) + 1,
                )  # fmt: skip
        self.find_spans()

    def region(self):
        """Cells updated in the next sub-step: around the wet box and the
        sources."""
        box = union(self.box, self.source_box)
        return update_region(box, self.shape, self.looped)

    # -- the scheme ---------------------------------------------------------------

    def update_geometry(self, region, spans):
        p = self.parameters
        self.backend.bed_geometry(
            self.bed, self.kinds, p.dx, p.dy, region, spans, self.bed_gradient
        )

    def prepare(self, state, region, spans):
        """Slopes and cell coefficients on the region grown by one (within the
        row ``spans`` of that grown region); returns the largest CFL rate of
        ``state``."""
        rate = self.backend.prepare_stage(
            state, self.bed, self.kinds, self.geometry, self.materials,
            self.parameters, grown(region, self.shape), spans, self.slopes,
            self.coefficients,
        )  # fmt: skip
        self.copy_to_ghosts(*self.slopes, *self.coefficients)
        return rate

    def stable_step(self, rate):
        """The CFL step for ``rate``, and the explicit lateral-viscosity limit."""
        dt = self.cfl / rate if rate > 0.0 else math.inf
        p = self.parameters
        if p.viscosity > 0.0:
            dt = min(dt, lateral_viscosity.stable_step(p.viscosity, p.dx, p.dy))
        return dt

    def calc_time_step(self):
        """Largest stable step (s) for the current state; ``inf`` if dry."""
        region = self.region()
        if is_empty(region):
            return math.inf
        self.update_geometry(grown(region, self.shape), self.grown_spans)
        return self.stable_step(self.prepare(self.state, region, self.grown_spans))

    def stage(self, a0, a1, dt, state_in, state_out, region, last):
        """One stage; :meth:`prepare` must have run on ``state_in``. Returns
        ``(rate, moved, clipped, outflow)``."""
        backend = self.backend
        p = self.parameters
        for direction, spacing, faces_region in zip(
            (0, 1), (p.dx, p.dy), face_regions(region), strict=True
        ):
            backend.face_fluxes(
                direction, state_in, self.bed, self.kinds, self.slopes,
                self.coefficients, p, spacing, faces_region, self.spans,
                self.faces[direction],
            )  # fmt: skip
        backend.draining_factors(
            state_in.thickness, self.kinds, self.faces[0].mass, self.faces[1].mass,
            dt, p.dx, p.dy, region, self.spans, self.grown_spans, self.factor,
        )  # fmt: skip
        self.copy_to_ghosts(self.factor)
        moved, clipped, outflow = backend.explicit_update(
            a0, a1, dt, last, self.state, state_in, state_out, self.kinds,
            self.factor, self.faces[0], self.faces[1], self.slopes,
            self.coefficients, self.stage_coefficients, self.materials,
            self.geometry, p, self.sources, region, self.spans,
        )  # fmt: skip
        if self.internal_stress:
            self.unsettled_projections += backend.internal_stresses(
                a1 * dt, state_in, state_out, self.stage_coefficients, self.kinds,
                self.materials, self.geometry, self.stress_memory, p, region,
                (self.spans, self.column_spans),
            )  # fmt: skip
        rate, moving = backend.basal_update(
            a1 * dt, state_in, state_out, self.kinds, self.geometry,
            self.stage_coefficients, self.materials, p, region, self.spans,
            self.friction_record if last and self.internal_stress else None,
        )  # fmt: skip
        self.copy_to_ghosts(*state_out)
        return rate, moved + moving, clipped, outflow

    def substep(self, dt_max):
        """One SSP-RK2 step of at most ``dt_max``; returns ``(dt, moved)``."""
        region = self.region()
        if is_empty(region):
            return dt_max, 0
        ring = grown(region, self.shape)
        self.update_geometry(ring, self.grown_spans)
        state0 = self.state
        dt = min(
            dt_max, self.stable_step(self.prepare(state0, region, self.grown_spans))
        )

        # Stage 1 writes U1 on the region; the ring around it is dry and at rest.
        ra, rb, ca, cb = ring
        state1 = self.stage_state
        drag = self.parameters.drag_coefficient > 0.0
        if drag:
            for start, now in zip(
                self.start_velocity, (self.x_velocity, self.y_velocity), strict=True
            ):
                start[ra:rb, ca:cb] = now[ra:rb, ca:cb]
        for target, source in zip(state1, state0, strict=True):
            target[..., ra:rb, ca:cb] = source[..., ra:rb, ca:cb]
        while True:
            rate1, _, clipped1, out1 = self.stage(
                0.0, 1.0, dt, state0, state1, region, last=False
            )
            if rate1 * dt <= 1.0:
                break
            self.redone_steps += 1
            dt = min(dt, self.cfl / rate1)
        self.prepare(state1, region, self.grown_spans)
        _, moved, clipped2, out2 = self.stage(
            0.5, 0.5, dt, state1, state0, region, last=True
        )
        if moved and self.internal_stress and self.creep_is_held(dt, region):
            moved = 0
        if drag:
            self.backend.basal_drag(
                state0, *self.start_velocity, self.geometry, self.kinds,
                self.parameters, dt, region, self.spans,
            )  # fmt: skip
            self.copy_to_ghosts(self.x_velocity, self.y_velocity)
        self.record_maxima(region, self.spans)
        self.substeps += 1
        self.outflow += 0.5 * dt * (out1 + out2)
        self.pore_pressure_clips += int(clipped1 + clipped2)
        self.find_wet_box(region)
        return dt, moved

    def creep_is_held(self, dt, region):
        """Whether the cells left moving by the last stage (of ``dt / 2``)
        could all be stopped by their held neighbours; if so, they are
        stopped (``docs/decisions/rest-by-static-admissibility.md``)."""
        state = self.state
        if not self.backend.creep_is_held(
            state, self.kinds, self.stage_coefficients, self.materials,
            self.geometry, self.stress_memory, self.friction_record, 0.5 * dt,
            self.parameters, region,
        ):  # fmt: skip
            return False
        r0, r1, c0, c1 = region
        for velocity in (state.x_velocity, state.y_velocity):
            velocity[r0:r1, c0:c1] = 0.0
        self.copy_to_ghosts(state.x_velocity, state.y_velocity)
        return True

    def record_maxima(self, region, spans):
        """Raise the running maxima with the state at the end of a step."""
        p = self.parameters
        self.backend.record_maxima(
            self.state, self.bed, self.kinds, p.dx, p.dy, region, spans, self.maxima
        )

    def drain_at_rest(self, region, duration):
        """Drain a deposit at rest for ``duration`` seconds in one step."""
        if self.scalar_count == 3 and not is_empty(region):
            self.update_geometry(grown(region, self.shape), self.all_columns)
            p = self.parameters
            drain_at_rest(
                self.state, self.kinds, self.geometry.cos_theta, p.diffusivity,
                duration, region, p.first_term,
            )  # fmt: skip
            self.copy_to_ghosts(self.scalars)

    def advance(self, duration, stop_at_rest):
        """Sub-step through ``duration`` seconds (or to rest); returns
        ``(elapsed, touched)``, ``touched`` the union of the regions updated."""
        touched = self.region()
        elapsed = 0.0
        if self.is_at_rest:
            # A deposit at rest stays at rest (its pore pressure only falls), so
            # the whole duration is one step of drainage (docs/decisions/rest.md).
            if stop_at_rest:
                return 0.0, touched
            self.drain_at_rest(touched, duration)
            self.time += duration
            return duration, touched
        while elapsed < duration:
            touched = union(touched, self.region())
            remaining = duration - elapsed
            dt, moved = self.substep(remaining)
            if remaining - dt <= 1e-12 * duration:
                dt = remaining
            elapsed += dt
            self.time += dt
            self.is_at_rest = moved == 0
            if self.is_at_rest:
                if not stop_at_rest:
                    # The rest of the call costs nothing either.
                    self.drain_at_rest(touched, duration - elapsed)
                    self.time += duration - elapsed
                    elapsed = duration
                break
        return elapsed, touched
