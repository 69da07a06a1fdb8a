"""The time step with ``k = k_pass`` in its wave speed: a study-only kernel set.

Before the change recorded in
``docs/decisions/wave-speed-of-the-explicit-stress.md`` the time step used the
wave speed ``sqrt(k_eff g_0 H)`` with ``k = k_pass``; the package now uses
``k = max(1, k_act)``, the coefficient of the explicit lateral stress.
:class:`KPassWaveSpeed` is the package's numba CPU kernel set with the old
rule, for ``benchmarks/cfl_wave_speed.py`` and its test, and for the explicit
sign switch (``explicit_switch.py``), which applies the whole bound, up to
``k_pass``, explicitly.

Use: ``CoulombMixtureFlow(grid, backend=KPassWaveSpeed())``.
"""

from landlab_coulomb.backends.numba_cpu import NumbaCPU
from landlab_coulomb.fv.stage import basal_update, prepare_stage


class KPassWaveSpeed(NumbaCPU):
    """The package's kernels with the time-step rule ``k = k_pass``.

    Both kernels read ``k_act`` only for the wave speed (as ``max(1, k_act)``),
    so handing them ``k_pass`` in its place gives ``sqrt(k_pass g_0 H)``
    (``k_pass >= 1``); the projection still gets the true materials.
    """

    def prepare_stage(
        self, state, bed, kinds, geometry, materials, parameters, region, spans,
        slopes, coefficients,
    ):  # fmt: skip
        materials = materials._replace(k_active=materials.k_passive)
        return prepare_stage(
            state, bed, kinds, geometry, materials, parameters, region, spans,
            slopes, coefficients,
        )  # fmt: skip

    def basal_update(
        self, dt_project, state_in, state_out, kinds, geometry,
        stage_coefficients, materials, parameters, region, spans, record=None,
    ):  # fmt: skip
        materials = materials._replace(k_active=materials.k_passive)
        return basal_update(
            dt_project, state_in, state_out, kinds, geometry, stage_coefficients,
            materials, parameters, region, spans, record,
        )  # fmt: skip
