"""What each term costs, and what dropping it changes, on the two bundled scenes.

For the synthetic valley of ``landlab-coulomb demo`` and the 2021 Mount St.
Helens debris flow of ``landlab-coulomb msh2021``, each with its command's
defaults (``cli.DEMO_DEFAULTS``, ``cli.MSH2021_DEFAULTS``), runs the scene with
every term the defaults use, then with one term changed:

- ``curvature=False`` (the centripetal normal stress of (31b));
- ``order=1`` (first-order reconstruction);
- ``earth_pressure="hydrostatic"`` (k = 1: no (24)/(25), no (30));
- drainage (63) toggled: ``hydraulic_diffusivity=0`` where the defaults
  drain, 1e-5 m2/s where they do not;
- with a pore-fluid viscosity of 0.01 Pa s, ``lateral_viscous_stress`` on
  and off, against the defaults' mu = 0 (the basal drag and the lateral
  viscous stress of (39)).

Each variant is run ``--repeats`` times (median wall time, one numba thread,
kernels compiled by a warm-up that is not counted) to rest or the command's
``max_time``. It reports the wall time relative to the defaults' (measured in
the same process, one after the other), the sub-steps, the runout from the
per-event record, the deposit's footprint (cells left thicker than 0.1 m) and
its overlap with the defaults' (Jaccard index), the time to rest and the
largest speed. ``scaling.advise`` is evaluated for each scene, and its
verdicts are written beside the measured effect of the terms they judge.

Writes ``benchmarks/results/term_costs.json`` and ``term_costs.png``.

Run: ``python benchmarks/term_costs.py [--repeats 3]``.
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
from msh2021_sensitivity import json_ready

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb.cli import DEMO_DEFAULTS, MSH2021_DEFAULTS
from landlab_coulomb.scaling import advise
from landlab_coulomb.scenes import msh2021, synthetic_valley
from landlab_coulomb.scoring import flow_event_record

RESULTS = Path(__file__).resolve().parent / "results"
FOOTPRINT = 0.1  # m
#: D (m2/s) for the drainage of a scene whose defaults have none: the middle
#: of the paper's 1e-7 to 1e-3 for debris of sand and gravel.
DRAINAGE = 1e-5

SCENES = {
    "demo": (synthetic_valley, DEMO_DEFAULTS),
    "msh2021": (msh2021, MSH2021_DEFAULTS),
}

VARIANTS = (
    ("defaults", {}),
    ("curvature off", {"curvature": False}),
    ("order 1", {"order": 1}),
    ("hydrostatic closure", {"earth_pressure": "hydrostatic"}),
    ("drainage toggled", None),
    ("mu 0.01 Pa s", {"fluid_viscosity": 0.01}),
    (
        "mu 0.01 Pa s, no lateral viscous stress",
        {"fluid_viscosity": 0.01, "lateral_viscous_stress": False},
    ),
)


def run(scene, changes):
    """One run of ``scene`` with ``changes``: its record, wall time, sub-steps
    and final thickness."""
    build, defaults = SCENES[scene]
    grid = build()
    parameters = {k: v for k, v in defaults.items() if k != "max_time"}
    parameters.update(changes)
    release = grid.at_node["mass_flow__thickness"].copy()
    surface = grid.at_node["topographic__elevation"] + release
    start = time.perf_counter()
    flow = CoulombMixtureFlow(grid, **parameters)
    elapsed = flow.run_until_rest(defaults["max_time"])
    wall = time.perf_counter() - start
    record = flow_event_record(
        flow, release, surface, elapsed if flow.is_at_rest else None, flow.time,
        threshold=FOOTPRINT, outflow_volume=flow.outflow_volume, wall_time=wall,
    )  # fmt: skip
    final = grid.at_node["mass_flow__thickness"].copy()
    return record, wall, flow.substep_count, final, release


def scene_advice(scene, release):
    """``advise`` for the scene: its largest release thickness, its runout
    length scale, a saturated debris of sand and gravel (the component's
    density), the defaults' kappa and D, and mu = 0.01 Pa s (muddy water)."""
    _, defaults = SCENES[scene]
    length = {"demo": 1600.0, "msh2021": 780.0}[scene]
    diffusivity = defaults["hydraulic_diffusivity"] or DRAINAGE
    adv = advise(
        float(release.max()), length, 2700.0, 1000.0, 0.6, 0.01,
        hydraulic_diffusivity=diffusivity, mixture_density=2000.0,
        pore_pressure_ratio=defaults["pore_pressure_ratio"],
    )  # fmt: skip
    return {"verdicts": adv.verdicts, "settings": adv.settings, "numbers": adv.numbers}


def measure(scene, repeats):
    _, defaults = SCENES[scene]
    run(scene, {})  # compile or load the kernels; not counted
    rows = []
    reference = None
    for name, changes in VARIANTS:
        if changes is None:
            # D = 0 where the defaults drain, the paper's middle value where not.
            drains = defaults["hydraulic_diffusivity"] > 0.0
            name = "no drainage" if drains else f"drainage, D = {DRAINAGE:g} m2/s"
            changes = {"hydraulic_diffusivity": 0.0 if drains else DRAINAGE}
        walls = []
        for _ in range(repeats):
            record, wall, substeps, final, release = run(scene, changes)
            walls.append(wall)
        footprint = final > FOOTPRINT
        if reference is None:
            reference = footprint
        union = np.count_nonzero(footprint | reference)
        rows.append(
            {
                "variant": name,
                "changes": changes,
                "wall_time_median": statistics.median(walls),
                "wall_time_per_substep": statistics.median(walls) / substeps,
                "wall_times": walls,
                "substeps": substeps,
                "runout_length": record["runout_length"],
                "time_to_rest": record["time_to_rest"],
                "max_speed": record["max_speed"],
                "footprint_cells": int(np.count_nonzero(footprint)),
                "footprint_overlap": (
                    np.count_nonzero(footprint & reference) / union if union else 1.0
                ),
            }
        )
        base = rows[0]
        row = rows[-1]
        rest = row["time_to_rest"]
        cost = row["wall_time_median"] / base["wall_time_median"]
        per_step = row["wall_time_per_substep"] / base["wall_time_per_substep"]
        print(
            f"{scene:>8} {name:<40} cost {cost:5.2f}x ({per_step:4.2f}x per sub-step) "
            f"({row['wall_time_median']:.1f} s, {substeps} sub-steps), runout "
            f"{row['runout_length']:.0f} m, footprint {row['footprint_cells']} cells "
            f"(overlap {row['footprint_overlap']:.2f}), "
            + (f"rest {rest:.0f} s" if math.isfinite(rest) else "not at rest")
            + f", max speed {row['max_speed']:.1f} m/s",
            flush=True,
        )
    return {"rows": rows, "advice": scene_advice(scene, release)}


def plot(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(results), figsize=(6.5 * len(results), 4.2))
    for ax, (scene, result) in zip(axes, results.items(), strict=True):
        rows = result["rows"]
        base = rows[0]
        names = [r["variant"] for r in rows]
        cost = [r["wall_time_median"] / base["wall_time_median"] for r in rows]
        change = [
            100.0 * (r["runout_length"] / base["runout_length"] - 1.0) for r in rows
        ]
        y = np.arange(len(rows))
        ax.barh(
            y - 0.2, cost, height=0.4, color="tab:blue", label="wall time / defaults"
        )
        twin = ax.twiny()
        twin.barh(
            y + 0.2, change, height=0.4, color="tab:red", label="runout change, %"
        )
        ax.set_yticks(y, names)
        ax.invert_yaxis()
        ax.set_xlabel("wall time relative to the defaults (blue)")
        twin.set_xlabel("runout change from the defaults, % (red)")
        ax.set_title(scene, loc="left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    numba.set_num_threads(1)
    RESULTS.mkdir(exist_ok=True)
    results = {scene: measure(scene, args.repeats) for scene in SCENES}
    out = {
        "command": f"python benchmarks/term_costs.py --repeats {args.repeats}",
        "machine": platform.processor() or platform.machine(),
        "numba_threads": numba.get_num_threads(),
        "footprint_threshold": FOOTPRINT,
        "scenes": results,
    }
    (RESULTS / "term_costs.json").write_text(json.dumps(json_ready(out), indent=1))
    plot(results, RESULTS / "term_costs.png")
    print(f"wrote {RESULTS / 'term_costs.json'} and .png")


if __name__ == "__main__":
    main()
