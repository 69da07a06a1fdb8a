"""Cold compilation time of the numba kernels, per kernel.

Runs one small scene of each closure in a fresh process with an empty numba
cache (``NUMBA_CACHE_DIR`` set to a new temporary folder) and records every
compilation's wall time with numba's event API. Writes
``benchmarks/results/compile_time.json``. Run: ``python benchmarks/compile_time.py``.
"""

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"

_CHILD = """
import json, time
import numpy as np
from numba.core import event

times = {}
starts = {}


class Listener(event.Listener):
    def on_start(self, ev):
        starts[id(ev.data["dispatcher"]), str(ev.data["args"])] = time.perf_counter()

    def on_end(self, ev):
        d = ev.data["dispatcher"]
        start = starts.pop((id(d), str(ev.data["args"])), None)
        if start is not None and d.py_func.__module__.startswith("landlab_coulomb"):
            name = d.py_func.__module__ + "." + d.py_func.__qualname__
            times[name] = times.get(name, 0.0) + time.perf_counter() - start


event.register("numba:compile", Listener())
from landlab import RasterModelGrid
from landlab_coulomb import CoulombMixtureFlow

start = time.perf_counter()
for closure in ("coulomb", "hydrostatic"):
    grid = RasterModelGrid((12, 10), xy_spacing=1.0)
    grid.add_field("topographic__elevation", 0.3 * grid.y_of_node, at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[np.hypot(grid.x_of_node - 5, grid.y_of_node - 6) < 3] = 1.0
    CoulombMixtureFlow(
        grid, earth_pressure=closure, hydraulic_diffusivity=1e-3,
        pore_pressure_ratio=0.4, fluid_viscosity=0.01,
    ).run_one_step(0.2)
print(json.dumps({"total_s": time.perf_counter() - start, "kernels_s": times}))
"""


def main():
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        out = subprocess.run(
            [sys.executable, "-c", _CHILD],
            check=True, capture_output=True, text=True, env=env,
        )  # fmt: skip
    result = json.loads(out.stdout.splitlines()[-1])
    # Nested compilations are counted in their callers too: the largest first.
    result["kernels_s"] = dict(
        sorted(result["kernels_s"].items(), key=lambda item: -item[1])
    )
    print(json.dumps(result, indent=1))
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "compile_time.json").write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
