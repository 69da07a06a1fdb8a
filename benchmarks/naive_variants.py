"""The naive treatments of the stability map: study-only kernel sets.

Each class is the package's numba CPU kernel set with one operation replaced
by the textbook (naive) treatment that the package avoids, for
``benchmarks/stability_map.py`` and its test. None of them is in the package.
Pass one as ``CoulombMixtureFlow(grid, backend=...)``:

- :class:`ExplicitFriction`: basal Coulomb friction as an explicit force
  ``-dt a sgn(u*)``, not the projection ``max(0, |u*| - dt a)``
  (``docs/decisions/coulomb-friction-projection.md``);
- :class:`NoStaticFaceRule`: no static-interface rule, so that faces between
  cells at rest carry the full HLL flux (``docs/decisions/static-face-rule.md``,
  ``pile-below-repose.md``);
- :class:`DeleteThinMass`: D-Claw-like deletion of cells thinner than a dry
  tolerance after every sub-step (``docs/decisions/keep-thin-cell-mass.md``);
- :class:`NoRedo`: no redo of a step whose first stage breaks CFL 1
  (``docs/decisions/cfl-redo.md``); :class:`StageCFL` (the package's own
  behaviour) only records the CFL number each first stage reached;
- :class:`ExplicitDrag`: basal viscous drag by forward Euler,
  ``u <- u_step - dt b u_old``, not exponential integration
  (``docs/decisions/exponential-basal-drag.md``).

The explicit switch of earth pressure is ``explicit_switch.py``.
"""

import numpy as np

from landlab_coulomb.backends.numba_cpu import NumbaCPU
from landlab_coulomb.fv.fluxes import face_fluxes
from landlab_coulomb.fv.stage import basal_update, explicit_update
from landlab_coulomb.physics.kinematics import record_maxima
from landlab_coulomb.raster.neighbours import CORE


def _window(region):
    r0, r1, c0, c1 = region
    return slice(r0, r1), slice(c0, c1)


class ExplicitFriction(NumbaCPU):
    """Basal Coulomb friction applied as an explicit force.

    The package's :func:`~landlab_coulomb.fv.stage.basal_update` computes the
    friction impulse ``dt a`` of each cell (its ``record``); this kernel set
    then replaces the projected velocity by ``u* (1 - dt a / |u*|)``, which
    reverses the velocity when the impulse exceeds the speed, and leaves a
    cell with ``u* = 0`` to gravity alone (``sgn(0) = 0``).
    """

    def basal_update(
        self, dt_project, state_in, state_out, kinds, geometry,
        stage_coefficients, materials, parameters, region, spans, record=None,
    ):  # fmt: skip
        window = _window(region)
        u = state_out.x_velocity
        v = state_out.y_velocity
        u_trial, v_trial = u[window].copy(), v[window].copy()
        own = np.zeros((2, *u.shape))
        rate, _ = basal_update(
            dt_project, state_in, state_out, kinds, geometry, stage_coefficients,
            materials, parameters, region, spans, own,
        )  # fmt: skip
        impulse, speed = own[0][window], own[1][window]
        # Wet core cells have an impulse; elsewhere keep the package's zero.
        acted = impulse > 0.0
        factor = np.where(speed > 0.0, 1.0 - impulse / np.where(speed > 0, speed, 1), 1)
        u[window] = np.where(acted, u_trial * factor, u[window])
        v[window] = np.where(acted, v_trial * factor, v[window])
        if record is not None:
            record[(slice(None), *window)] = own[(slice(None), *window)]
        moving = int(np.count_nonzero((u[window] != 0.0) | (v[window] != 0.0)))
        # The rate is that of the projected state, a little below the true one.
        return rate, moving


class NoStaticFaceRule(NumbaCPU):
    """Face fluxes without the static-interface rule.

    The package's flux kernel applies the rule to faces between cells whose
    velocity is exactly zero. This kernel set hands it a copy of the state in
    which every zero x velocity is 1e-300 m/s, far below anything the HLL flux
    resolves, so that no cell counts as at rest and every face carries the
    plain HLL flux of the hydrostatic reconstruction.
    """

    def face_fluxes(
        self, direction, state, bed, kinds, slopes, coefficients, parameters,
        spacing, region, spans, faces,
    ):  # fmt: skip
        nudged = np.where(state.x_velocity == 0.0, 1e-300, state.x_velocity)
        face_fluxes(
            direction, state._replace(x_velocity=nudged), bed, kinds, slopes,
            coefficients, parameters, spacing, region, spans, faces,
        )  # fmt: skip


class DeleteThinMass(NumbaCPU):
    """Delete the mass (and velocity) of core cells thinner than ``tolerance``
    at the end of every sub-step, as D-Claw does below its dry tolerance.

    Parameters
    ----------
    tolerance : float
        Dry tolerance (m); D-Claw's shipped examples use 1e-3.
    """

    def __init__(self, tolerance=1e-3):
        self.tolerance = tolerance
        self.deleted_volume_per_area = 0.0

    def record_maxima(self, state, bed, kinds, dx, dy, region, spans, maxima):
        window = _window(region)
        h = state.thickness[window]
        thin = (kinds[window] == CORE) & (h > 0.0) & (h < self.tolerance)
        self.deleted_volume_per_area += float(h[thin].sum())
        h[thin] = 0.0
        for array in (state.x_velocity, state.y_velocity, *state.scalars):
            array[window][thin] = 0.0
        record_maxima(state, bed, kinds, dx, dy, region, spans, maxima)


class StageCFL(NumbaCPU):
    """The package's kernels, recording the CFL number ``rate(U1) dt`` of every
    first stage, the number the redo tests: the largest of all (``largest``)
    and of those the stepper kept (``largest_accepted``)."""

    #: Whether the stepper sees the first stage's rate (and so redoes).
    redo = True

    def __init__(self):
        self.largest = 0.0
        self.largest_accepted = 0.0
        self.first_stages = 0
        self._first_stage = False

    def explicit_update(self, a0, a1, dt, last, *args):
        # The stepper calls explicit_update, then basal_update, in each stage;
        # ``last`` tells the second stage from the first.
        self._first_stage = not last
        return explicit_update(a0, a1, dt, last, *args)

    def basal_update(
        self, dt_project, state_in, state_out, kinds, geometry,
        stage_coefficients, materials, parameters, region, spans, record=None,
    ):  # fmt: skip
        rate, moving = basal_update(
            dt_project, state_in, state_out, kinds, geometry, stage_coefficients,
            materials, parameters, region, spans, record,
        )  # fmt: skip
        if self._first_stage:
            self.first_stages += 1
            number = rate * dt_project
            self.largest = max(self.largest, number)
            # The stepper keeps a first stage at or below CFL 1, or any when it
            # never sees the rate.
            if number <= 1.0 or not self.redo:
                self.largest_accepted = max(self.largest_accepted, number)
            if not self.redo:
                rate = 0.0
        return rate, moving


class NoRedo(StageCFL):
    """The stepper never sees a first stage above CFL 1, so it never redoes;
    ``largest`` records how far above 1 the steps went."""

    redo = False


class Diverged(RuntimeError):
    """A naive run whose speed left its physical bound."""


class ExplicitDrag(NumbaCPU):
    """Basal viscous drag by forward Euler over the step:
    ``u <- u_step - dt b u_old``, ``b = 3 v_f mu / (rho h^2)``, ``h = cos(theta)
    H``; unstable once ``b dt > 2``.

    Parameters
    ----------
    speed_limit : float, optional
        Raise :class:`Diverged` once a speed exceeds it (m/s): the growing
        speed shrinks the CFL step without bound, so the run would not end.
    """

    def __init__(self, speed_limit=np.inf):
        self.speed_limit = speed_limit

    def basal_drag(
        self, state, start_x_velocity, start_y_velocity, geometry, kinds,
        parameters, dt, region, spans,
    ):  # fmt: skip
        window = _window(region)
        h = state.thickness[window] * geometry.cos_theta[window]
        wet = (kinds[window] == CORE) & (
            state.thickness[window] > parameters.dry_thickness
        )
        b = np.where(wet, parameters.drag_coefficient / np.where(wet, h * h, 1.0), 0.0)
        state.x_velocity[window] -= dt * b * start_x_velocity[window]
        state.y_velocity[window] -= dt * b * start_y_velocity[window]
        speed = np.hypot(state.x_velocity[window], state.y_velocity[window])
        if not np.all(speed <= self.speed_limit):
            raise Diverged(f"speed {speed.max():.3g} m/s above {self.speed_limit:.3g}")
