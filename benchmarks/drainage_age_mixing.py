"""The drainage-age mixing study (docs/decisions/drainage-age-mixing.md).

    python benchmarks/drainage_age_mixing.py readme [pressure|ratio] [D]
        the README's first example stepped through ``SSPRK2Stepper.substep``:
        every 5 s the volume, outflow, front and the volume-weighted lambda of
        the thick (H >= 1 m), thin (H < 0.3 m) and all wet cells;
    python benchmarks/drainage_age_mixing.py checks [pressure|ratio]
        the same run, checked after every sub-step: no age below the smallest
        of the 5 x 5 cells it can come from, the deficit fraction in [0, 1],
        p_bed never above its largest value at release or (counted) above the
        largest of those 5 x 5 cells;
    python benchmarks/drainage_age_mixing.py cost
        ms per sub-step of a flowing 96 x 96 layer with D = 0 and D = 0.05.

Run with NUMBA_NUM_THREADS=1; alternate versions on one machine to compare.
"""

import sys
import time
from pathlib import Path

import numpy as np
from landlab import RasterModelGrid
from scipy.ndimage import maximum_filter, minimum_filter

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb.physics.pore_pressure import drained_fraction

sys.path.insert(0, str(Path(__file__).resolve().parent))
from throughput import wet_scene  # noqa: E402


def readme_scene(transport, diffusivity):
    """The README's first example, before ``run_until_rest``."""
    grid = RasterModelGrid((100, 60), xy_spacing=5.0)
    slope = 0.6 * np.maximum(grid.y_of_node - 200.0, 0.0)
    grid.add_field("topographic__elevation", slope, at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[np.hypot(grid.x_of_node - 150.0, grid.y_of_node - 420.0) < 40.0] = 5.0
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=30.0, pore_pressure_ratio=0.3,
        internal_friction_angle=35.0, hydraulic_diffusivity=diffusivity,
        pore_pressure_transport=transport,
    )  # fmt: skip
    flow._sync_from_fields()
    return grid, flow


def bed_pressure(stepper):
    """p_bed (or lambda with "ratio") of every cell: reference times (63)."""
    if stepper.scalar_count < 3:
        return stepper.scalars[0].copy()
    age = stepper.scalars[1]
    return stepper.scalars[0] * drained_fraction(age.ravel(), False).reshape(age.shape)


def lambda_now(stepper):
    nrows, ncols = stepper.shape
    box = (0, nrows, 0, ncols)
    stepper.update_geometry(box, stepper.all_columns)
    stepper.prepare(stepper.state, box, stepper.all_columns)
    return stepper.coefficients.pore_pressure_ratio.copy()


def readme(transport, diffusivity, every=5.0, duration=600.0):
    grid, flow = readme_scene(transport, diffusivity)
    stepper = flow._stepper
    y = grid.y_of_node.reshape(stepper.shape)
    next_time = 0.0
    while stepper.time < duration:
        if stepper.time >= next_time - 1e-9:
            h = stepper.thickness
            wet = h > 1e-3
            if not wet.any():
                print(f"t={stepper.time:.4g} nothing wet left")
                break
            lam = lambda_now(stepper)
            volume = h * grid.dx * grid.dy

            def mean(mask, lam=lam, volume=volume):
                if not mask.any():
                    return float("nan")
                return float((lam * volume)[mask].sum() / volume[mask].sum())

            front = y[wet].min()
            near = wet & (y <= front + 10.0)
            speed = np.hypot(stepper.x_velocity, stepper.y_velocity)
            print(
                f"t={stepper.time:.4g} volume={volume.sum():.6g} "
                f"outflow={stepper.outflow:.6g} front_y={front:.4g} "
                f"front_speed={speed[near].max():.4g} front_lambda={mean(near):.4g} "
                f"lambda_thick={mean(h >= 1.0):.4g} "
                f"lambda_thin={mean(wet & (h < 0.3)):.4g} lambda_all={mean(wet):.4g}",
                flush=True,
            )
            next_time += every
        dt, moved = stepper.substep(min(next_time, duration) - stepper.time)
        stepper.time += dt
        if moved == 0:
            print(f"at rest at {stepper.time:.4g} s, outflow {stepper.outflow:.6g}")
            break


def checks(transport, diffusivity=1e-3, duration=600.0):
    _, flow = readme_scene(transport, diffusivity)
    stepper = flow._stepper
    dry = 1e-6
    release = bed_pressure(stepper).max()
    counts = dict(steps=0, above_release=0, above_neighbours=0, age_below=0)
    counts.update(fraction_outside=0)
    worst = 1.0
    while stepper.time < duration:
        wet = stepper.thickness > dry
        youngest = minimum_filter(
            np.where(wet, stepper.scalars[1], np.inf), size=5, mode="nearest"
        )
        highest = maximum_filter(
            np.where(wet, bed_pressure(stepper), -np.inf), size=5, mode="nearest"
        )
        dt, moved = stepper.substep(duration - stepper.time)
        stepper.time += dt
        counts["steps"] += 1
        wet = stepper.thickness > dry
        reference, age, deficit = stepper.scalars[:3]
        fraction = np.where(reference > 0.0, deficit / np.maximum(reference, 1e-300), 0)
        pressure = bed_pressure(stepper)
        counts["fraction_outside"] += int(
            np.sum(wet & ((fraction < 0.0) | (fraction > 1.0)))
        )
        counts["above_release"] += int(np.sum(wet & (pressure > release * 1.0000001)))
        known = wet & np.isfinite(youngest)
        counts["age_below"] += int(
            np.sum(known & (age < youngest * (1.0 - 1e-9) - 1e-300))
        )
        above = known & (pressure > highest * (1.0 + 1e-9) + 1e-9)
        counts["above_neighbours"] += int(above.sum())
        if above.any():
            worst = max(worst, float((pressure[above] / highest[above]).max()))
        if moved == 0:
            break
    print(transport, f"t={stepper.time:.4g} outflow={stepper.outflow:.6g}", counts)
    print(f"largest p_bed over its 5 x 5 cells' largest: {worst:.6g}")


def cost(repeats=5, substeps=20):
    result = {}
    for diffusivity in (0.0, 0.05):
        flow = CoulombMixtureFlow(
            wet_scene(96), bed_friction_angle=3.0, pore_pressure_ratio=0.5,
            hydraulic_diffusivity=diffusivity, pore_pressure_transport="ratio",
        )  # fmt: skip
        flow.run_one_step(2.0)
        stepper = flow._stepper
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            for _ in range(substeps):
                dt, _ = stepper.substep(1.0)
                stepper.time += dt
            times.append((time.perf_counter() - start) / substeps)
        result[diffusivity] = 1e3 * min(times)
    print(" ".join(f"D={d}: {ms:.2f} ms/substep" for d, ms in result.items()))


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "readme"
    transport = sys.argv[2] if len(sys.argv) > 2 else "pressure"
    diffusivity = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-3
    if what == "readme":
        readme(transport, diffusivity)
    elif what == "checks":
        checks(transport, diffusivity)
    else:
        cost()
