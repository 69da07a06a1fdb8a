"""Thacker's bowl: error against cost, with and without the terrain metric.

Thacker's (1981) planar oscillation in a frictionless paraboloid bowl (a = 1,
h0 = 0.1, sigma = 0.5, on [-2, 2]^2; :func:`landlab_coulomb.analytic.
thacker_planar_bowl`) is an exact solution of the classical shallow-water
equations. It is run for one period at 50^2, 100^2 and 200^2 cells with the
hydrostatic closure, no friction, curvature or lateral viscosity, once with the
paper's terrain formulation (the default) and once with
``terrain_metric=False``. The error is the relative L1 error of the depth,
``sum |H - H_exact| / sum H_exact`` over the core cells; the cost is the CPU
time of the run (one numba thread, kernels compiled by a warm-up that is not
counted), median of ``--repeats``.

D-Claw's and GeoClaw's figures on the same bowl at 200^2 are shown for
reference, as the speed-against-accuracy issue gives them (measured side by side
on this machine kind by an earlier session; not re-run here, since neither is
installed): D-Claw v1.0.0 0.0297 at dry tolerance 1e-6 (59 CPU s) and 0.113 at
its shipped 1e-3; GeoClaw 0.010 at 1e-6.

Writes ``benchmarks/results/thacker_bowl.json`` and ``thacker_bowl.png``.

Run: ``python benchmarks/thacker_bowl.py [--repeats 3]``.
"""

import argparse
import json
import math
import platform
import statistics
import time
from pathlib import Path

import numba
import numpy as np

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb.analytic import G, thacker_planar_bowl
from landlab_coulomb.scenes import thacker_bowl

RESULTS = Path(__file__).resolve().parent / "results"
CELLS = (50, 100, 200)
#: The issue's reference figures at 200^2: (label, relative L1, CPU s or None).
REFERENCES = (
    ("D-Claw v1.0.0, dry tolerance 1e-6", 0.0297, 59.0),
    ("D-Claw v1.0.0, dry tolerance 1e-3", 0.113, None),
    ("GeoClaw, dry tolerance 1e-6", 0.010, None),
)


def run(cells, terrain_metric, **options):
    """One period at ``cells``^2 (``options`` go to the component, e.g.
    ``order`` and ``cfl``): (relative L1, relative volume error, CPU s,
    sub-steps, wall s)."""
    grid = thacker_bowl(cells)
    x, y = grid.x_of_node, grid.y_of_node
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=0.0, earth_pressure="hydrostatic",
        curvature=False, lateral_viscous_stress=False,
        terrain_metric=terrain_metric, **options,
    )  # fmt: skip
    volume = flow.volume
    start, wall = time.process_time(), time.perf_counter()
    flow.run_one_step(2.0 * math.pi / math.sqrt(2.0 * G * 0.1))
    cpu, wall = time.process_time() - start, time.perf_counter() - wall
    exact, *_ = thacker_planar_bowl(x, y, flow.time)
    core = grid.core_nodes
    error = np.abs(grid.at_node["mass_flow__thickness"][core] - exact[core]).sum()
    drift = abs(flow.volume + flow.outflow_volume - volume) / volume
    return error / exact[core].sum(), drift, cpu, flow.substep_count, wall


def plot(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for metric, label, color in (
        (True, "terrain formulation (default)", "tab:blue"),
        (False, "classical equations (terrain_metric=False)", "tab:red"),
    ):
        mine = [r for r in rows if r["terrain_metric"] is metric]
        ax.loglog([r["cpu_time"] for r in mine], [r["relative_l1"] for r in mine],
                  "o-", color=color, label=label)  # fmt: skip
        for r in mine:
            where = (r["cpu_time"], r["relative_l1"])
            ax.annotate(
                f"{r['cells']}²", where, textcoords="offset points", xytext=(4, 4),
                fontsize=8,
            )  # fmt: skip
    for label, error, cpu in REFERENCES:
        if cpu is None:
            ax.axhline(error, color="0.5", ls=":", lw=1)
            ax.text(ax.get_xlim()[0], error, " " + label, va="bottom", fontsize=8)
        else:
            ax.plot(cpu, error, "k^")
            ax.annotate(label, (cpu, error), textcoords="offset points",
                        xytext=(-6, -14), fontsize=8, ha="right")  # fmt: skip
    ax.set_xlabel("CPU time for one period (s, one thread)")
    ax.set_ylabel("relative L1 error of the depth")
    ax.set_title("Thacker's bowl, one period")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    numba.set_num_threads(1)
    RESULTS.mkdir(exist_ok=True)
    run(20, True)
    run(20, False)  # compile or load the kernels; not counted
    rows = []
    for cells in CELLS:
        for metric in (True, False):
            runs = [run(cells, metric) for _ in range(args.repeats)]
            error, drift, _, substeps, _ = runs[0]
            cpu = statistics.median(r[2] for r in runs)
            rows.append({
                "cells": cells, "terrain_metric": metric, "relative_l1": error,
                "volume_error": drift, "cpu_time": cpu, "substeps": substeps,
            })  # fmt: skip
            print(
                f"{cells:4d}^2 {'terrain  ' if metric else 'classical'} "
                f"L1 {error:.4f}, volume error {drift:.1e}, CPU {cpu:.2f} s, "
                f"{substeps} sub-steps",
                flush=True,
            )
    out = {
        "command": f"python benchmarks/thacker_bowl.py --repeats {args.repeats}",
        "machine": platform.processor() or platform.machine(),
        "numba_threads": numba.get_num_threads(),
        "references": [
            {"label": label, "relative_l1": error, "cpu_time": cpu}
            for label, error, cpu in REFERENCES
        ],
        "runs": rows,
    }
    (RESULTS / "thacker_bowl.json").write_text(json.dumps(out, indent=1))
    plot(rows, RESULTS / "thacker_bowl.png")
    print(f"wrote {RESULTS / 'thacker_bowl.json'} and .png")


if __name__ == "__main__":
    main()
