"""Bit-for-bit regression baseline of the solver on the bundled and benchmark scenes.

A restructuring of the solver must not change a single bit of its results. This
script runs a fixed set of scenes (the demo valley and msh2021 as the command
line runs them, the throughput benchmark's scenes, the column collapse of the
stability study with each lateral-stress closure, and two rough scenes with
every term on: looped, open and closed boundaries, pore-pressure transport both
ways, drainage by the series and the first term, viscosity, drag, order 1 and
2) and records a SHA-256 digest of every node field and of the counters.

Run: ``python benchmarks/regression_baseline.py --freeze`` writes
``benchmarks/results/regression_baseline.json``; ``--check`` runs the scenes
again and exits non-zero if any digest differs, naming the scene and field.
"""

import argparse
import hashlib
import json
import sys
from pathlib import Path

import numba
import numpy as np
from landlab import RasterModelGrid

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import earth_pressure_stability as stability  # noqa: E402
import throughput  # noqa: E402

from landlab_coulomb import CoulombMixtureFlow, cli  # noqa: E402
from landlab_coulomb.scenes import find_data_dir, msh2021, synthetic_valley  # noqa: E402

RESULTS = HERE / "results" / "regression_baseline.json"


def _digest(array):
    return hashlib.sha256(np.ascontiguousarray(array).tobytes()).hexdigest()[:32]


def record(grid, flow):
    """Digests of every node field and the component's counters."""
    out = {f"field:{name}": _digest(grid.at_node[name]) for name in grid.at_node}
    for name in (
        "time",
        "outflow_volume",
        "volume",
        "substep_count",
        "redone_step_count",
        "pore_pressure_clip_count",
        "unsettled_projection_count",
        "is_at_rest",
    ):
        value = getattr(flow, name)
        out[name] = float(value).hex() if isinstance(value, float) else repr(value)
    return out


def _cli_scene(grid, defaults, max_time):
    flow = CoulombMixtureFlow(
        grid,
        bed_friction_angle=defaults["bed_friction_angle"],
        pore_pressure_ratio=defaults["pore_pressure_ratio"],
        dry_thickness=defaults["dry_thickness"],
        pore_pressure_transport=defaults["pore_pressure_transport"],
        internal_friction_angle=defaults["internal_friction_angle"],
        earth_pressure=defaults["earth_pressure"],
        order=2,
    )
    cli.run_to_rest(flow, max_time, chunk=2.0)
    return record(grid, flow)


def scene_demo():
    return _cli_scene(synthetic_valley(), cli.DEMO_DEFAULTS, 600.0)


def scene_msh2021():
    return _cli_scene(msh2021(find_data_dir()), cli.MSH2021_DEFAULTS, 600.0)


def scene_throughput(name, earth_pressure, order):
    grid = throughput.wet_scene(64)
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=5.0, earth_pressure=earth_pressure, order=order
    )
    flow.run_one_step(0.05)
    throughput.time_steps(flow, 10)
    return record(grid, flow)


def scene_slide(earth_pressure):
    grid = throughput.slide_scene(128)
    flow = CoulombMixtureFlow(grid, earth_pressure=earth_pressure)
    flow.run_one_step(10.0)
    return record(grid, flow)


def scene_column(method):
    grid = stability.column_grid(16)
    flow = stability.make_flow(grid, method)
    flow.run_until_rest(2.0)
    return record(grid, flow)


def _rough_grid(shape, boundaries, seed):
    rng = np.random.default_rng(seed)
    grid = RasterModelGrid(shape, xy_spacing=2.0)
    boundaries(grid)
    x, y = grid.x_of_node, grid.y_of_node
    noise = rng.standard_normal(grid.number_of_nodes).reshape(shape)
    for _ in range(3):
        noise = (
            noise
            + np.roll(noise, 1, 0)
            + np.roll(noise, -1, 0)
            + np.roll(noise, 1, 1)
            + np.roll(noise, -1, 1)
        ) / 5.0
    bed = 0.3 * np.sin(x / 6.0) * np.cos(y / 5.0) + noise.reshape(-1)
    grid.add_field("topographic__elevation", bed, at="node")
    r = np.hypot(x - x.mean(), y - y.mean())
    grid.add_field("mass_flow__thickness", np.maximum(3.0 - r / 4.0, 0.0), at="node")
    return grid


def scene_everything(variant):
    if variant == "looped":
        grid = _rough_grid((24, 28), lambda g: g.set_looped_boundaries(True, True), 1)
        # Pore pressure on a looped grid is read from the bed before the bed
        # is set (the reliability issue's item 1), so it is not reproducible:
        # this scene has none.
        options = dict(fluid_viscosity=0.05, order=2)
    else:

        def edges(g):
            g.set_closed_boundaries_at_grid_edges(True, False, True, False)
            g.status_at_node[g.nodes_at_right_edge] = g.BC_NODE_IS_FIXED_GRADIENT

        grid = _rough_grid((22, 30), edges, 2)
        grid.at_node["topographic__elevation"] -= 0.3 * grid.x_of_node
        options = dict(
            pore_pressure_ratio=0.4,
            hydraulic_diffusivity=1e-4,
            fluid_viscosity=0.2,
            pore_pressure_diffusion="first_term",
            pore_pressure_transport="pressure",
            order=1 if variant == "open_order1" else 2,
        )
    out = {}
    for earth_pressure in ("coulomb", "hydrostatic"):
        local = RasterModelGrid(grid.shape, xy_spacing=2.0)
        local.status_at_node[:] = grid.status_at_node
        for name in ("topographic__elevation", "mass_flow__thickness"):
            local.add_field(name, grid.at_node[name].copy(), at="node")
        flow = CoulombMixtureFlow(
            local, bed_friction_angle=25.0, earth_pressure=earth_pressure, **options
        )
        flow.run_one_step(3.0)
        flow.run_until_rest(2.0)
        for key, value in record(local, flow).items():
            out[f"{earth_pressure}:{key}"] = value
    return out


SCENES = {
    "demo": scene_demo,
    "msh2021": scene_msh2021,
    **{
        f"throughput_{name}": (lambda c=c: scene_throughput(*c))
        for c in throughput.CONFIGURATIONS
        for name in [c[0]]
    },
    "slide_coulomb": lambda: scene_slide("coulomb"),
    "slide_hydrostatic": lambda: scene_slide("hydrostatic"),
    **{
        f"column_{method}": (lambda m=method: scene_column(m))
        for method in stability.METHODS
    },
    "everything_looped": lambda: scene_everything("looped"),
    "everything_open": lambda: scene_everything("open"),
    "everything_open_order1": lambda: scene_everything("open_order1"),
}


def run_all(names):
    numba.set_num_threads(1)
    return {name: SCENES[name]() for name in names}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--freeze", action="store_true", help="write the baseline")
    mode.add_argument("--check", action="store_true", help="compare with it")
    parser.add_argument("--scene", action="append", choices=sorted(SCENES))
    args = parser.parse_args(argv)
    names = args.scene or list(SCENES)
    results = run_all(names)
    if args.freeze:
        frozen = json.loads(RESULTS.read_text()) if RESULTS.exists() else {}
        frozen.update(results)
        RESULTS.write_text(json.dumps(frozen, indent=1, sort_keys=True) + "\n")
        print(f"wrote {RESULTS} ({len(results)} scenes)")
        return 0
    frozen = json.loads(RESULTS.read_text())
    failures = 0
    for name, values in results.items():
        differing = [k for k, v in values.items() if frozen[name].get(k) != v]
        missing = sorted(set(frozen[name]) - set(values))
        status = "identical" if not (differing or missing) else "DIFFERS"
        print(f"{name:32s} {status} {' '.join(differing + missing)}")
        failures += bool(differing or missing)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
