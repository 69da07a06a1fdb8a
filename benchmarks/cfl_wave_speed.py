"""The wave speed of the time step: k = k_pass against k = max(1, k_act).

The HLL flux carries the hydrostatic pressure (k = 1), the part ``(k_act -
1) P`` of the earth pressure that exceeds it where ``k_act > 1`` is applied
explicitly, and the rest, up to ``k_pass``, is the implicit bounded projection
of ``physics/internal_stress.py``. The time step used ``sqrt(k_eff g_0 H)``
with ``k = k_pass``; this study runs every scene with that rule and with
``k = max(1, k_act)`` (the explicit stress only) and compares:

- cost: sub-steps and redone steps;
- stability: the volume (with the outflow), ``unsettled_projection_count``,
  NaN, the largest speed against ``|u_0| + sqrt(2 g drop) + 2 sqrt(g H_max)``,
  and the total variation and the local extrema of H, at the end and at their
  largest over a history sampled every ``interval`` s (the history is a second,
  chunked run of the same case);
- accuracy: the L1 difference of the final H between the rules (as a fraction
  of the volume), runout, time to rest, and the Savage-Hutter cap's L(t) and
  centroid against the closed form.

Scenes: the column collapse of ``earth_pressure_stability.py`` at L0/8 ...
L0/64 and cfl 0.45 and 0.9 (and 0.99 at L0/64); the same column with k_act > 1
(phi_int 30, phi_bed 29 deg: the explicit part); the Savage-Hutter cap of
``tests/test_earth_pressure_and_shear.py``; dam breaks on a dry and on a wet
bed; strongly passive scenes, two blocks colliding head-on and a block running
into a wall (phi_int 40, phi_bed 10, 20, 30 deg); the random mound of the tests
with every term on; and, if its data are found, the msh2021 debris flow
(30 s). Writes ``benchmarks/results/cfl_wave_speed.json`` and ``.png``.

Run: ``NUMBA_NUM_THREADS=1 python benchmarks/cfl_wave_speed.py [--quick]``
(``--quick``: fewer scenes and resolutions, files with the suffix ``_quick``).
"""

import argparse
import json
import math
import platform
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numba  # noqa: E402
import numpy as np  # noqa: E402
from k_pass_wave_speed import KPassWaveSpeed  # noqa: E402
from landlab import RasterModelGrid  # noqa: E402

from landlab_coulomb import CoulombMixtureFlow  # noqa: E402
from landlab_coulomb import analytic as an  # noqa: E402
from landlab_coulomb.backends.numba_cpu import NumbaCPU  # noqa: E402
from landlab_coulomb.scenes import looped_strip  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
G = 9.80665
# Thickness differences below this are not counted as extrema (m).
ROUGHNESS_TOLERANCE = 1e-9
# Extrema are counted on cells thicker than this (m): films of a few
# dry_thickness left behind a tail have extrema of 1e-7 m whatever the step.
EXTREMA_THICKNESS = 1e-3


#: The two rules: the reference (k_pass, before) and the candidate.
RULES = {"k_pass": KPassWaveSpeed, "max(1,k_act)": NumbaCPU}


# -- scenes ------------------------------------------------------------------
# Each builder takes the component's keyword arguments (backend, cfl) and
# returns (grid, flow, info); info["line"] marks a one-row strip, whose core
# row is measured as a profile.


def strip(length, dx, left="closed", right="closed"):
    """A 3-row strip, looped across (uniform in y, no side walls)."""
    grid = looped_strip(int(round(length / dx)) + 2, dx)
    for kind, edge in (
        (left, grid.nodes_at_left_edge),
        (right, grid.nodes_at_right_edge),
    ):
        if kind != "closed":
            grid.status_at_node[edge] = grid.BC_NODE_IS_FIXED_VALUE
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("mass_flow__thickness", at="node")
    grid.add_zeros("mass_flow__x_velocity", at="node")
    x = grid.x_of_node - 0.5 * dx  # from the left wall face
    return grid, x


def column(cells_per_width, phi_int=40.0, phi_bed=30.0, **kw):
    """The stability study's column: 1 m x 1 m against the left wall, 5 m."""
    dx = 1.0 / cells_per_width
    grid, x = strip(5.0, dx)
    core = grid.core_nodes
    grid.at_node["mass_flow__thickness"][core[x[core] < 1.0]] = 1.0
    flow = CoulombMixtureFlow(
        grid, internal_friction_angle=phi_int, bed_friction_angle=phi_bed,
        pore_pressure_ratio=0.0, fluid_viscosity=0.0, **kw,
    )  # fmt: skip
    return grid, flow, {"line": True, "dx": dx, "drop": 0.0}


def collision(phi_bed, dx=1.0 / 32, speed=3.0, **kw):
    """Two 2 m x 1 m blocks meeting head-on at +-speed on a flat 10 m strip
    (phi_int 40 deg): the faces between them go passive."""
    grid, x = strip(10.0, dx)
    core = grid.core_nodes
    h, u = grid.at_node["mass_flow__thickness"], grid.at_node["mass_flow__x_velocity"]
    left = core[(x[core] > 2.0) & (x[core] < 4.0)]
    right = core[(x[core] > 6.0) & (x[core] < 8.0)]
    h[left] = h[right] = 1.0
    u[left], u[right] = speed, -speed
    flow = CoulombMixtureFlow(
        grid, internal_friction_angle=40.0, bed_friction_angle=phi_bed,
        pore_pressure_ratio=0.0, fluid_viscosity=0.0, **kw,
    )  # fmt: skip
    return grid, flow, {"line": True, "dx": dx, "drop": 0.0, "speed": speed}


def wall_impact(phi_bed, dx=1.0 / 32, speed=4.0, **kw):
    """A 2 m x 1 m block running at ``speed`` into the right wall from 1 m
    away, on a flat 5 m strip (phi_int 40 deg)."""
    grid, x = strip(5.0, dx)
    core = grid.core_nodes
    h, u = grid.at_node["mass_flow__thickness"], grid.at_node["mass_flow__x_velocity"]
    block = core[(x[core] > 2.0) & (x[core] < 4.0)]
    h[block] = 1.0
    u[block] = speed
    flow = CoulombMixtureFlow(
        grid, internal_friction_angle=40.0, bed_friction_angle=phi_bed,
        pore_pressure_ratio=0.0, fluid_viscosity=0.0, **kw,
    )  # fmt: skip
    return grid, flow, {"line": True, "dx": dx, "drop": 0.0, "speed": speed}


def dam_break(wet_bed, dx=1.0 / 32, **kw):
    """A 1 m reservoir over 2 m behind the left wall released onto a flat
    10 m strip with an open far end: dry (phi_bed 20 deg, lambda 0) or onto a
    0.1 m layer with lambda = 0.6 (phi_bed 30 deg); phi_int 35 deg."""
    grid, x = strip(10.0, dx, right="open")
    core = grid.core_nodes
    h = grid.at_node["mass_flow__thickness"]
    h[core[x[core] < 2.0]] = 1.0
    if wet_bed:
        h[core[x[core] >= 2.0]] = 0.1
    flow = CoulombMixtureFlow(
        grid, internal_friction_angle=35.0,
        bed_friction_angle=30.0 if wet_bed else 20.0,
        pore_pressure_ratio=0.6 if wet_bed else 0.0, fluid_viscosity=0.0,
        pore_pressure_transport="ratio", **kw,
    )  # fmt: skip
    return grid, flow, {"line": True, "dx": dx, "drop": 0.0}


# The Savage-Hutter cap of tests/test_earth_pressure_and_shear.py.
CAP = {"zeta": 20.0, "delta": 12.0, "phi_int": 30.0, "L0": 50.0, "H0": 5.0}


def cap(spacing=1.0, **kw):
    """The dry parabolic cap on a 20 deg plane, uniform across a looped strip."""
    th = math.radians(CAP["zeta"])
    cos_t = math.cos(th)
    n_up, n_dn = int(80 / spacing), int(400 / spacing)
    ncols = n_up + n_dn
    grid = looped_strip(ncols, spacing * cos_t)
    xi = np.tile((np.arange(ncols) - n_up + 0.5) * spacing, 3)
    grid.add_field("topographic__elevation", -xi * math.sin(th), at="node")
    normal = CAP["H0"] * np.maximum(1.0 - (xi / CAP["L0"]) ** 2, 0.0)
    grid.add_field("mass_flow__thickness", normal / cos_t, at="node")
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=CAP["delta"], internal_friction_angle=CAP["phi_int"],
        **kw,
    )  # fmt: skip
    wet = grid.at_node["mass_flow__thickness"] > 0
    z = grid.at_node["topographic__elevation"]
    drop = float(z[wet].max() - z[grid.core_nodes].min())
    return grid, flow, {"line": True, "dx": spacing * cos_t, "drop": drop, "xi": xi}


def smooth_noise(rng, shape, amplitude, passes=3):
    """A random field smoothed by 5-point averages (as in tests/conftest.py)."""
    a = rng.standard_normal(shape)
    for _ in range(passes):
        a = (
            a + np.roll(a, 1, 0) + np.roll(a, -1, 0) + np.roll(a, 1, 1)
            + np.roll(a, -1, 1)
        ) / 5.0  # fmt: skip
    return amplitude * a / np.abs(a).max()


def mound(phi_int=35.0, phi_bed=15.0, seed=5, n=26, **kw):
    """The random mound of the tests with random velocities on a rough tilted
    bed in a closed box: pore pressure, drainage, viscosity, rough walls."""
    rng = np.random.default_rng(seed)
    grid = RasterModelGrid((n, n), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    z = smooth_noise(rng, (n, n), 1.5).reshape(-1) - 0.2 * grid.x_of_node
    r = np.hypot(grid.x_of_node - 11.0, grid.y_of_node - 12.5)
    h = np.maximum(0.0, 3.0 - 0.05 * r**2) * (1.0 + 0.2 * rng.random(n * n))
    wet = h > 0
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("mass_flow__thickness", h, at="node")
    speed = 0.0
    for name in ("mass_flow__x_velocity", "mass_flow__y_velocity"):
        values = np.where(wet, rng.normal(0.0, 1.0, n * n), 0.0)
        grid.add_field(name, values, at="node")
        speed += values**2
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=phi_bed, internal_friction_angle=phi_int,
        pore_pressure_ratio=0.3, fluid_viscosity=5.0, hydraulic_diffusivity=0.01,
        closed_boundaries="rough", **kw,
    )  # fmt: skip
    drop = float(z[wet].max() - z[grid.core_nodes].min())
    return grid, flow, {
        "line": False, "dx": 1.0, "drop": drop, "speed": float(np.sqrt(speed).max())
    }  # fmt: skip


def msh2021_scene(**kw):
    """The msh2021 debris flow with the CLI's friction defaults, a little
    viscosity and slow drainage."""
    from landlab_coulomb.scenes import msh2021

    grid = msh2021()
    for name in list(grid.at_node):
        if name not in ("topographic__elevation", "mass_flow__thickness"):
            grid.at_node.pop(name)
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=30.0, internal_friction_angle=35.0,
        pore_pressure_ratio=0.65, pore_pressure_transport="ratio",
        dry_thickness=1e-2, fluid_viscosity=0.5, hydraulic_diffusivity=1e-4, **kw,
    )  # fmt: skip
    z = grid.at_node["topographic__elevation"]
    wet = grid.at_node["mass_flow__thickness"] > 0
    drop = float(z[wet].max() - z[grid.core_nodes].min())
    return grid, flow, {"line": False, "dx": float(grid.dx), "drop": drop}


# -- measures ----------------------------------------------------------------


def profile(grid, name="mass_flow__thickness"):
    """A field on the core row of a strip (copy)."""
    return grid.at_node[name].reshape(grid.shape)[1, 1:-1].copy()


def sign_changes(d, tolerance=ROUGHNESS_TOLERANCE):
    s = np.sign(d[np.abs(d) > tolerance])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def total_variation(grid, line):
    """Sum of |H_{j+1} - H_j| along the core row, or over both directions of
    the whole grid."""
    if line:
        return float(np.abs(np.diff(profile(grid))).sum())
    h = grid.at_node["mass_flow__thickness"].reshape(grid.shape)
    return float(np.abs(np.diff(h, axis=0)).sum() + np.abs(np.diff(h, axis=1)).sum())


def extrema(grid, line):
    """Local extrema of H over the cells thicker than EXTREMA_THICKNESS: on a
    strip, the sign changes of dH between the first and the last such cell;
    on a grid, such cells above all four neighbours, or below all four where
    those are thicker too (a hole)."""
    thick = EXTREMA_THICKNESS
    if line:
        h = profile(grid)
        wet = np.nonzero(h > thick)[0]
        return sign_changes(np.diff(h[wet[0] : wet[-1] + 1])) if wet.size else 0
    h = grid.at_node["mass_flow__thickness"].reshape(grid.shape)
    c = h[1:-1, 1:-1]
    nbrs = np.stack([h[:-2, 1:-1], h[2:, 1:-1], h[1:-1, :-2], h[1:-1, 2:]])
    tol = ROUGHNESS_TOLERANCE
    high = np.all(c > nbrs + tol, axis=0)
    low = np.all(c < nbrs - tol, axis=0) & np.all(nbrs > thick, axis=0)
    return int(np.count_nonzero((high | low) & (c > thick)))


def runout(h, dx, fraction):
    """Distance from the left wall face below which ``fraction`` of the
    volume lies (H uniform within a cell)."""
    cumulative = np.cumsum(h)
    target = fraction * cumulative[-1]
    j = min(int(np.searchsorted(cumulative, target)), h.size - 1)
    before = cumulative[j - 1] if j > 0 else 0.0
    return float((j + (target - before) / h[j]) * dx) if h[j] > 0 else float(j * dx)


def has_nan(grid):
    return any(
        not np.all(np.isfinite(grid.at_node[name]))
        for name in grid.at_node
        if name.startswith("mass_flow__") or name.startswith("pore")
    )


def run(builder, rule, cfl, max_time, until_rest, interval):
    """One case: a single run (counts, final state) and a chunked rerun (the
    history of total variation, extrema and speed)."""
    grid, flow, info = builder(backend=RULES[rule](), cfl=cfl)
    line, dx = info["line"], info["dx"]
    h0 = grid.at_node["mass_flow__thickness"].copy()
    volume0 = flow.volume
    speed_bound = (
        info.get("speed", 0.0) + math.sqrt(2.0 * G * info["drop"])
        + 2.0 * math.sqrt(G * float(h0.max()))
    )  # fmt: skip
    start = time.perf_counter()
    if until_rest:
        flow.run_until_rest(max_time)
    else:
        flow.run_one_step(max_time)
    wall = time.perf_counter() - start
    h = grid.at_node["mass_flow__thickness"].copy()
    case = {
        "rule": rule,
        "cfl": cfl,
        "substeps": int(flow.substep_count),
        "redone_steps": int(flow.redone_step_count),
        "time_s": float(flow.time),
        "at_rest": bool(flow.is_at_rest),
        "volume_error": (flow.volume + flow.outflow_volume - volume0) / volume0,
        "unsettled_projections": int(flow.unsettled_projection_count),
        "nan": has_nan(grid),
        "max_speed_m_per_s": float(
            grid.at_node["mass_flow__max_speed"][grid.core_nodes].max()
        ),
        "speed_bound_m_per_s": speed_bound,
        "total_variation_m": total_variation(grid, line),
        "extrema": extrema(grid, line),
        "run_time_s": wall,
        "thickness": h,
    }
    if line:
        hp = profile(grid)
        case["runout_99_m"] = runout(hp, dx, 0.99)
        case["rear_01_m"] = runout(hp, dx, 0.01)
        case["max_thickness_m"] = float(hp.max())
        if "xi" in info:
            case["cap"] = cap_moments(grid, info["xi"], flow.time)
    else:
        x, y = grid.x_of_node, grid.y_of_node
        w0 = h0 / h0.sum()
        cx, cy = (w0 * x).sum(), (w0 * y).sum()
        deep = h > 0.01
        case["reach_m"] = float(np.hypot(x[deep] - cx, y[deep] - cy).max())
        case["area_over_1cm_m2"] = float(deep.sum() * dx * dx)
        case["max_thickness_m"] = float(h.max())
    # The history, from the same case run in chunks.
    grid, flow, _ = builder(backend=RULES[rule](), cfl=cfl)
    tv, ex = [total_variation(grid, line)], [extrema(grid, line)]
    tv0 = tv[0]
    while flow.time < max_time * (1.0 - 1e-12):
        step = min(interval, max_time - flow.time)
        if until_rest:
            flow.run_until_rest(step)
        else:
            flow.run_one_step(step)
        tv.append(total_variation(grid, line))
        ex.append(extrema(grid, line))
        if until_rest and flow.is_at_rest:
            break
    case["history"] = {
        "initial_total_variation_m": tv0,
        "max_total_variation_m": max(tv),
        "max_extrema": max(ex),
        "nan": has_nan(grid),
        "unsettled_projections": int(flow.unsettled_projection_count),
    }
    return case


def cap_moments(grid, xi, t):
    """L (from the second moment) and the centroid of the cap against the
    closed form at time ``t``."""
    core = grid.core_nodes
    w, x = grid.at_node["mass_flow__thickness"][core], xi[core]
    centroid = (w * x).sum() / w.sum()
    half_length = math.sqrt(5.0 * (w * (x - centroid) ** 2).sum() / w.sum())
    k_act, _ = an.earth_pressure_coefficients(CAP["phi_int"], CAP["delta"])
    args = (CAP["L0"], CAP["H0"], CAP["zeta"], CAP["delta"], k_act)
    exact_l = float(an.savage_hutter_cap_half_length(t, *args))
    exact_c = float(an.savage_hutter_cap_centroid(t, *args))
    return {
        "half_length_m": half_length,
        "half_length_error": half_length / exact_l - 1.0,
        "centroid_m": float(centroid),
        "centroid_error": float(centroid / exact_c - 1.0),
    }


def l1(a, b):
    """Sum |H_a - H_b| over sum H_b: the fraction of the volume displaced."""
    return float(np.abs(a["thickness"] - b["thickness"]).sum() / b["thickness"].sum())


def compare(new, old):
    """Differences of the candidate ``new`` from the reference ``old`` at the
    same cfl."""
    out = {
        "substep_ratio": old["substeps"] / new["substeps"],
        "l1_thickness_difference": l1(new, old),
        "max_thickness_difference_m": float(
            np.abs(new["thickness"] - old["thickness"]).max()
        ),
        "time_to_rest_difference_s": (
            new["time_s"] - old["time_s"] if new["at_rest"] and old["at_rest"] else None
        ),  # fmt: skip
        "max_total_variation_ratio": new["history"]["max_total_variation_m"]
        / old["history"]["max_total_variation_m"],
        "final_total_variation_ratio": new["total_variation_m"]
        / old["total_variation_m"],
        "extrema_new_minus_old": new["extrema"] - old["extrema"],
        "max_extrema_new_minus_old": new["history"]["max_extrema"]
        - old["history"]["max_extrema"],
    }
    for key in ("runout_99_m", "rear_01_m", "reach_m", "max_thickness_m"):
        if key in old:
            out[key[:-2] + "_difference_m"] = new[key] - old[key]
    if "cap" in old:
        for key in ("half_length_error", "centroid_error"):
            out["cap_" + key] = {"k_pass": old["cap"][key], "new": new["cap"][key]}
    return out


def _measures(case):
    return {
        "total_variation_m": case["total_variation_m"],
        "max_total_variation_m": case["history"]["max_total_variation_m"],
        "extrema": case["extrema"],
        "max_extrema": case["history"]["max_extrema"],
    }


def stable(case, references):
    """The stability checks of one case.

    Hard checks: the volume (with the outflow) to 1e-12, every projection
    settled, no NaN, the speed bound. With ``references`` (the reference
    rule's cases of the scene at every cfl it ran with), the roughness: the
    total variation of H (at the end and its largest in the history, with 1 %
    of slack) and the extrema of H may not exceed the largest reference value
    by more than the references' own spread over cfl, which is what the step
    alone moves them by (a collision ends in one of two deposits, whichever
    the step; a 2D scene's extrema count moves by a few). ``strict`` records
    whether they stay within the references' range itself.
    """
    checks = {
        "volume": abs(case["volume_error"]) < 1e-12,
        "settled": case["unsettled_projections"] == 0
        and case["history"]["unsettled_projections"] == 0,
        "finite": not case["nan"] and not case["history"]["nan"],
        "speed": case["max_speed_m_per_s"] <= case["speed_bound_m_per_s"],
    }
    if references:
        mine = _measures(case)
        theirs = [_measures(r) for r in references]
        strict, banded = {}, {}
        for key, value in mine.items():
            values = [t[key] for t in theirs]
            high, spread = max(values), max(values) - min(values)
            # 1 % of total variation is a change of the maximum, not a wiggle.
            slack = 0.01 * high if "variation" in key else 0
            strict[key] = bool(value <= high + slack)
            banded[key] = bool(value <= high + slack + spread)
        checks["roughness_within_spread"] = all(banded.values())
        checks["strict"] = strict
        checks["strict_all"] = all(strict.values())
    checks["all"] = all(
        v for k, v in checks.items() if k not in ("strict", "strict_all")
    )
    return checks


def convergence(cases):
    """The stability study's criterion on the columns at L0/8 ... L0/64: all
    at rest, and the changes of max H and 99 % runout shrinking."""
    out = {"all_at_rest": all(c["at_rest"] for c in cases)}
    holds = out["all_at_rest"]
    for key in ("max_thickness_m", "runout_99_m"):
        values = [c[key] for c in cases]
        changes = np.diff(values)
        shrinking = bool(np.all(np.diff(np.abs(changes)) < 0.0))
        out[key] = {"values": values, "changes": changes.tolist(),
                    "each_change_smaller": shrinking}  # fmt: skip
        holds = holds and shrinking
    out["criterion_holds"] = holds
    return out


def scenes(quick, have_msh):
    """``(name, builder, cfls, max_time, until_rest, interval)`` of every
    case."""
    resolutions = (8, 16, 32) if quick else (8, 16, 32, 64)
    out = []
    for n in resolutions:
        cfls = (0.45, 0.9) if n != resolutions[-1] else (0.45, 0.9, 0.99)
        out.append(
            (
                f"column L0/{n}",
                lambda n=n, **kw: column(n, **kw),
                cfls,
                30.0,
                True,
                0.05,
            )
        )
    out.append((
        "column k_act>1 (30/29 deg) L0/32",
        lambda **kw: column(32, phi_int=30.0, phi_bed=29.0, **kw),
        (0.45, 0.9), 30.0, True, 0.05,
    ))  # fmt: skip
    out.append(("Savage-Hutter cap 1 m", cap, (0.45, 0.9), 8.0, False, 0.25))
    out.append(
        (
            "dam break, dry bed",
            lambda **kw: dam_break(False, **kw),
            (0.45, 0.9),
            10.0,
            True,
            0.05,
        )
    )
    out.append(
        (
            "dam break, wet bed lambda 0.6",
            lambda **kw: dam_break(True, **kw),
            (0.45, 0.9),
            10.0,
            True,
            0.05,
        )
    )
    for phi_bed in (10.0, 20.0, 30.0):
        # The edge probe: cfl 0.99 where k_pass is largest (4.55).
        edge = (0.45, 0.9, 0.99) if phi_bed == 10.0 else (0.45, 0.9)
        out.append((
            f"collision phi_bed {phi_bed:g}",
            lambda phi_bed=phi_bed, **kw: collision(phi_bed, **kw),
            edge, 10.0, True, 0.05,
        ))  # fmt: skip
        if not quick or phi_bed == 10.0:
            out.append((
                f"wall impact phi_bed {phi_bed:g}",
                lambda phi_bed=phi_bed, **kw: wall_impact(phi_bed, **kw),
                edge, 10.0, True, 0.05,
            ))  # fmt: skip
    out.append(("mound, every term on", mound, (0.45, 0.9), 5.0, False, 0.25))
    if not quick:
        out.append(
            (
                "mound phi 40/10",
                lambda **kw: mound(40.0, 10.0, seed=7, **kw),
                (0.45, 0.9),
                5.0,
                False,
                0.25,
            )
        )
    if have_msh:
        out.append(("msh2021 30 s", msh2021_scene, (0.45, 0.9), 30.0, False, 1.0))
    return out


# -- output ------------------------------------------------------------------


def plot(results, path):
    names = list(results["scenes"])
    fig, axes = plt.subplots(1, 2, figsize=(15, 0.32 * len(names) * 2 + 2.5))
    labels, ratios, l1, spread = [], [], [], []
    for name in names:
        for cfl, entry in results["scenes"][name].items():
            if "comparison" not in entry:
                continue
            labels.append(f"{name}, cfl {cfl}")
            ratios.append(entry["comparison"]["substep_ratio"])
            spread.append(entry["reference_l1_spread"])
            l1.append(entry["comparison"]["l1_thickness_difference"])
    y = np.arange(len(labels))
    axes[0].barh(y, ratios, color="tab:blue")
    axes[0].axvline(1.0, color="k", lw=0.8)
    axes[0].set_yticks(y, labels, fontsize=7)
    axes[0].invert_yaxis()
    axes[0].set_xlabel("sub-steps with k_pass / sub-steps with max(1, k_act)")
    axes[0].set_title("cost: sub-step ratio", fontsize=10)
    axes[1].barh(
        y - 0.2,
        np.maximum(l1, 1e-17),
        height=0.4,
        color="tab:orange",
        label="max(1, k_act) against k_pass, same cfl",
    )
    axes[1].barh(
        y + 0.2,
        np.maximum(spread, 1e-17),
        height=0.4,
        color="0.6",
        label="k_pass at its other cfl values against k_pass at 0.45 (largest)",
    )
    axes[1].legend(fontsize=7)
    axes[1].set_xscale("log")
    axes[1].set_yticks(y, [""] * len(y))
    axes[1].invert_yaxis()
    axes[1].set_xlabel("sum |H_new - H_old| / sum H at the end")
    axes[1].set_title("accuracy: L1 difference of the final H", fontsize=10)
    fig.suptitle(
        "Time-step wave speed: sqrt(k_pass g0 H) against sqrt(max(1, k_act) g0 H)"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def _compact(value):
    if isinstance(value, dict):
        return {k: _compact(v) for k, v in value.items() if k != "thickness"}
    if isinstance(value, float):
        return float(f"{value:.7g}")
    return value


# The reference rule also runs at these cfl values: its own spread over the
# step is the yardstick for the candidate's differences.
REFERENCE_CFLS = (0.3, 0.45, 0.6)


def summary(name, cfl, entry):
    old, new = entry["cases"]["k_pass"], entry["cases"]["max(1,k_act)"]
    c, s = entry["comparison"], entry["stability"]
    return (
        f"{name:34s} cfl {cfl:<4} steps {old['substeps']:5d} -> "
        f"{new['substeps']:5d} (x{c['substep_ratio']:.2f}) redo "
        f"{old['redone_steps']}/{new['redone_steps']} rest "
        f"{old['at_rest']!s:5s}/{new['at_rest']!s:5s} t "
        f"{old['time_s']:.3f}/{new['time_s']:.3f} L1 "
        f"{c['l1_thickness_difference']:.1e} (k_pass over cfl: "
        f"{entry['reference_l1_spread']:.1e}) TV "
        f"x{c['max_total_variation_ratio']:.3f} ext "
        f"{c['max_extrema_new_minus_old']:+d} vmax "
        f"{old['max_speed_m_per_s']:.2f}/{new['max_speed_m_per_s']:.2f}"
        f"<{new['speed_bound_m_per_s']:.2f} stable {s['all']} "
        f"(strict {s['strict_all']})" + ("" if s["all"] else f" {s}")
    )


def summarise(results):
    """``results["summary"]``: whether the hard checks hold in every case (both
    rules), and the cases where the candidate's roughness leaves the
    reference's spread, or (``strict``) its range."""
    hard = ("volume", "settled", "finite", "speed")
    summary = {
        "hard_checks_everywhere": True,
        "outside_spread": [],
        "outside_range": [],
    }
    for name, scene in results["scenes"].items():
        for cfl, entry in scene.items():
            if "stability" not in entry:
                continue
            for checks in (entry["stability"], entry["reference_stability"]):
                if not all(checks[k] for k in hard):
                    summary["hard_checks_everywhere"] = False
            s = entry["stability"]
            if not s["roughness_within_spread"]:
                summary["outside_spread"].append(f"{name}, cfl {cfl}")
            if not s["strict_all"]:
                failed = [k for k, v in s["strict"].items() if not v]
                summary["outside_range"].append(f"{name}, cfl {cfl}: {failed}")
    summary["column_convergence_holds"] = {
        k: v["criterion_holds"]
        for k, v in results.get("column_convergence", {}).items()
    }
    results["summary"] = summary
    return summary


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer cases")
    parser.add_argument("--only", default=None, help="scenes whose name contains this")
    parser.add_argument(
        "--summarise",
        action="store_true",
        help="only recompute the summary and the plot of the results file",
    )
    args = parser.parse_args(argv)
    if args.summarise:
        path = RESULTS / "cfl_wave_speed.json"
        results = json.loads(path.read_text())
        print(json.dumps(summarise(results), indent=1))
        path.write_text(json.dumps(_compact(results), indent=1))
        plot(results, RESULTS / "cfl_wave_speed.png")
        return
    try:
        from landlab_coulomb.scenes import find_data_dir

        find_data_dir()
        have_msh = True
    except FileNotFoundError:
        have_msh = False
    results = {
        "machine": platform.platform(),
        "numba_threads": numba.get_num_threads(),
        "rules": {
            "k_pass": "a = sqrt(k_eff g0 H), k_eff = 1 + (k_pass - 1)(1 - lambda)",
            "max(1,k_act)": (
                "a = sqrt(k_eff g0 H), k_eff = 1 + (max(1, k_act) - 1)(1 - lambda)"
            ),
        },
        "scenes": {},
    }
    for name, builder, cfls, max_time, until_rest, interval in scenes(
        args.quick, have_msh
    ):
        if args.only and args.only not in name:
            continue
        reference = {
            cfl: run(builder, "k_pass", cfl, max_time, until_rest, interval)
            for cfl in sorted(set(cfls) | set(REFERENCE_CFLS))
        }
        base = reference[0.45]
        spread = max(l1(r, base) for cfl, r in reference.items() if cfl != 0.45)
        finest = reference[min(reference)]
        scene = {
            "l1_from_k_pass_at_cfl_0.3": {
                "k_pass": {str(cfl): l1(r, finest) for cfl, r in reference.items()}
            },
            "reference_only": {
                str(cfl): r for cfl, r in reference.items() if cfl not in cfls
            },
            "reference_l1_spread_over_cfl": {
                str(cfl): l1(r, base) for cfl, r in reference.items()
            },
        }
        for cfl in cfls:
            new = run(builder, "max(1,k_act)", cfl, max_time, until_rest, interval)
            old = reference[cfl]
            scene["l1_from_k_pass_at_cfl_0.3"].setdefault("max(1,k_act)", {})[
                str(cfl)
            ] = l1(new, finest)
            entry = {
                "cases": {"k_pass": old, "max(1,k_act)": new},
                "comparison": compare(new, old),
                "reference_l1_spread": spread,
                "stability": stable(new, list(reference.values())),
                "reference_stability": stable(old, []),
            }
            scene[str(cfl)] = entry
            print(summary(name, cfl, entry), flush=True)
        results["scenes"][name] = scene
    columns = [n for n in results["scenes"] if n.startswith("column L0/")]
    if len(columns) > 2:
        results["column_convergence"] = {
            f"{rule} cfl {cfl}": convergence(
                [results["scenes"][n][cfl]["cases"][rule] for n in columns]
            )
            for rule in RULES
            for cfl in ("0.45", "0.9")
        }
        for key, conv in results["column_convergence"].items():
            print(f"column convergence, {key}: {conv['criterion_holds']}")
    summarise(results)
    RESULTS.mkdir(exist_ok=True)
    suffix = "_quick" if args.quick else ""
    if args.only:
        suffix += "_only"
    text = json.dumps(_compact(results), indent=1)
    (RESULTS / f"cfl_wave_speed{suffix}.json").write_text(text)
    plot(results, RESULTS / f"cfl_wave_speed{suffix}.png")
    print(json.dumps(results["summary"], indent=1))


if __name__ == "__main__":
    main()
