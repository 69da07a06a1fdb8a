"""The explicit sign switch of earth pressure: a study-only kernel set.

The naive treatment of (24) picks ``k_act`` or ``k_pass`` on each face by the
sign of the strain rate at the start of the stage. It chatters at grid scale,
and a collapsing column thins with refinement instead of converging
(``docs/earth_pressure_stability.md``). It is kept here, outside the package,
for that study: :class:`ExplicitSwitch` is the package's numba CPU kernel set
with the earth-pressure pass replaced; the bounds, the explicit part and the
force bookkeeping are the package's own
(:mod:`landlab_coulomb.physics.internal_stress`). Since every bound is then
explicit, up to ``k_pass``, its time step keeps the wave speed
``sqrt(k_eff g_0 H)`` with ``k = k_pass`` (``k_pass_wave_speed.py``).

Use: ``CoulombMixtureFlow(grid, backend=ExplicitSwitch())``.
"""

import numpy as np
from k_pass_wave_speed import KPassWaveSpeed
from numba import njit, prange

from landlab_coulomb.physics.internal_stress import (
    FORCE,
    LOWER,
    SCRATCH_ROWS,
    SPARE,
    UPPER,
    apply_chain_forces,
    assemble_chain,
    chain_lines,
    chain_strain,
    next_chain,
)


@njit(cache=True, parallel=True, error_model="numpy")
def explicit_switch_pass(
    direction, thickness, coefficients, kinds, materials, geometry, velocity,
    other, start_velocity, memory, dt, dry_thickness, spacing, region,
):  # fmt: skip
    """Earth pressure along the chains of one direction, each face at the bound
    that the sign of its strain in ``start_velocity`` selects (0 if none)."""
    first_line, last_line, first, last = chain_lines(direction, region)
    for line in prange(first_line, last_line):
        scratch = np.empty((SCRATCH_ROWS, last - first + 2))
        position = first
        while position < last:
            start, position = next_chain(
                kinds, thickness, dry_thickness, direction, line, position, last
            )
            if start == position:
                continue
            assemble_chain(
                direction, False, line, start, position, thickness, coefficients,
                kinds, materials, geometry, velocity, other, memory, dt, spacing,
                scratch, False,
            )  # fmt: skip
            n = position - start
            initial = scratch[SPARE, : n + 1]
            chain_strain(direction, line, start, n, start_velocity, initial)
            for f in range(n + 1):
                if initial[f] > 0.0:
                    scratch[FORCE, f] = scratch[LOWER, f]
                elif initial[f] < 0.0:
                    scratch[FORCE, f] = scratch[UPPER, f]
                else:
                    scratch[FORCE, f] = 0.0
            apply_chain_forces(
                direction, False, line, start, position, velocity, other, memory,
                scratch,
            )  # fmt: skip


class ExplicitSwitch(KPassWaveSpeed):
    """The numba CPU kernel set with the explicit sign switch for (24), and the
    time step with ``k = k_pass``."""

    def earth_pressure_pass(
        self, direction, state_in, state_out, coefficients, kinds, materials,
        geometry, memory, parameters, dt, region, spans, cross,
    ):  # fmt: skip
        # Every position of each line is searched: this study does not need
        # the spans.
        velocity = (state_out.x_velocity, state_out.y_velocity)[direction]
        start = (state_in.x_velocity, state_in.y_velocity)[direction]
        explicit_switch_pass(
            direction, state_out.thickness, coefficients, kinds, materials,
            geometry, velocity, cross[1 - direction], start, memory, dt,
            parameters.dry_thickness, (parameters.dx, parameters.dy)[direction],
            region,
        )  # fmt: skip
        return 0
