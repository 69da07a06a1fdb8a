"""Sensitivity of the msh2021 runout and score to the inputs, one at a time.

Runs the bundled 2021 Mount St. Helens debris flow (:func:`landlab_coulomb.
scenes.msh2021`) with the defaults of ``landlab-coulomb msh2021``
(:data:`landlab_coulomb.cli.MSH2021_DEFAULTS`), then again with one input
changed at a time: the bed friction angle, the initial pore-pressure ratio
kappa, the hydraulic diffusivity D, the pore-fluid viscosity mu and the basal
rheology (Voellmy's turbulent term). Each run is scored against the observed
DEM of Difference by the package's scorer (:func:`landlab_coulomb.scoring.
score_change_maps`, core nodes, one threshold for every map) and recorded with
the per-event schema (:func:`landlab_coulomb.scoring.flow_event_record`);
Landlab's ``MassWastingRunout`` with its tutorial parameters is scored once,
by the same rule, as the reference line.

Writes ``benchmarks/results/msh2021_sensitivity.json`` (every record, the
wall time of each run, the machine) and ``msh2021_sensitivity.png`` (threat
score and runout against each input). One numba thread per run; ``--jobs``
runs that many at once (wall times are then measured side by side).

Run: ``python benchmarks/msh2021_sensitivity.py [--jobs 2] [--max-time 1200]``.
"""

import argparse
import json
import math
import multiprocessing
import os
import platform
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).resolve().parent / "results"
THRESHOLD = 0.1  # m, in every map

#: One input changed at a time from the command's defaults.
VARIATIONS = (
    ("bed_friction_angle", (25.0, 35.0)),
    ("pore_pressure_ratio", (0.55, 0.6, 0.7)),
    ("hydraulic_diffusivity", (0.0, 1e-6, 1e-4, 1e-3)),
    ("fluid_viscosity", (0.001, 0.01, 0.1)),
    ("basal_rheology", ("voellmy",)),
)

UNITS = {
    "bed_friction_angle": "deg",
    "pore_pressure_ratio": "",
    "hydraulic_diffusivity": "m2/s",
    "fluid_viscosity": "Pa s",
    "basal_rheology": "",
}


def _one_thread():
    os.environ["NUMBA_NUM_THREADS"] = "1"


def one_run(parameters, max_time):
    """Run msh2021 with ``parameters``; return its record, its score and what
    is still moving at the end (cells, m3, m/s)."""
    from landlab_coulomb import CoulombMixtureFlow
    from landlab_coulomb.cli import run_to_rest
    from landlab_coulomb.scenes import msh2021
    from landlab_coulomb.scoring import flow_event_record, score_change_maps

    grid = msh2021()
    release = grid.at_node["mass_flow__thickness"].copy()
    surface = grid.at_node["topographic__elevation"] + release
    start = time.perf_counter()
    flow = CoulombMixtureFlow(grid, **parameters)
    rest = run_to_rest(flow, max_time, chunk=max_time)
    wall = time.perf_counter() - start
    record = flow_event_record(
        flow, release, surface, rest, flow.time, threshold=THRESHOLD,
        outflow_volume=flow.outflow_volume, wall_time=wall,
    )  # fmt: skip
    at_node = grid.at_node
    speed = np.hypot(at_node["mass_flow__x_velocity"], at_node["mass_flow__y_velocity"])
    moving = speed > 0.0
    still_moving = {
        "cells": int(moving.sum()),
        "volume": float(at_node["mass_flow__thickness"][moving].sum())
        * grid.dx
        * grid.dy,
        "largest_speed": float(speed.max()),
    }
    score = score_change_maps(
        grid.at_node["mass_flow__thickness"] - release,
        grid.at_node["observed__elevation_change"],
        grid, threshold=THRESHOLD, source=release > 0.0, elevation=surface,
    )  # fmt: skip
    return {
        "parameters": parameters,
        "record": record,
        "score": score.as_dict(),
        "still_moving": still_moving,
    }


def mass_wasting_runout_score():
    """``MassWastingRunout``'s score by the same rule (tutorial parameters)."""
    from landlab_coulomb.scenes import msh2021
    from landlab_coulomb.scoring import run_mass_wasting_runout, score_change_maps

    grid = msh2021()
    release = grid.at_node["mass_flow__thickness"].copy()
    surface = grid.at_node["topographic__elevation"] + release
    start = time.perf_counter()
    change = run_mass_wasting_runout(grid, release, surface)[0]
    wall = time.perf_counter() - start
    score = score_change_maps(
        change, grid.at_node["observed__elevation_change"], grid,
        threshold=THRESHOLD, source=release > 0.0, elevation=surface,
    )  # fmt: skip
    return {"score": score.as_dict(), "wall_time": wall}


def json_ready(value):
    """``value`` with NaN (not at rest, not defined) written as null and
    numpy booleans as booleans."""
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, list):
        return [json_ready(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def cases():
    """``(input, value, parameters)``: the defaults first, then each change."""
    from landlab_coulomb.cli import MSH2021_DEFAULTS

    base = {k: v for k, v in MSH2021_DEFAULTS.items() if k != "max_time"}
    yield "defaults", None, dict(base)
    for name, values in VARIATIONS:
        for value in values:
            if value != base.get(name):
                yield name, value, {**base, name: value}


def plot(results, reference, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    base = results[0]
    fig, axes = plt.subplots(1, len(VARIATIONS), figsize=(3.2 * len(VARIATIONS), 3.4))
    for ax, (name, _) in zip(axes, VARIATIONS, strict=True):
        rows = [r for r in results if r["input"] == name]
        rows.append({**base, "value": base["parameters"][name]})
        categorical = isinstance(rows[0]["value"], str)
        rows.sort(key=lambda r: str(r["value"]) if categorical else r["value"])
        labels = [str(r["value"]) for r in rows]
        x = range(len(rows)) if categorical else [r["value"] for r in rows]
        ts = [r["score"]["threat_score"] for r in rows]
        runout = [r["score"]["modelled_runout"] for r in rows]
        ax.plot(x, ts, "o-", color="tab:blue")
        ax.axhline(reference["score"]["threat_score"], color="tab:blue", ls=":")
        ax.set_ylim(0.0, 0.8)
        ax.set_xlabel(f"{name} ({UNITS[name]})" if UNITS[name] else name)
        if categorical:
            ax.set_xticks(list(x), labels)
        elif name in ("hydraulic_diffusivity", "fluid_viscosity"):
            ax.set_xscale("symlog", linthresh=min(v for v in x if v > 0))
        twin = ax.twinx()
        twin.plot(x, runout, "s--", color="tab:red")
        twin.axhline(base["score"]["observed_runout"], color="tab:red", ls=":")
        twin.set_ylim(0.0, 1200.0)
        if ax is axes[0]:
            ax.set_ylabel("threat score (blue; dotted: MassWastingRunout)")
        if ax is axes[-1]:
            twin.set_ylabel("runout, m (red; dotted: observed)")
    fig.suptitle(
        "msh2021, one input at a time from the command's defaults, "
        f"|change| > {THRESHOLD:g} m"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=1, help="runs at once")
    parser.add_argument(
        "--max-time", type=float, default=1200.0, help="most simulated s per run"
    )
    args = parser.parse_args(argv)
    RESULTS.mkdir(exist_ok=True)
    todo = list(cases())
    reference = mass_wasting_runout_score()
    # Spawned, not forked: a fork of a process whose numba threads have
    # started can deadlock.
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(
        max_workers=args.jobs, mp_context=context, initializer=_one_thread
    ) as pool:
        futures = [pool.submit(one_run, p, args.max_time) for _, _, p in todo]
        results = []
        for (name, value, _), future in zip(todo, futures, strict=True):
            result = {"input": name, "value": value, **future.result()}
            results.append(result)
            record, score = result["record"], result["score"]
            rest = record["time_to_rest"]
            print(
                f"{name:>22} {value!s:>8}: threat {score['threat_score']:.3f}, "
                f"runout {score['modelled_runout']:.0f} m, "
                + (
                    f"rest {rest:.0f} s"
                    if math.isfinite(rest)
                    else "not at rest: {cells} cells, {volume:.3g} m3 at up to "
                    "{largest_speed:.2g} m/s".format(**result["still_moving"])
                )
                + f", max speed {record['max_speed']:.1f} m/s, "
                f"wall {record['wall_time']:.0f} s",
                flush=True,
            )
    out = {
        "command": "python benchmarks/msh2021_sensitivity.py "
        f"--jobs {args.jobs} --max-time {args.max_time:g}",
        "machine": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "threshold": THRESHOLD,
        "max_time": args.max_time,
        "mass_wasting_runout": reference,
        "runs": results,
    }
    (RESULTS / "msh2021_sensitivity.json").write_text(
        json.dumps(json_ready(out), indent=1)
    )
    plot(results, reference, RESULTS / "msh2021_sensitivity.png")
    print(f"wrote {RESULTS / 'msh2021_sensitivity.json'} and .png")


if __name__ == "__main__":
    main()
