"""Throughput of CoulombMixtureFlow: cell-updates per second and cost-follows-flow.

Measures, with the full scheme (no simplification):

1. cell-updates/s (wet cells x full SSP-RK2 steps / wall time) on a fully wet
   512 x 512 scene, at order 1 and order 2 with hydrostatic earth pressure and
   at order 2 with the default Coulomb closure, with 1 and 2 numba threads, and
   the Coulomb closure's cost per simulated second against hydrostatic;
2. the wall-time ratio of one small slide on a 2048 x 2048 DEM against the same
   slide on a 256 x 256 DEM;
3. the wall-time ratio of one valley flow on a raster at 45 degrees to the
   valley against one aligned with it (the same wet-cell count).

Only ``run_one_step`` is timed: grid construction and JIT compilation are done
before. Every figure is the median of several repeats, and the configurations
being compared are interleaved in one run, because these machines are shared and
noisy. Writes ``benchmarks/results/throughput.json`` and ``throughput.png``.

Run: ``python benchmarks/throughput.py [--quick]``.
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
from landlab import RasterModelGrid  # noqa: E402

from landlab_coulomb import CoulombMixtureFlow  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"


def wet_scene(n):
    """A fully wet n x n scene: a tilted, wavy bed under a 1-1.5 m layer."""
    grid = RasterModelGrid((n, n), xy_spacing=1.0)
    x, y = grid.x_of_node, grid.y_of_node
    bed = 0.05 * x + 2.0 * np.sin(x / 20.0) * np.cos(y / 15.0)
    centre = 0.5 * (n - 1)
    bump = np.exp(-((x - centre) ** 2 + (y - centre) ** 2) / (0.03 * n * n))
    grid.add_field("topographic__elevation", bed, at="node")
    grid.add_field("mass_flow__thickness", 1.0 + 0.5 * bump, at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    return grid


def slide_scene(n, spacing=2.0):
    """The same small slide (a 30 m radius cap on a 25 degree slope) on an n x n DEM.

    The slide is placed at the same position relative to the DEM's upper-left
    corner whatever n is, so the wet region is identical.
    """
    grid = RasterModelGrid((n, n), xy_spacing=spacing)
    x = grid.x_of_node
    y = grid.y_of_node
    top = (n - 1) * spacing
    bed = -np.tan(np.radians(25.0)) * x + 0.002 * (top - y) ** 1.0
    r = np.hypot(x - 120.0, y - (top - 120.0))
    thickness = np.where(r < 30.0, 4.0 * (1.0 - (r / 30.0) ** 2), 0.0)
    grid.add_field("topographic__elevation", bed, at="node")
    grid.add_field("mass_flow__thickness", thickness, at="node")
    return grid


def valley_scene(azimuth, length=3000.0, spacing=10.0):
    """A straight 15 degree valley ``length`` m long whose axis lies at
    ``azimuth`` degrees to the grid's x axis, with a 5 m deep release 200 m below
    its head (run with a 10 degree bed friction angle, so that it flows): the
    same flow on rasters aligned with it (0) or across it (45)."""
    a = np.radians(azimuth)
    along, across = np.array([np.cos(a), np.sin(a)]), np.array([-np.sin(a), np.cos(a)])
    margin = 200.0
    extent = np.abs(length * along) + 2.0 * margin
    extent[1] = max(extent[1], 400.0)
    shape = tuple(int(e / spacing) + 1 for e in extent[::-1])
    grid = RasterModelGrid(shape, xy_spacing=spacing)
    head = np.array([margin, margin if azimuth else 0.5 * extent[1]])
    x, y = grid.x_of_node - head[0], grid.y_of_node - head[1]
    s, n = x * along[0] + y * along[1], x * across[0] + y * across[1]
    bed = -np.tan(np.radians(15.0)) * s + 0.3 * np.abs(n)
    r = np.hypot(s - 200.0, n)
    grid.add_field("topographic__elevation", bed, at="node")
    grid.add_field(
        "mass_flow__thickness", np.where(r < 60.0, 5.0 * (1.0 - (r / 60.0) ** 2), 0.0),
        at="node",
    )  # fmt: skip
    return grid


def measure_orientation_ratio(repeats, duration):
    """Median wall time of the same valley flow for ``duration`` s with the
    raster aligned with the valley and at 45 degrees to it, per closure; and the
    wet-cell updates each made (the work a wet-cell list would do)."""
    out = {}
    for earth_pressure in ("hydrostatic", "coulomb"):
        walls = {0: [], 45: []}
        updates = {}
        for _ in range(repeats):
            for azimuth in walls:
                grid = valley_scene(azimuth)
                flow = CoulombMixtureFlow(
                    grid, bed_friction_angle=10.0, earth_pressure=earth_pressure
                )
                flow.run_one_step(0.01)  # compiled, and not timed
                wet_updates = 0
                start = time.perf_counter()
                while flow.time < duration:
                    before = flow.substep_count
                    flow.run_one_step(1.0)
                    wet = np.count_nonzero(grid.at_node["mass_flow__thickness"] > 0)
                    wet_updates += int(wet) * (flow.substep_count - before)
                walls[azimuth].append(time.perf_counter() - start)
                updates[azimuth] = wet_updates
        medians = {a: statistics.median(w) for a, w in walls.items()}
        out[earth_pressure] = {
            "median_wall_s": {str(a): m for a, m in medians.items()},
            "samples_wall_s": {str(a): w for a, w in walls.items()},
            "wet_cell_updates": {str(a): u for a, u in updates.items()},
            "ratio_45_over_aligned": medians[45] / medians[0],
            "wet_update_ratio_45_over_aligned": updates[45] / updates[0],
        }
    return {"simulated_seconds": duration, "closures": out}


def time_steps(flow, steps):
    """Wall time of `steps` calls of run_one_step with the component's own step."""
    dt = flow.calc_time_step()
    start = time.perf_counter()
    for _ in range(steps):
        flow.run_one_step(0.999 * dt)
    return time.perf_counter() - start


#: Below the bed's mean slope (0.05) with room to spare: with 5 degrees the
#: Coulomb closure's layer is held at rest within 0.5 s (transverse shear and
#: friction together), and a sub-step at rest is no measure of throughput.
BED_FRICTION_ANGLE = 1.0

# (name, earth_pressure, order): the hydrostatic closure at both orders, and the
# default Coulomb closure (k_act/pass and transverse shear) at order 2.
CONFIGURATIONS = (
    ("order1", "hydrostatic", 1),
    ("order2", "hydrostatic", 2),
    ("coulomb_order2", "coulomb", 2),
)


def measure_throughput(n, repeats, steps):
    """Median cell-updates/s per (configuration, threads), interleaved; and the
    sub-steps each configuration needs per simulated second."""
    flows = {}
    for name, earth_pressure, order in CONFIGURATIONS:
        grid = wet_scene(n)
        flow = CoulombMixtureFlow(
            grid,
            bed_friction_angle=BED_FRICTION_ANGLE,
            earth_pressure=earth_pressure,
            order=order,
        )
        flow.run_one_step(0.05)  # compile and leave the release transient
        flows[name] = (grid, flow)
    samples = {(c[0], t): [] for c in CONFIGURATIONS for t in (1, 2)}
    for _ in range(repeats):
        for (name, threads), values in samples.items():
            numba.set_num_threads(threads)
            grid, flow = flows[name]
            wet = int(
                np.count_nonzero(
                    grid.at_node["mass_flow__thickness"][grid.core_nodes] > 0
                )
            )
            before = flow.substep_count
            wall = time_steps(flow, steps)
            values.append(wet * (flow.substep_count - before) / wall)
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return {
        f"{name}_threads{t}": {
            "median_cell_updates_per_s": statistics.median(v),
            "samples": v,
            "substeps_per_simulated_s": flows[name][1].substep_count
            / flows[name][1].time,
        }
        for (name, t), v in samples.items()
    }


def measure_dem_ratio(small, large, repeats, duration):
    """Median wall time of the same slide for `duration` s on two DEM sizes.

    Each grid is built once; every repeat restores the release and makes a new
    component (neither is timed).
    """
    grids = {n: slide_scene(n) for n in (small, large)}
    releases = {n: g.at_node["mass_flow__thickness"].copy() for n, g in grids.items()}
    walls = {small: [], large: []}
    for _ in range(repeats):
        for n in (small, large):
            grid = grids[n]
            for name in list(grid.at_node):
                if name.startswith("mass_flow__") and name != "mass_flow__thickness":
                    grid.at_node.pop(name)
            grid.at_node["mass_flow__thickness"][:] = releases[n]
            flow = CoulombMixtureFlow(
                grid, bed_friction_angle=20.0, earth_pressure="hydrostatic"
            )
            start = time.perf_counter()
            flow.run_one_step(duration)
            walls[n].append(time.perf_counter() - start)
    medians = {n: statistics.median(w) for n, w in walls.items()}
    return {
        "small_dem": small,
        "large_dem": large,
        "simulated_seconds": duration,
        "median_wall_s": {str(n): m for n, m in medians.items()},
        "samples_wall_s": {str(n): w for n, w in walls.items()},
        "ratio_large_over_small": medians[large] / medians[small],
    }


def plot(results, path):
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    labels = list(results["throughput"])
    values = [
        results["throughput"][k]["median_cell_updates_per_s"] / 1e6 for k in labels
    ]
    left.bar(labels, values, color=["#8da0cb", "#66c2a5"] * (len(labels) // 2))
    left.axhline(4.0, color="k", ls="--", lw=1, label="target, order 2, 1 thread")
    left.axhspan(
        1.0, 1.7, color="tab:red", alpha=0.15, label="D-Claw order 2 (1 thread)"
    )
    left.set_ylabel("M cell-updates / s (median)")
    left.set_title(f"Fully wet {results['grid']}x{results['grid']} scene")
    left.tick_params(axis="x", rotation=30)
    left.legend(fontsize=8)
    dem = results["dem_ratio"]
    sizes = [dem["small_dem"], dem["large_dem"]]
    walls = [dem["median_wall_s"][str(n)] for n in sizes]
    right.bar([f"{n}x{n}" for n in sizes], walls, color="#fc8d62")
    right.set_ylabel("wall time of the same slide (s, median)")
    right.set_title(
        f"Cost follows the flow (1 thread): ratio {dem['ratio_large_over_small']:.2f}"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes, few repeats")
    args = parser.parse_args(argv)
    if args.quick:
        n, repeats, steps, small, large, duration = 128, 3, 3, 128, 512, 2.0
        valley_duration = 10.0
    else:
        n, repeats, steps, small, large, duration = 512, 5, 10, 256, 2048, 10.0
        valley_duration = 60.0
    results = {
        "machine": platform.platform(),
        "processor": platform.processor(),
        "numba_threads_available": numba.config.NUMBA_NUM_THREADS,
        "grid": n,
        "throughput": measure_throughput(n, repeats, steps),
    }
    for threads in (1, 2):
        numba.set_num_threads(threads)
        results[f"dem_ratio_threads{threads}"] = measure_dem_ratio(
            small, large, repeats, duration
        )
    numba.set_num_threads(1)
    results["orientation"] = measure_orientation_ratio(repeats, valley_duration)
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    results["dem_ratio"] = results["dem_ratio_threads1"]
    t = results["throughput"]
    results["two_over_one_thread_order2"] = (
        t["order2_threads2"]["median_cell_updates_per_s"]
        / t["order2_threads1"]["median_cell_updates_per_s"]
    )
    # Cost of the Coulomb closure against hydrostatic, per sub-step and per
    # simulated second (measured when the wave speed of the step had k_pass; it
    # now has max(1, k_act), docs/decisions/wave-speed-of-the-explicit-stress.md).
    for threads in (1, 2):
        coulomb = t[f"coulomb_order2_threads{threads}"]
        plain = t[f"order2_threads{threads}"]
        per_step = (
            plain["median_cell_updates_per_s"] / coulomb["median_cell_updates_per_s"]
        )
        steps = coulomb["substeps_per_simulated_s"] / plain["substeps_per_simulated_s"]
        results[f"coulomb_cost_threads{threads}"] = {
            "per_substep": per_step,
            "substeps": steps,
            "per_simulated_second": per_step * steps,
        }
    RESULTS.mkdir(exist_ok=True)
    suffix = "_quick" if args.quick else ""
    (RESULTS / f"throughput{suffix}.json").write_text(json.dumps(results, indent=2))
    plot(results, RESULTS / f"throughput{suffix}.png")
    for key, value in t.items():
        print(f"{key}: {value['median_cell_updates_per_s'] / 1e6:.2f} M cell-updates/s")
    print(
        f"2 threads / 1 thread (order 2): {results['two_over_one_thread_order2']:.2f}"
    )
    for threads in (1, 2):
        cost = results[f"coulomb_cost_threads{threads}"]
        print(
            f"coulomb / hydrostatic, {threads} thread(s): {cost['per_substep']:.2f} "
            f"per sub-step x {cost['substeps']:.2f} sub-steps = "
            f"{cost['per_simulated_second']:.2f} per simulated second"
        )
    for closure, value in results["orientation"]["closures"].items():
        print(
            f"valley at 45 degrees / aligned, {closure}, 1 thread: "
            f"{value['ratio_45_over_aligned']:.2f} (wet-cell updates "
            f"{value['wet_update_ratio_45_over_aligned']:.2f})"
        )
    for threads in (1, 2):
        ratio = results[f"dem_ratio_threads{threads}"]["ratio_large_over_small"]
        print(
            f"DEM {large}^2 / {small}^2 wall-time ratio, {threads} thread(s): "
            f"{ratio:.2f}"
        )


if __name__ == "__main__":
    main()
