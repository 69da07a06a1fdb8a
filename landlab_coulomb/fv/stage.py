"""One Runge-Kutta stage of the finite-volume scheme, term by term.

A stage forms ``U_out = a0 U_base + a1 (U_in - dt L(U_in))`` (SSP-RK2:
``(a0, a1) = (0, 1)`` then ``(1/2, 1/2)``) in three kernels, which
:class:`landlab_coulomb.stepper.SSPRK2Stepper` calls with the face fluxes, the
positivity limiter and the internal stresses between them (the map is in
``docs/numerics.md``):

1. :func:`prepare_stage`: the reconstruction's slopes, ``g_0``, ``lambda`` and
   the effective friction coefficient of every cell, and the CFL rate;
2. :func:`explicit_update`: the explicit terms of (19), (39) and (59)/(63) in
   each cell: flux divergence, gravity along the bed, lateral viscosity,
   sources, pore-pressure transport and drainage; it leaves the trial velocity
   before the internal stresses and basal resistance;
3. :func:`basal_update`: basal resistance (31), projected with ``a1 dt``
   (``docs/decisions/coulomb-friction-projection.md``), and the CFL rate of
   the result.
"""

import math

import numpy as np
from numba import njit, prange

from ..physics.basal_rheology import basal_resistance
from ..physics.coulomb_friction import effective_friction_coefficient
from ..physics.earth_pressure import wave_speed_coefficient
from ..physics.gravity import (
    bed_normal_gravity,
    bed_slope_force,
    free_surface_tilt,
    normal_gravity,
    reconstructed_bed_slope,
)
from ..physics.lateral_viscosity import lateral_viscous_force
from ..physics.pore_pressure import (
    clipped_pore_pressure,
    pore_pressure_ratio,
    settle_drainage,
)
from ..physics.sources import add_mass_and_momentum, add_scalar
from ..raster.neighbours import CLOSED, CORE, OPEN, is_wet
from ..raster.wet_region import columns_of
from .fluxes import add_outflow, flux_divergence, scalar_flux_divergence
from .positivity import upwind_limiters
from .reconstruction import cell_slopes, zero_slopes
from .riemann import cfl_rate


@njit(cache=True, parallel=True, error_model="numpy")
def prepare_stage(
    state, bed, kinds, geometry, materials, parameters, region, spans, slopes,
    coefficients,
):  # fmt: skip
    """Slopes and :class:`~landlab_coulomb.state.CellCoefficients` of ``state``
    on the region; returns the largest CFL rate of its core cells (1/s).

    The wave speed is ``sqrt(k_eff g_0 H)`` with ``k = max(1, k_act)``, the
    coefficient of the explicit lateral stress: the rest, up to ``k_pass``, is
    the implicit projection
    (``docs/decisions/wave-speed-of-the-explicit-stress.md``).
    """
    # Arrays and scalars out of their containers before the parallel loop:
    # numba loses writes made through a tuple's arrays inside prange, and
    # reloads what is read through one (docs/decisions/named-state.md).
    thickness, u, v, scalars = state
    g0_out, ratio_out, friction_out = coefficients
    slope_h, slope_eta, slope_u, slope_v, slope_s = slopes
    bed_dx, bed_dy = geometry.slope_x, geometry.slope_y
    tan_bed_friction, k_active = materials.tan_bed_friction, materials.k_active
    dry, gravity, floor = (
        parameters.dry_thickness, parameters.gravity, parameters.denominator_floor
    )  # fmt: skip
    dx, dy = parameters.dx, parameters.dy
    pressure_mode, density, first_term = (
        parameters.pressure_mode, parameters.density, parameters.first_term
    )  # fmt: skip
    r0, r1, c0, c1 = region
    rates = np.zeros(max(r1 - r0, 1))
    for r in prange(r0, r1):
        first, stop = columns_of(spans, r, c0, c1)
        for c in range(first, stop):
            kind = kinds[r, c]
            if kind == CLOSED or kind == OPEN:
                for direction in range(2):
                    zero_slopes(
                        slope_h, slope_eta, slope_u, slope_v, slope_s, direction, r, c
                    )
                g0_out[r, c] = gravity
                ratio_out[r, c] = 0.0
                friction_out[r, c] = 0.0
                continue
            for direction in range(2):
                cell_slopes(
                    thickness, u, v, scalars, bed, kinds, dry, direction, r, c,
                    slope_h, slope_eta, slope_u, slope_v, slope_s,
                )  # fmt: skip
            h = thickness[r, c]
            tilt_x = free_surface_tilt(h, bed_dx[r, c], slope_eta[0, r, c], dx, dry)
            tilt_y = free_surface_tilt(h, bed_dy[r, c], slope_eta[1, r, c], dy, dry)
            g0 = normal_gravity(
                gravity, tilt_x, tilt_y,
                bed_dx[r, c] * bed_dx[r, c] + bed_dy[r, c] * bed_dy[r, c], floor,
            )  # fmt: skip
            g0_out[r, c] = g0
            lam = pore_pressure_ratio(
                scalars, r, c, thickness, g0, pressure_mode, density, first_term
            )
            ratio_out[r, c] = lam
            friction_out[r, c] = effective_friction_coefficient(
                lam, tan_bed_friction[r, c]
            )
            if kind == CORE and h > 0.0:
                k_eff = wave_speed_coefficient(k_active[r, c], lam)
                rate = cfl_rate(h, u[r, c], v[r, c], k_eff, g0, dx, dy)
                rates[r - r0] = max(rates[r - r0], rate)
    return rates.max()


@njit(cache=True, parallel=True, error_model="numpy")
def explicit_update(
    a0, a1, dt, last, base, state_in, state_out, kinds, factor, faces_x, faces_y,
    slopes, coefficients, stage_coefficients, materials, geometry, parameters,
    sources, region, spans,
):  # fmt: skip
    """The explicit part of a stage on the core cells of the region within the
    row ``spans``.

    Writes ``state_out``'s thickness and scalars, its velocity before the
    internal stresses and basal resistance, and ``stage_coefficients``' lambda
    and friction coefficient of the result. ``state_out`` may alias ``base``
    (each cell reads only its own base values). ``last`` marks the stage that
    ends the step, in which drainage (63) advances the drainage age.

    Returns
    -------
    tuple
        ``(moved, clipped, outflow)``: the number of cells whose thickness
        changed, the number of pore pressures clipped, and the volume rate out
        through open faces (m3/s, already limited).
    """
    dx, dy = parameters.dx, parameters.dy
    dry = parameters.dry_thickness
    # Unpacked before the parallel loop (see prepare_stage).
    out_h, out_u, out_v, out_s = state_out
    _, stage_ratio, stage_friction = stage_coefficients
    r0, r1, c0, c1 = region
    n = r1 - r0
    moved_row = np.zeros(n, dtype=np.int64)
    clipped_row = np.zeros(n, dtype=np.int64)
    outflow_row = np.zeros(n)
    ns = state_in.scalars.shape[0]
    for r in prange(r0, r1):
        i = r - r0
        first, stop = columns_of(spans, r, c0, c1)
        for c in range(first, stop):
            if kinds[r, c] != CORE:
                continue
            # (19) and the flux part of (39), limited for positivity.
            limiter = upwind_limiters(faces_x.mass, faces_y.mass, factor, r, c)
            div_h, div_qx, div_qy = flux_divergence(
                faces_x, faces_y, limiter, r, c, dx, dy
            )
            outflow_row[i] = add_outflow(
                outflow_row[i], faces_x, faces_y, limiter, kinds, r, c, dx, dy
            )
            h_in = state_in.thickness[r, c]
            h_inner = h_in - dt * div_h
            # Gravity along the bed, rho g_x h of (39).
            g0 = coefficients.normal_gravity[r, c]
            gravity_x, gravity_y = bed_slope_force(
                parameters.order, g0, h_in, h_inner,
                reconstructed_bed_slope(
                    h_in, slopes.free_surface[0, r, c], slopes.thickness[0, r, c],
                    geometry.gravity_slope_x[r, c], dx, dry,
                ),
                reconstructed_bed_slope(
                    h_in, slopes.free_surface[1, r, c], slopes.thickness[1, r, c],
                    geometry.gravity_slope_y[r, c], dy, dry,
                ),
                dry,
            )  # fmt: skip
            # Lateral viscous stresses, v_f mu h lap(v) of (39).
            viscous_x, viscous_y = lateral_viscous_force(
                state_in, kinds, geometry, parameters, r, c
            )
            qx = h_in * state_in.x_velocity[r, c] - dt * (
                div_qx - gravity_x - viscous_x
            )
            qy = h_in * state_in.y_velocity[r, c] - dt * (
                div_qy - gravity_y - viscous_y
            )
            h_inner, qx, qy = add_mass_and_momentum(sources, r, c, dt, h_inner, qx, qy)

            h_base = base.thickness[r, c]
            h_out = a0 * h_base + a1 * h_inner
            qx = a0 * h_base * base.x_velocity[r, c] + a1 * qx
            qy = a0 * h_base * base.y_velocity[r, c] + a1 * qy
            if h_out < 0.0:
                # Only round-off can get here: the limiter keeps the exact
                # update non-negative.
                h_out = 0.0
            out_h[r, c] = h_out
            if h_out != h_base:
                moved_row[i] += 1

            # Pore pressure moves with the material (59) and drains (63).
            undrained = 0.0
            for k in range(ns):
                s_in = state_in.scalars[k, r, c]
                content = h_in * s_in - dt * (
                    scalar_flux_divergence(faces_x, faces_y, limiter, k, r, c, dx, dy)
                )
                content = add_scalar(sources, k, r, c, dt, content)
                if (
                    content == h_in * s_in
                    and h_out == h_in
                    and h_base == h_in
                    and base.scalars[k, r, c] == s_in
                ):
                    # Nothing came or went: the value stays bit for bit (a
                    # pile at rest keeps its pore pressure).
                    value = s_in
                else:
                    total = a0 * h_base * base.scalars[k, r, c] + a1 * content
                    value = total / h_out if h_out > 0.0 else 0.0
                if k == 0:
                    undrained = value
                    value, clipped = clipped_pore_pressure(
                        value, g0, h_out, parameters.pressure_mode, parameters.density
                    )
                    clipped_row[i] += clipped
                out_s[k, r, c] = value
            if ns == 3:
                # The age mixes like pressure, through the deficit, and drains
                # in the stage that ends the step
                # (docs/decisions/drainage-age-mixing.md).
                increment = 0.0
                if last and h_out > 0.0:
                    h_normal = geometry.cos_theta[r, c] * h_out
                    increment = parameters.diffusivity * dt / (h_normal * h_normal)
                settle_drainage(
                    out_s, r, c, undrained, increment, parameters.first_term
                )

            wet = is_wet(h_out, dry)
            out_u[r, c] = qx / h_out if wet else 0.0
            out_v[r, c] = qy / h_out if wet else 0.0
            lam = coefficients.pore_pressure_ratio[r, c]
            friction = coefficients.friction_coefficient[r, c]
            if ns > 0 and not is_wet(h_in, dry):
                # docs/decisions/gravity-with-friction.md: a cell wetted in this
                # stage has the friction of the material that arrived.
                lam = pore_pressure_ratio(
                    state_out.scalars, r, c, state_out.thickness, g0,
                    parameters.pressure_mode, parameters.density,
                    parameters.first_term,
                )  # fmt: skip
                friction = effective_friction_coefficient(
                    lam, materials.tan_bed_friction[r, c]
                )
            stage_ratio[r, c] = lam
            stage_friction[r, c] = friction
    # In row order, whatever the thread count (a parallel sum is not).
    outflow = 0.0
    for i in range(n):
        outflow += outflow_row[i]
    return moved_row.sum(), clipped_row.sum(), outflow


@njit(cache=True, parallel=True, error_model="numpy")
def basal_update(
    dt_project, state_in, state_out, kinds, geometry, stage_coefficients,
    materials, parameters, region, spans, record=None,
):  # fmt: skip
    """Basal resistance on the trial velocity of ``state_out`` over
    ``dt_project``.

    ``record`` (optional, shape ``(2, nrows, ncols)``): set, in each core
    cell of the region, to the largest speed the bed could take from it over
    ``dt_project`` (m/s; 0 where dry) and to its trial speed.

    Returns ``(rate, moving)``: the largest CFL rate of the result (1/s), with
    the wave speed of :func:`prepare_stage`, and the number of cells left
    moving.
    """
    out_u, out_v = state_out.x_velocity, state_out.y_velocity
    r0, r1, c0, c1 = region
    n = r1 - r0
    rate_row = np.zeros(n)
    moved_row = np.zeros(n, dtype=np.int64)
    for r in prange(r0, r1):
        i = r - r0
        first, stop = columns_of(spans, r, c0, c1)
        for c in range(first, stop):
            if kinds[r, c] != CORE:
                continue
            h = state_out.thickness[r, c]
            g0 = stage_coefficients.normal_gravity[r, c]
            u_trial, v_trial = out_u[r, c], out_v[r, c]
            u, v, impulse = basal_resistance(
                parameters, geometry, r, c, h, u_trial, v_trial,
                state_in.x_velocity[r, c], state_in.y_velocity[r, c],
                stage_coefficients.friction_coefficient[r, c],
                bed_normal_gravity(parameters.gravity, geometry.cos_theta[r, c]),
                dt_project,
            )  # fmt: skip
            if record is not None:
                record[0, r, c] = impulse
                record[1, r, c] = math.hypot(u_trial, v_trial)
            out_u[r, c] = u
            out_v[r, c] = v
            if h > 0.0:
                k_eff = wave_speed_coefficient(
                    materials.k_active[r, c],
                    stage_coefficients.pore_pressure_ratio[r, c],
                )
                rate = cfl_rate(h, u, v, k_eff, g0, parameters.dx, parameters.dy)
                rate_row[i] = max(rate_row[i], rate)
            if u != 0.0 or v != 0.0:
                moved_row[i] += 1
    rate = rate_row.max() if n > 0 else 0.0
    return rate, moved_row.sum()
