"""Cost of debris flows in a landscape-evolution loop.

Runs the example model of :mod:`landlab_coulomb.landscape` (uplift, flow
routing, SPACE, weathering, creep; a storm every 50 years that may release
soil, run out by ``CoulombMixtureFlow`` and deposited) for 300 years in steps
of 10 years, on two valleys of 10 m cells, several times each, and reports

- the wall time per event (screening and release, runout, record and
  deposit), median over the events that released soil, and over all events;
- the share of the loop's wall time spent in the runout
  (``run_until_rest``), median over the runs;
- the wall time of one landscape step (routing, SPACE, weathering, creep);
- for one run per size with the comparison on, the wall time of Landlab's
  ``MassWastingRunout`` on the same releases, against ``CoulombMixtureFlow``'s.

Medians of several runs, because these machines are shared and noisy; the
kernels are compiled (or loaded from the numba cache) by a warm-up run that is
not counted. One numba thread (small grids: threads only wait on each other).
Writes ``benchmarks/results/landscape_loop.json`` and ``landscape_loop.png``.

Run: ``python benchmarks/landscape_loop.py [--quick]``.
"""

import argparse
import json
import platform
import statistics
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numba  # noqa: E402
import numpy as np  # noqa: E402

from landlab_coulomb.landscape import (  # noqa: E402
    DebrisFlowLandscape,
    initial_landscape,
)

RESULTS = Path(__file__).resolve().parent / "results"
DURATION = 300.0  # yr
DT = 10.0  # yr
EVENT_INTERVAL = 50.0  # yr
PARTS = ("screening", "runout", "deposit")


def one_run(shape, seed, compare=False):
    """Run the loop once; return its timings (s) and event facts."""
    grid = initial_landscape(shape=shape, seed=seed)
    model = DebrisFlowLandscape(
        grid,
        event_interval=EVENT_INTERVAL,
        compare_with_mass_wasting_runout=compare,
        keep_maps=False,
        seed=seed,
    )
    start = time.perf_counter()
    model.run(DURATION, dt=DT)
    wall = time.perf_counter() - start
    records = model.records
    parts = model.wall_times
    steps = int(round(DURATION / DT))
    loop = wall - parts["mass_wasting_runout"]
    return {
        "wall_s": wall,
        "loop_s": loop,
        "parts_s": parts,
        "landscape_step_s": parts["landscape"] / steps,
        "runout_share": parts["runout"] / loop,
        "event_wall_s": model.event_wall_times,
        "runout_wall_s": records["wall_time"].values.tolist(),
        "mwr_wall_s": (records["mwr_wall_time"].values.tolist() if compare else None),
        "released_volume_m3": records["released_volume"].values.tolist(),
        "released_cells": records["released_cells"].values.tolist(),
        "simulated_s": records["simulated_time"].values.tolist(),
        "at_rest": np.isfinite(records["time_to_rest"].values).tolist(),
        "substeps": model.flow.substep_count,
    }


def summarise(runs):
    """Medians over runs and over the events that released soil."""
    released = [
        (event, runout)
        for run in runs
        for event, runout, volume in zip(
            run["event_wall_s"],
            run["runout_wall_s"],
            run["released_volume_m3"],
            strict=True,
        )
        if volume > 0.0
    ]
    events = [event for run in runs for event in run["event_wall_s"]]
    return {
        "runs": len(runs),
        "events_per_run": len(runs[0]["event_wall_s"]),
        "events_with_release": len(released),
        "median_event_wall_s_with_release": statistics.median(e for e, _ in released)
        if released
        else None,
        "median_runout_wall_s_with_release": statistics.median(r for _, r in released)
        if released
        else None,
        "mean_event_wall_s_all_events": statistics.fmean(events),
        "median_runout_share_of_loop": statistics.median(
            run["runout_share"] for run in runs
        ),
        "runout_share_of_loop_per_run": [run["runout_share"] for run in runs],
        "median_landscape_step_s": statistics.median(
            run["landscape_step_s"] for run in runs
        ),
        "median_loop_s": statistics.median(run["loop_s"] for run in runs),
        "all_flows_at_rest": all(all(run["at_rest"]) for run in runs),
    }


def comparison(run):
    """Wall time of MassWastingRunout against CoulombMixtureFlow, per event."""
    pairs = [
        (cmf, mwr)
        for cmf, mwr, volume in zip(
            run["runout_wall_s"], run["mwr_wall_s"], run["released_volume_m3"],
            strict=True,
        )
        if volume > 0.0
    ]  # fmt: skip
    if not pairs:
        return None
    return {
        "events": len(pairs),
        "median_coulomb_mixture_flow_s": statistics.median(c for c, _ in pairs),
        "median_mass_wasting_runout_s": statistics.median(m for _, m in pairs),
        "median_ratio_mwr_over_cmf": statistics.median(m / c for c, m in pairs),
    }


def plot(results, path):
    sizes = list(results["sizes"])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    width = 0.35
    for i, name in enumerate(sizes):
        entry = results["sizes"][name]
        runs = entry["raw"]
        released = [
            (run["event_wall_s"][k], run["runout_wall_s"][k])
            for run in runs
            for k, v in enumerate(run["released_volume_m3"])
            if v > 0.0
        ]
        events = np.array([e for e, _ in released])
        runouts = np.array([r for _, r in released])
        ax1.boxplot(
            [runouts, events - runouts],
            positions=[i - width / 2, i + width / 2],
            widths=0.3,
            showfliers=True,
        )
        steps = [run["landscape_step_s"] for run in runs]
        ax2.bar(
            i,
            entry["summary"]["median_runout_share_of_loop"],
            0.5,
            color="tab:orange",
        )
        ax2.text(
            i,
            entry["summary"]["median_runout_share_of_loop"] + 0.01,
            f"LEM step {statistics.median(steps) * 1e3:.0f} ms",
            ha="center",
            fontsize=8,
        )
    ax1.set_xticks(
        [i + s for i in range(len(sizes)) for s in (-width / 2, width / 2)],
        [f"{n}\nrunout" if s < 0 else f"{n}\nrest" for n in sizes for s in (-1, 1)],
        fontsize=8,
    )
    ax1.set_ylabel("wall time per event (s)")
    ax1.set_title("Events that released soil")
    ax2.set_xticks(range(len(sizes)), sizes)
    ax2.set_ylim(0, 1)
    ax2.set_ylabel("share of the loop in run_until_rest")
    ax2.set_title(f"{DURATION:.0f} yr, a storm every {EVENT_INTERVAL:.0f} yr")
    fig.suptitle(
        "Debris flows in a landscape-evolution loop (medians of "
        f"{results['repeats']} runs, 1 numba thread)",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small grid, 2 runs")
    args = parser.parse_args(argv)
    numba.set_num_threads(1)
    sizes = {"24 x 17": (24, 17)} if args.quick else {
        "24 x 17": (24, 17),
        "48 x 33": (48, 33),
    }  # fmt: skip
    repeats = 2 if args.quick else 5
    results = {
        "description": __doc__.splitlines()[0],
        "duration_yr": DURATION,
        "dt_yr": DT,
        "event_interval_yr": EVENT_INTERVAL,
        "spacing_m": 10.0,
        "repeats": repeats,
        "numba_threads": numba.get_num_threads(),
        "machine": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "sizes": {},
    }
    one_run((12, 9), seed=0)  # warm-up: compile or load the kernels
    for name, shape in sizes.items():
        runs = [one_run(shape, seed=0) for _ in range(repeats)]
        compared = one_run(shape, seed=0, compare=True)
        results["sizes"][name] = {
            "shape": list(shape),
            "summary": summarise(runs),
            "mass_wasting_runout": comparison(compared),
            "raw": runs,
        }
        summary = results["sizes"][name]["summary"]
        print(
            f"{name}: event {summary['median_event_wall_s_with_release']:.3f} s "
            f"(runout {summary['median_runout_wall_s_with_release']:.3f} s), "
            f"runout share {summary['median_runout_share_of_loop']:.2f}, "
            f"LEM step {summary['median_landscape_step_s'] * 1e3:.1f} ms"
        )
    RESULTS.mkdir(exist_ok=True)
    with open(RESULTS / "landscape_loop.json", "w") as stream:
        json.dump(results, stream, indent=1)
    plot(results, RESULTS / "landscape_loop.png")
    print(f"wrote {RESULTS / 'landscape_loop.json'} and landscape_loop.png")


if __name__ == "__main__":
    main()
