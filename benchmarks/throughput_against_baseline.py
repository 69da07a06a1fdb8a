"""Throughput of this checkout against a frozen copy of the package, side by side.

The copy is imported under another name (``--baseline DIR`` holds a package
folder ``landlab_coulomb_old``, e.g. made with ``git worktree add`` of the
baseline commit and a renamed copy of its ``landlab_coulomb``), so that both
run in one process, interleaved, on the same fully wet scene of
``throughput.py``. Prints the median cell-updates/s of each and their ratio.

Run: ``python benchmarks/throughput_against_baseline.py --baseline DIR``.
"""

import argparse
import importlib
import statistics
import sys
from pathlib import Path

import numba
import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import throughput  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", required=True, type=Path)
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--steps", type=int, default=5)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    args = parser.parse_args(argv)
    sys.path.insert(0, str(args.baseline))
    packages = {
        "baseline": importlib.import_module("landlab_coulomb_old"),
        "this": importlib.import_module("landlab_coulomb"),
    }
    flows = {}
    for name, package in packages.items():
        for closure in ("hydrostatic", "coulomb"):
            grid = throughput.wet_scene(args.size)
            flow = package.CoulombMixtureFlow(
                grid, bed_friction_angle=5.0, earth_pressure=closure, order=2
            )
            flow.run_one_step(0.05)
            flows[name, closure] = (grid, flow)
    samples = {(k, t): [] for k in flows for t in args.threads}
    for _ in range(args.repeats):
        for (key, threads), values in samples.items():
            numba.set_num_threads(threads)
            grid, flow = flows[key]
            wet = int(np.count_nonzero(grid.at_node["mass_flow__thickness"] > 0))
            before = flow.substep_count
            wall = throughput.time_steps(flow, args.steps)
            values.append(wet * (flow.substep_count - before) / wall)
    for closure in ("hydrostatic", "coulomb"):
        for threads in args.threads:
            old = statistics.median(samples[("baseline", closure), threads])
            new = statistics.median(samples[("this", closure), threads])
            # A flow that came to rest takes no sub-steps and has no throughput.
            ratio = f"{new / old:.3f}" if old > 0.0 else "none (baseline at rest)"
            print(
                f"{closure:12s} {threads} thread(s): baseline {old / 1e6:.3f} M/s, "
                f"this {new / 1e6:.3f} M/s, ratio {ratio}"
            )


if __name__ == "__main__":
    main()
