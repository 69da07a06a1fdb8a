"""Memory per raster cell of CoulombMixtureFlow: the growth of peak resident
memory through construction and one step on a fully wet n x n scene, over the
number of cells. The grid and its input fields are built (and touched) before
the baseline is read, so the figure is the component's own; also the bytes of
the arrays the component and its stepper hold, beyond the grid's fields.

Each closure runs in its own process (peak RSS only grows). Writes
``benchmarks/results/memory.json``. Run: ``python benchmarks/memory.py [n]``;
``--package DIR`` measures another copy of the package (e.g. an older commit
checked out in DIR) side by side.
"""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"

_CHILD = """
import resource, sys
import numpy as np
from landlab import RasterModelGrid
from landlab_coulomb import CoulombMixtureFlow
n, closure = int(sys.argv[1]), sys.argv[2]
def peak():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024.0
grid = RasterModelGrid((8, 8))
grid.add_zeros("topographic__elevation", at="node")
grid.add_ones("mass_flow__thickness", at="node")
CoulombMixtureFlow(grid, earth_pressure=closure).run_one_step(0.01)  # compiled
grid = RasterModelGrid((n, n))
x = grid.x_of_node
grid.add_field("topographic__elevation", 0.05 * x + np.sin(x / 20.0), at="node")
grid.add_field("mass_flow__thickness", 1.0 + 0.5 * np.cos(x / 30.0), at="node")
grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
grid.core_nodes, grid.boundary_nodes, grid.status_at_node.sum()
base = peak()
flow = CoulombMixtureFlow(
    grid, earth_pressure=closure, pore_pressure_ratio=0.3, hydraulic_diffusivity=1e-3
)
flow.run_one_step(flow.calc_time_step())
growth = (peak() - base) / (n * n)
seen = set()
def allocated(obj):
    if isinstance(obj, np.ndarray):
        owner = obj if obj.base is None else obj.base
        if id(owner) in seen or owner.strides == (0,) * owner.ndim:
            return 0
        seen.add(id(owner))
        return owner.nbytes
    return sum(allocated(item) for item in obj) if isinstance(obj, tuple) else 0
for name in grid.at_node:
    allocated(grid.at_node[name])
arrays = sum(allocated(v) for o in (flow, flow._stepper) for v in vars(o).values())
print(growth, arrays / (n * n))
"""


def measure(n, closure, package=None):
    env = dict(os.environ)
    if package:
        env["PYTHONPATH"] = str(package)
    out = subprocess.run(
        [sys.executable, "-c", _CHILD, str(n), closure],
        check=True, capture_output=True, text=True, env=env,
        cwd=package,  # "-c" puts the working directory first on sys.path
    )  # fmt: skip
    growth, arrays = (float(word) for word in out.stdout.split()[-2:])
    return {"peak_rss_growth": growth, "component_arrays": arrays}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("n", nargs="?", type=int, default=1024)
    parser.add_argument("--package", help="directory holding another landlab_coulomb")
    args = parser.parse_args()
    result = {"n": args.n, "bytes_per_cell": {}}
    for closure in ("coulomb", "hydrostatic"):
        result["bytes_per_cell"][closure] = measure(args.n, closure)
        if args.package:
            result.setdefault("bytes_per_cell_other", {})[closure] = measure(
                args.n, closure, args.package
            )
    print(json.dumps(result, indent=1))
    if not args.package:
        RESULTS.mkdir(exist_ok=True)
        (RESULTS / "memory.json").write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
