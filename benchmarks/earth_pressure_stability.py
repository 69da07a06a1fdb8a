"""Earth-pressure stability under grid refinement: a planar granular column collapse.

A dry column of width L0 = 1 m and height H0 = 1 m stands against a closed wall
at x = 0 on a flat bed (internal friction angle 40 degrees, bed friction angle
30 degrees) and collapses. It is run with the three lateral-stress closures of
``CoulombMixtureFlow``:

- ``"coulomb"``: k_act/k_pass of (24)/(25) by the implicit, bounded inter-cell
  projection;
- ``"coulomb_explicit_switch"``: the same bounds chosen by an explicit switch on
  the sign of the strain rate at the start of the stage;
- ``"hydrostatic"``: k = 1;

at dx = L0/8, L0/16, L0/32 and L0/64. The grid is a strip of 3 rows whose top
and bottom rows are looped (uniform in y, no side walls), with closed left and
right edges; the core row is 5 m long. Each case is run once with
``run_until_rest(max_time)`` (the numbers in the table) and once more in chunks
of ``--interval`` s to record the history of the deposit (the time series).

Measured on the core row: whether and when the flow came to rest, the maximum
thickness, the 99 % runout (the distance from the wall face below which 99 % of
the volume lies, interpolated within the cell), the volume error, measures of
grid-scale roughness of the final profile, whether the material reached the far
wall, and the run time. The issue's acceptance criterion (all four resolutions
at rest, and the successive changes of maximum thickness and of 99 % runout
each smaller than the last) is evaluated for every method. Writes
``benchmarks/results/earth_pressure_stability.json`` and ``.png``.

Run: ``NUMBA_NUM_THREADS=1 python benchmarks/earth_pressure_stability.py
[--quick]`` (``--quick``: dx = L0/8 to L0/32, max_time 10 s, files with the
suffix ``_quick``).
"""

import argparse
import json
import math
import platform
import re
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numba  # noqa: E402
import numpy as np  # noqa: E402
from explicit_switch import ExplicitSwitch  # noqa: E402

from landlab_coulomb import CoulombMixtureFlow  # noqa: E402
from landlab_coulomb.analytic import earth_pressure_coefficients  # noqa: E402
from landlab_coulomb.scenes import column_collapse  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"

COLUMN_WIDTH = 1.0  # L0 (m)
COLUMN_HEIGHT = 1.0  # H0 (m)
DOMAIN_LENGTH = 5.0  # length of the core row (m)
INTERNAL_FRICTION_ANGLE = 40.0
BED_FRICTION_ANGLE = 30.0
METHODS = ("coulomb", "coulomb_explicit_switch", "hydrostatic")
COLOURS = {
    "coulomb": "tab:blue",
    "coulomb_explicit_switch": "tab:red",
    "hydrostatic": "tab:green",
}
# Thickness differences below this are not counted as sign changes (m).
ROUGHNESS_TOLERANCE = 1e-9
# Velocity roughness is measured on cells thicker than this (m): the thin tip of
# a front decelerates sharply over a few cells without any chatter.
VELOCITY_ROUGHNESS_THICKNESS = 1e-3
# Time after a rest state during which the deposit must stay put (s).
REST_CHECK_TIME = 0.5


def column_grid(cells_per_width, length=DOMAIN_LENGTH):
    """The strip grid with the column against the left wall.

    The core row has ``length / dx`` cells; the first core cell centre is at
    dx/2 from the wall face.
    """
    return column_collapse(cells_per_width, COLUMN_WIDTH, COLUMN_HEIGHT, length)


def make_flow(grid, method):
    """The component for one of :data:`METHODS`; the explicit switch is the
    study-only kernel set of ``explicit_switch.py``."""
    closure = {"coulomb_explicit_switch": {"backend": ExplicitSwitch()}}
    return CoulombMixtureFlow(
        grid,
        internal_friction_angle=INTERNAL_FRICTION_ANGLE,
        bed_friction_angle=BED_FRICTION_ANGLE,
        pore_pressure_ratio=0.0,
        fluid_viscosity=0.0,
        **closure.get(method, {"earth_pressure": method}),
    )


def core_row(grid, name="mass_flow__thickness"):
    """A field on the core row, ordered from the wall (copy)."""
    return grid.at_node[name].reshape(grid.shape)[1, 1:-1].copy()


def runout_99(h, dx, fraction=0.99):
    """Distance from the wall face below which `fraction` of the volume lies.

    Thickness is taken uniform within each cell, so the position is interpolated
    linearly within the cell where the cumulative volume reaches the fraction.
    """
    total = h.sum()
    if total <= 0.0:
        return math.nan
    cumulative = np.cumsum(h)
    target = fraction * total
    j = int(np.searchsorted(cumulative, target))
    before = cumulative[j - 1] if j > 0 else 0.0
    return float((j + (target - before) / h[j]) * dx)


def sign_changes(d, tolerance=ROUGHNESS_TOLERANCE):
    """Sign changes along `d`, ignoring entries with |d| <= tolerance."""
    s = np.sign(d[np.abs(d) > tolerance])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def roughness(h, u=None):
    """Grid-scale roughness of a thickness (and velocity) profile on the core row.

    - ``total_variation_m``: sum of |H_{j+1} - H_j| (the wall end included);
    - ``excess_total_variation_m``: the total variation minus that of a
      single-humped profile with the same maximum and end values,
      2 max H - H_first - H_last; zero when the profile rises (or not) to one
      maximum and then falls, positive when it wiggles;
    - ``local_extrema``: sign changes of the first difference of H (wet cells);
    - ``second_difference_sign_changes``: sign changes of the second
      difference of H over the wet cells;
    - with ``u``, over the cells thicker than VELOCITY_ROUGHNESS_THICKNESS
      (from the wall to the first thinner cell):
      ``velocity_checkerboard_m_per_s``, the largest
      |u_{j-1} - 2 u_j + u_{j+1}| / 4, which is the amplitude ``a`` of a
      sawtooth u_j = c + a (-1)^j and O(dx^2) for a smooth field; and
      ``velocity_extrema``, the sign changes of the first difference of u
      (differences up to 1e-6 m/s ignored), about one per cell for a sawtooth.

    Differences of at most ROUGHNESS_TOLERANCE are ignored in the counts.
    """
    wet = np.nonzero(h > 0.0)[0]
    out = {
        "total_variation_m": 0.0,
        "excess_total_variation_m": 0.0,
        "local_extrema": 0,
        "second_difference_sign_changes": 0,
    }
    if u is not None:
        out["velocity_checkerboard_m_per_s"] = 0.0
        out["velocity_extrema"] = 0
    if wet.size == 0:
        return out
    total_variation = float(np.abs(np.diff(h)).sum())
    hw = h[wet[0] : wet[-1] + 1]
    out["total_variation_m"] = total_variation
    out["excess_total_variation_m"] = float(
        total_variation - (2.0 * h.max() - h[0] - h[-1])
    )
    out["local_extrema"] = sign_changes(np.diff(hw))
    out["second_difference_sign_changes"] = sign_changes(np.diff(hw, 2))
    thin = np.nonzero(h <= VELOCITY_ROUGHNESS_THICKNESS)[0]
    uw = u[: thin[0]] if u is not None and thin.size else u
    if uw is not None and uw.size >= 3:
        out["velocity_checkerboard_m_per_s"] = float(np.abs(np.diff(uw, 2)).max() / 4.0)
        out["velocity_extrema"] = sign_changes(np.diff(uw), 1e-6)
    return out


def front_position(h, dx, threshold=0.0):
    """Distance from the wall face to the far face of the last cell with H >
    threshold."""
    wet = np.nonzero(h > threshold)[0]
    return float((wet[-1] + 1) * dx) if wet.size else 0.0


def run_case(method, cells_per_width, max_time):
    """One ``run_until_rest(max_time)``; the table's numbers."""
    grid = column_grid(cells_per_width)
    dx = float(grid.dx)
    flow = make_flow(grid, method)
    volume0 = flow.volume
    start = time.perf_counter()
    flow.run_until_rest(max_time)
    wall = time.perf_counter() - start
    h = core_row(grid)
    u = core_row(grid, "mass_flow__x_velocity")
    case = {
        "method": method,
        "cells_per_column_width": cells_per_width,
        "dx_m": dx,
        "core_cells": int(h.size),
        "at_rest": bool(flow.is_at_rest),
        "time_s": float(flow.time),
        "max_thickness_m": float(h.max()),
        "runout_99_m": runout_99(h, dx),
        "front_m": front_position(h, dx),
        "front_1mm_m": front_position(h, dx, 1e-3),
        "reached_far_wall": bool(h[-1] > 0.0),
        "volume_error": (flow.volume - volume0) / volume0,
        "max_speed_at_end_m_per_s": float(np.abs(u).max()),
        "roughness": roughness(h, u),
        "run_time_s": wall,
        "substeps": int(flow.substep_count),
        "redone_steps": int(flow.redone_step_count),
        "unsettled_projections": flow.unsettled_projection_count,
        "x_m": ((np.arange(h.size) + 0.5) * dx).tolist(),
        "thickness_m": h.tolist(),
        "x_velocity_m_per_s": u.tolist(),
    }
    if flow.is_at_rest:
        # A rest state must be a rest state: run on and see that nothing moves.
        flow.run_one_step(REST_CHECK_TIME)
        case["rest_check"] = {
            "extra_time_s": REST_CHECK_TIME,
            "still_at_rest": bool(flow.is_at_rest),
            "max_thickness_change_m": float(np.abs(core_row(grid) - h).max()),
        }
    return case


def run_series(method, cells_per_width, max_time, interval, snapshot_time=1.0):
    """The history of the deposit, from ``run_until_rest(interval)`` repeated.

    Also keeps the profiles at the first sample at or after ``snapshot_time``,
    and the final state of this (chunked) rerun, whose differences from the
    single ``run_until_rest`` show how sensitive the result is to a perturbation
    of the step sequence.
    """
    grid = column_grid(cells_per_width)
    dx = float(grid.dx)
    flow = make_flow(grid, method)
    keys = (
        "max_thickness_m",
        "runout_99_m",
        "front_m",
        "max_speed_m_per_s",
        "excess_total_variation_m",
        "velocity_checkerboard_m_per_s",
        "velocity_extrema",
    )
    series = {"time_s": []} | {key: [] for key in keys}

    def sample():
        h = core_row(grid)
        u = core_row(grid, "mass_flow__x_velocity")
        r = roughness(h, u)
        series["time_s"].append(float(flow.time))
        series["max_thickness_m"].append(float(h.max()))
        series["runout_99_m"].append(runout_99(h, dx))
        series["front_m"].append(front_position(h, dx))
        series["max_speed_m_per_s"].append(float(np.abs(u).max()))
        series["excess_total_variation_m"].append(r["excess_total_variation_m"])
        series["velocity_checkerboard_m_per_s"].append(
            r["velocity_checkerboard_m_per_s"]
        )
        series["velocity_extrema"].append(r["velocity_extrema"])
        return h, u

    sample()
    far_wall_time = None
    snapshot = None
    while flow.time < max_time * (1.0 - 1e-12):
        flow.run_until_rest(min(interval, max_time - flow.time))
        h, u = sample()
        if far_wall_time is None and h[-1] > 0.0:
            far_wall_time = float(flow.time)
        if snapshot is None and flow.time >= snapshot_time * (1.0 - 1e-9):
            snapshot = {
                "time_s": float(flow.time),
                "thickness_m": h.tolist(),
                "x_velocity_m_per_s": u.tolist(),
                "roughness": roughness(h, u),
            }
        if flow.is_at_rest:
            break
    h = core_row(grid)
    series["at_rest"] = bool(flow.is_at_rest)
    series["final"] = {
        "time_s": float(flow.time),
        "max_thickness_m": float(h.max()),
        "runout_99_m": runout_99(h, dx),
    }
    series["far_wall_reached_at_s"] = far_wall_time
    peak = int(np.argmax(series["max_thickness_m"]))
    series["peak_max_thickness_m"] = series["max_thickness_m"][peak]
    series["peak_max_thickness_time_s"] = series["time_s"][peak]
    series["max_excess_total_variation_m"] = max(series["excess_total_variation_m"])
    series["max_velocity_checkerboard_m_per_s"] = max(
        series["velocity_checkerboard_m_per_s"]
    )
    series["snapshot"] = snapshot
    return series


def convergence(cases):
    """Successive changes of max thickness and 99 % runout under refinement.

    ``cases``: one dict per resolution, coarse to fine, with ``at_rest``,
    ``max_thickness_m`` and ``runout_99_m``.
    """
    out = {"all_at_rest": all(c["at_rest"] for c in cases)}
    holds = out["all_at_rest"]
    for key in ("max_thickness_m", "runout_99_m"):
        values = [c[key] for c in cases]
        changes = [b - a for a, b in zip(values[:-1], values[1:], strict=True)]
        shrinking = all(
            abs(b) < abs(a) for a, b in zip(changes[:-1], changes[1:], strict=True)
        )
        ratios = [
            abs(a) / abs(b) if b != 0.0 else math.inf
            for a, b in zip(changes[:-1], changes[1:], strict=True)
        ]
        out[key] = {
            "values": values,
            "changes": changes,
            "change_ratios": ratios,
            "each_change_smaller": shrinking,
        }
        holds = holds and shrinking
    out["criterion_holds"] = holds
    return out


def _initial_column(ax):
    ax.plot(
        [0, COLUMN_WIDTH, COLUMN_WIDTH],
        [COLUMN_HEIGHT, COLUMN_HEIGHT, 0],
        color="0.6",
        ls=":",
        lw=1,
        label="initial column",
    )


def _profile_axes(ax, results, title):
    ax.set_xlim(0, results["domain_length_m"])
    ax.set_ylim(0, 1.08 * COLUMN_HEIGHT)
    ax.set_xlabel("distance from the wall face x (m)")
    ax.set_ylabel("thickness H (m)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7)


def plot(results, path):
    resolutions = results["cells_per_column_width"]
    finest = str(resolutions[-1])
    fig, axes = plt.subplots(2, 4, figsize=(20, 8.5))
    shades = np.linspace(0.35, 1.0, len(resolutions))
    for ax, method in zip(axes[0, :3], METHODS, strict=True):
        _initial_column(ax)
        for n, shade in zip(resolutions, shades, strict=True):
            case = results["cases"][method][str(n)]
            status = "at rest" if case["at_rest"] else "moving"
            ax.step(
                case["x_m"],
                case["thickness_m"],
                where="mid",
                color=COLOURS[method],
                alpha=shade,
                lw=1.0,
                label=f"L0/{n}: {status}, t = {case['time_s']:.2f} s",
            )
        _profile_axes(ax, results, f'"{method}": final state')
    ax = axes[0, 3]
    _initial_column(ax)
    method = "coulomb_explicit_switch"
    for n, shade in zip(resolutions, shades, strict=True):
        snap = results["series"][method][str(n)]["snapshot"]
        x = results["cases"][method][str(n)]["x_m"]
        ax.step(
            x,
            snap["thickness_m"],
            where="mid",
            color=COLOURS[method],
            alpha=shade,
            lw=0.8,
            label=f"L0/{n}, t = {snap['time_s']:.2f} s",
        )
    _profile_axes(ax, results, '"coulomb_explicit_switch" at t = 1 s')

    dxs = [COLUMN_WIDTH / n for n in resolutions]
    for ax, key, label in (
        (axes[1, 0], "max_thickness_m", "maximum thickness (m)"),
        (axes[1, 1], "runout_99_m", "99 % runout from the wall face (m)"),
    ):
        for method in METHODS:
            cases = [results["cases"][method][str(n)] for n in resolutions]
            values = [c[key] for c in cases]
            ax.plot(dxs, values, "-", color=COLOURS[method], label=method)
            for d, v, c in zip(dxs, values, cases, strict=True):
                ax.plot(
                    d,
                    v,
                    "o" if c["at_rest"] else "x",
                    color=COLOURS[method],
                )
        if key == "runout_99_m":
            ax.axhline(
                results["domain_length_m"], color="k", lw=0.8, ls="--", label="far wall"
            )
        ax.set_xscale("log", base=2)
        ax.set_xlabel("dx (m)")
        ax.set_ylabel(label)
        ax.set_title(f"final {label} (o: at rest, x: still moving)", fontsize=10)
        ax.legend(fontsize=8)
    for ax, key, label in (
        (axes[1, 2], "max_thickness_m", "maximum thickness (m)"),
        (axes[1, 3], "velocity_checkerboard_m_per_s", "u sawtooth amplitude (m/s)"),
    ):
        for method in METHODS:
            s = results["series"][method][finest]
            ax.plot(
                s["time_s"],
                s[key],
                color=COLOURS[method],
                lw=1.0,
                label=f"{method}, L0/{finest}",
            )
        for n, shade in zip(resolutions[:-1], shades[:-1], strict=True):
            s = results["series"]["coulomb_explicit_switch"][str(n)]
            ax.plot(
                s["time_s"],
                s[key],
                color=COLOURS["coulomb_explicit_switch"],
                alpha=shade,
                lw=0.7,
                ls="--",
                label=f"explicit switch, L0/{n}",
            )
        ax.set_xscale("symlog", linthresh=1.0)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(label)
        ax.set_title(f"{label} over time", fontsize=10)
        ax.legend(fontsize=7)
    axes[1, 3].set_yscale("symlog", linthresh=1e-4)
    fig.suptitle(
        f"Planar column collapse against a wall: L0 = H0 = 1 m, "
        f"phi_int = {INTERNAL_FRICTION_ANGLE:g} deg, "
        f"phi_bed = {BED_FRICTION_ANGLE:g} deg, dry"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def _compact(value):
    """Floats in profiles and time series (lists of more than 8) rounded to 7
    significant digits, for a smaller file."""
    if isinstance(value, dict):
        return {k: _compact(v) for k, v in value.items()}
    if isinstance(value, list) and len(value) > 8:
        return [float(f"{v:.7g}") if isinstance(v, float) else v for v in value]
    return value


def dumps(results):
    """JSON with one line per list of numbers."""
    text = json.dumps(_compact(results), indent=1)
    return re.sub(
        r"\[([-+0-9.eE,\s]*?)\]",
        lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]",
        text,
    )


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--quick", action="store_true", help="dx = L0/8 to L0/32, max_time 10 s"
    )
    parser.add_argument(
        "--max-time", type=float, default=None, help="simulated seconds at most"
    )
    parser.add_argument(
        "--interval",
        type=float,
        default=0.05,
        help="sampling interval of the time series (s)",
    )
    args = parser.parse_args(argv)
    resolutions = (8, 16, 32) if args.quick else (8, 16, 32, 64)
    max_time = args.max_time or (10.0 if args.quick else 30.0)
    k_act, k_pass = earth_pressure_coefficients(
        INTERNAL_FRICTION_ANGLE, BED_FRICTION_ANGLE
    )
    # Compile (or load) every kernel before anything is timed.
    for method in METHODS:
        make_flow(column_grid(4, length=2.0), method).run_one_step(0.05)

    results = {
        "machine": platform.platform(),
        "numba_threads": numba.get_num_threads(),
        "column_width_m": COLUMN_WIDTH,
        "column_height_m": COLUMN_HEIGHT,
        "domain_length_m": DOMAIN_LENGTH,
        "internal_friction_angle": INTERNAL_FRICTION_ANGLE,
        "bed_friction_angle": BED_FRICTION_ANGLE,
        "k_act": float(k_act),
        "k_pass": float(k_pass),
        "max_time_s": max_time,
        "series_interval_s": args.interval,
        "cells_per_column_width": list(resolutions),
        "cases": {},
        "series": {},
        "convergence": {},
        "convergence_chunked_rerun": {},
    }
    for method in METHODS:
        results["cases"][method] = {}
        results["series"][method] = {}
        for n in resolutions:
            case = run_case(method, n, max_time)
            results["cases"][method][str(n)] = case
            results["series"][method][str(n)] = run_series(
                method, n, max_time, args.interval
            )
            r = case["roughness"]
            print(
                f"{method:24s} L0/{n:<3d} rest={case['at_rest']!s:5s} "
                f"t={case['time_s']:7.3f} s  Hmax={case['max_thickness_m']:.4f} m  "
                f"x99={case['runout_99_m']:.4f} m  "
                f"dV/V={case['volume_error']:+.1e}  "
                f"excessTV={r['excess_total_variation_m']:.2e} m  "
                f"extrema={r['local_extrema']}  "
                f"u-saw={r['velocity_checkerboard_m_per_s']:.1e} m/s  "
                f"u-extrema={r['velocity_extrema']}  "
                f"far wall={case['reached_far_wall']!s:5s}  "
                f"run {case['run_time_s']:.1f} s",
                flush=True,
            )
        results["convergence"][method] = convergence(
            [results["cases"][method][str(n)] for n in resolutions]
        )
        results["convergence_chunked_rerun"][method] = convergence(
            [
                results["series"][method][str(n)]["final"]
                | {"at_rest": results["series"][method][str(n)]["at_rest"]}
                for n in resolutions
            ]
        )
    RESULTS.mkdir(exist_ok=True)
    suffix = "_quick" if args.quick else ""
    (RESULTS / f"earth_pressure_stability{suffix}.json").write_text(dumps(results))
    plot(results, RESULTS / f"earth_pressure_stability{suffix}.png")
    for method, conv in list(results["convergence"].items()) + [
        (m + " (chunked rerun)", c)
        for m, c in results["convergence_chunked_rerun"].items()
    ]:
        parts = [f"all at rest: {conv['all_at_rest']}"]
        for key in ("max_thickness_m", "runout_99_m"):
            changes = ", ".join(f"{c:+.2e}" for c in conv[key]["changes"])
            parts.append(
                f"{key} changes [{changes}] shrinking: "
                f"{conv[key]['each_change_smaller']}"
            )
        holds = conv["criterion_holds"]
        print(f"{method}: criterion holds: {holds}; " + "; ".join(parts))


if __name__ == "__main__":
    main()
