"""What a call of ``run_one_step`` costs beyond its sub-steps, against DEM size.

The same small slide (``throughput.slide_scene``) on a 256 x 256 and a
2048 x 2048 DEM, hydrostatic closure, one numba thread: the median wall time
of ``run_one_step(0.01)`` calls (one or two sub-steps each), so that what
grows with the DEM is the per-call work on the whole raster (the field checks
of ``docs/decisions/field-scan.md``). Each size runs in its own process;
``--package DIR`` measures another copy of the package (an older commit
unpacked in DIR) side by side. Writes ``benchmarks/results/call_overhead.json``.

Run: ``python benchmarks/call_overhead.py [--package DIR]``.
"""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"

_CHILD = """
import statistics, sys, time
import numba
numba.set_num_threads(1)
sys.path.insert(0, sys.argv[2])
from throughput import slide_scene
from landlab_coulomb import CoulombMixtureFlow
flow = CoulombMixtureFlow(
    slide_scene(int(sys.argv[1])), bed_friction_angle=20.0,
    earth_pressure="hydrostatic",
)
flow.run_one_step(0.01)
walls = []
for _ in range(15):
    start = time.perf_counter()
    flow.run_one_step(0.01)
    walls.append(time.perf_counter() - start)
print(1e3 * statistics.median(walls))
"""


def per_call_ms(n, package=None):
    """Median ms of a 0.01 s call on an n x n DEM, in a fresh process."""
    env = dict(os.environ)
    if package:
        env["PYTHONPATH"] = str(package)
    out = subprocess.run(
        [sys.executable, "-c", _CHILD, str(n), str(HERE)],
        check=True, capture_output=True, text=True, env=env, cwd=package,
    )  # fmt: skip
    return float(out.stdout.split()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--package", help="directory holding another landlab_coulomb")
    args = parser.parse_args(argv)
    result = {}
    for label, package in (("this", None), ("other", args.package)):
        if label == "other" and not package:
            continue
        result[label] = {str(n): per_call_ms(n, package) for n in (256, 2048)}
        print(label, {n: f"{ms:.1f} ms" for n, ms in result[label].items()})
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "call_overhead.json").write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
