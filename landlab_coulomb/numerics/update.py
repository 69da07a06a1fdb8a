"""The cell update of one Runge-Kutta stage, and the positivity-preserving flux scale.

A stage forms ``U_out = a0 U_base + a1 (U_in - dt L(U_in))`` (SSP-RK2:
``(a0, a1) = (0, 1)`` then ``(1/2, 1/2)``) and then projects basal friction with
``a1 dt`` (DESIGN section 3, "friction inside SSP-RK2").
"""

import math

import numpy as np
from numba import njit, prange

from . import CORE, OPEN
from .friction import coulomb_deceleration, project_velocity


@njit(cache=True, parallel=True, error_model="numpy")
def draining_factors(
    thickness, kinds, mass_x, mass_y, dt, dx, dy, r0, r1, c0, c1, factor
):
    """Scale of each cell's outgoing fluxes so that no cell is drained below zero.

    This is the draining-time limiter (Bollermann et al. 2013): conservative, and
    equal to 1 wherever the CFL condition alone keeps the thickness positive.
    Cells outside ``[r0, r1) x [c0, c1)`` (and on a one-cell ring) get 1.
    """
    nrows, ncols = thickness.shape
    ra, rb = max(r0 - 1, 0), min(r1 + 1, nrows)
    ca, cb = max(c0 - 1, 0), min(c1 + 1, ncols)
    for r in prange(ra, rb):
        for c in range(ca, cb):
            factor[r, c] = 1.0
            if r < r0 or r >= r1 or c < c0 or c >= c1 or kinds[r, c] != CORE:
                continue
            out = (max(mass_x[r, c], 0.0) - min(mass_x[r, c - 1], 0.0)) / dx + (
                max(mass_y[r, c], 0.0) - min(mass_y[r - 1, c], 0.0)
            ) / dy
            out *= dt
            h = thickness[r, c]
            if out > h:
                factor[r, c] = h / out


@njit(cache=True, parallel=True, error_model="numpy")
def stage_update(
    a0,
    a1,
    dt,
    order,
    curvature,
    base_h,
    base_u,
    base_v,
    base_s,
    in_h,
    in_u,
    in_v,
    in_s,
    out_h,
    out_u,
    out_v,
    out_s,
    kinds,
    factor,
    mass_x,
    left_x,
    right_x,
    tangential_x,
    scalar_x,
    mass_y,
    left_y,
    right_y,
    tangential_y,
    scalar_y,
    slope_h,
    slope_eta,
    static_gravity,
    coulomb,
    bed_dx,
    bed_dy,
    bed_dxx,
    bed_dyy,
    bed_dxy,
    cos_theta,
    drag_coefficient,
    gravity,
    dry_thickness,
    dx,
    dy,
    r0,
    r1,
    c0,
    c1,
    update_maxima,
    max_thickness,
    max_speed,
):
    """One stage on the core cells of ``[r0, r1) x [c0, c1)``.

    ``out_*`` may alias ``base_*`` (each cell reads only its own base values).
    ``drag_coefficient`` is ``3 v_f mu / rho`` (m2/s). The first passive scalar,
    if any, is the pore-pressure ratio and is clipped to [0, 1].

    Returns
    -------
    tuple
        ``(rate, moved, clipped, outflow)``: the largest CFL rate of the output
        (1/s), the number of cells whose thickness changed or whose velocity is
        non-zero, the number of pore pressures clipped, and the outward mass flux
        through open faces (m3/s, already scaled).
    """
    n = r1 - r0
    rate_row = np.zeros(n)
    moved_row = np.zeros(n, dtype=np.int64)
    clipped_row = np.zeros(n, dtype=np.int64)
    outflow_row = np.zeros(n)
    ns = in_s.shape[0]
    for r in prange(r0, r1):
        i = r - r0
        for c in range(c0, c1):
            if kinds[r, c] != CORE:
                continue
            fe = mass_x[r, c]
            fw = mass_x[r, c - 1]
            fn = mass_y[r, c]
            fs = mass_y[r - 1, c]
            se = factor[r, c] if fe > 0.0 else factor[r, c + 1]
            sw = factor[r, c - 1] if fw > 0.0 else factor[r, c]
            sn = factor[r, c] if fn > 0.0 else factor[r + 1, c]
            ss = factor[r - 1, c] if fs > 0.0 else factor[r, c]
            div_h = (fe * se - fw * sw) / dx + (fn * sn - fs * ss) / dy
            div_qx = (left_x[r, c] * se - right_x[r, c - 1] * sw) / dx + (
                tangential_y[r, c] * sn - tangential_y[r - 1, c] * ss
            ) / dy
            div_qy = (tangential_x[r, c] * se - tangential_x[r, c - 1] * sw) / dx + (
                left_y[r, c] * sn - right_y[r - 1, c] * ss
            ) / dy
            if kinds[r, c + 1] == OPEN:
                outflow_row[i] += fe * se * dy
            if kinds[r, c - 1] == OPEN:
                outflow_row[i] -= fw * sw * dy
            if kinds[r + 1, c] == OPEN:
                outflow_row[i] += fn * sn * dx
            if kinds[r - 1, c] == OPEN:
                outflow_row[i] -= fs * ss * dx

            h_in = in_h[r, c]
            h_inner = h_in - dt * div_h
            # Bed slope as reconstructed (exact on planes, well-balanced at rest);
            # for a cell that was dry, the bed gradient under the arriving mass.
            if h_in > dry_thickness:
                bed_sx = (slope_eta[0, r, c] - slope_h[0, r, c]) / dx
                bed_sy = (slope_eta[1, r, c] - slope_h[1, r, c]) / dy
            else:
                bed_sx = bed_dx[r, c]
                bed_sy = bed_dy[r, c]
            g0 = static_gravity[r, c]
            # Gravity along the bed acts on the mass present after the flux step,
            # so newly wetted front cells are driven as well as braked. At first
            # order the bed force of the mass already there is in the fluxes.
            weight = h_inner if order == 2 else h_inner - h_in
            qx = h_in * in_u[r, c] - dt * (div_qx + g0 * weight * bed_sx)
            qy = h_in * in_v[r, c] - dt * (div_qy + g0 * weight * bed_sy)

            h_base = base_h[r, c]
            h_out = a0 * h_base + a1 * h_inner
            qx = a0 * h_base * base_u[r, c] + a1 * qx
            qy = a0 * h_base * base_v[r, c] + a1 * qy
            if h_out < 0.0:
                # Only round-off can get here: the draining factor keeps the
                # exact update non-negative.
                h_out = 0.0
            out_h[r, c] = h_out

            u_new = 0.0
            v_new = 0.0
            if h_out > dry_thickness:
                u_star = qx / h_out
                v_star = qy / h_out
                curv = 0.0
                if curvature:
                    ui = in_u[r, c]
                    vi = in_v[r, c]
                    curv = (
                        bed_dxx[r, c] * ui * ui
                        + 2.0 * bed_dxy[r, c] * ui * vi
                        + bed_dyy[r, c] * vi * vi
                    )
                decel = coulomb_deceleration(
                    u_star,
                    v_star,
                    bed_dx[r, c],
                    bed_dy[r, c],
                    cos_theta[r, c],
                    coulomb[r, c],
                    g0,
                    curv,
                    gravity,
                )
                h_normal = cos_theta[r, c] * h_out
                drag = drag_coefficient / (h_normal * h_normal)
                u_new, v_new = project_velocity(u_star, v_star, a1 * dt, decel, drag)
            out_u[r, c] = u_new
            out_v[r, c] = v_new

            for k in range(ns):
                total = a0 * h_base * base_s[k, r, c] + a1 * (
                    h_in * in_s[k, r, c]
                    - dt
                    * (
                        (scalar_x[k, r, c] * se - scalar_x[k, r, c - 1] * sw) / dx
                        + (scalar_y[k, r, c] * sn - scalar_y[k, r - 1, c] * ss) / dy
                    )
                )
                value = total / h_out if h_out > 0.0 else 0.0
                if k == 0:
                    # The pore-pressure ratio: liquefaction limit 1, atmospheric 0.
                    if value < 0.0:
                        value = 0.0
                        clipped_row[i] += 1
                    elif value > 1.0:
                        value = 1.0
                        clipped_row[i] += 1
                out_s[k, r, c] = value

            if h_out != h_base or u_new != 0.0 or v_new != 0.0:
                moved_row[i] += 1
            if h_out > 0.0:
                a = math.sqrt(g0 * h_out)
                rate_row[i] = max(
                    rate_row[i], (abs(u_new) + a) / dx + (abs(v_new) + a) / dy
                )
            if update_maxima:
                if h_out > max_thickness[r, c]:
                    max_thickness[r, c] = h_out
                vertical = u_new * bed_dx[r, c] + v_new * bed_dy[r, c]
                speed = math.sqrt(u_new * u_new + v_new * v_new + vertical * vertical)
                if speed > max_speed[r, c]:
                    max_speed[r, c] = speed
    return rate_row.max(), moved_row.sum(), clipped_row.sum(), outflow_row.sum()
