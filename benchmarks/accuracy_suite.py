"""Accuracy against cost over the verification suite, with its Pareto fronts.

Every case is run at several resolutions and, at each, in four settings: the
reference setting (order 2, the package's CFL 0.45, the closure the exact
solution is written for), order 1, CFL 0.9, and the other earth-pressure
closure where the exact solution holds for both (or a case's own switch). The
error of each run is set against its CPU time (``time.process_time``, one
numba thread, kernels compiled by a warm-up that is not counted) and its wall
time; a run is on the Pareto front when no other run of its case is both as
cheap and as accurate, and better in one.

Cases and error norms (the scenes are :mod:`landlab_coulomb.scenes`, the
exact solutions :mod:`landlab_coulomb.analytic`, as in the tests):

- ``mangeney30``, ``mangeney35``: Mangeney et al. (2000) dam break, delta = 20
  deg, h0 = 20 m, 10 s; relative L1 of the bed-normal depth over the fan
  (``analytic.window_l1``). A k = 1 solution: hydrostatic closure only.
- ``ritter``: Ritter's frictionless dam break, h0 = 1 m, 5 s; relative L1.
- ``cap_gentle`` (20/12/30 deg) and ``cap_steep`` (35/20/35 deg): the
  Savage-Hutter cap (L0 = 50 m, H0 = 5 m) at 8 s; relative error of its
  half-length L (from the second mass moment) against the closed form with
  K = k_act (Coulomb closure) or 1 (hydrostatic).
- ``slab``: the viscous slab of (46) on 35 deg at 30 deg to the grid (phi_bed
  = 25 deg, tau = 1 s, 1.5 s); relative speed error at its centre.
- ``channel``: steady flow in a channel, (49) (2Y/H = 2, lambda = 1, mu = 100
  Pa s, 1.2 s); largest speed error across it over the centre-line speed.
- ``drainage``: a static layer draining by (63) (kappa 0.6, D = 0.01 m2/s,
  h = 1 m, to 400 s in ``run_one_step`` calls of the resolution's length);
  largest |lambda - (63)| / kappa at h / sqrt(4 D t) = 2, 1, 0.5, 0.25.
- ``bowl``: Thacker's bowl, one period (``benchmarks/thacker_bowl.py``):
  relative L1 of the depth; the exact solution is the classical equations'
  (``terrain_metric=False``), so the case's own switch is the default terrain
  formulation. D-Claw's and GeoClaw's figures are placed on its chart.
- ``column``: a granular column (1 m x 1 m, phi_int 40, phi_bed 30 deg)
  collapsing to rest; no exact solution, so the error is the relative error
  of its 99 % runout against the finest run.
- ``demo``: the bundled valley-to-fan demo (``cli.DEMO_DEFAULTS``) to rest;
  the error is the relative runout error against the finest run
  (``scoring.flow_event_record``), with the footprint's Jaccard overlap
  (deposit > 0.1 m, sampled on the finest grid), the largest speed and the
  time to rest beside it.

Writes ``benchmarks/results/accuracy_suite.json`` and ``accuracy_suite.png``
(``accuracy_suite_quick.*`` with ``--quick``: fewer and coarser resolutions).

Run: ``python benchmarks/accuracy_suite.py [--quick] [--repeats N]``
(``--cases NAME ...`` runs only those cases; ``--replot`` redraws the figure
from the JSON).
"""

import argparse
import datetime
import json
import math
import os
import platform
import statistics
import sys
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numba
import numpy as np
import thacker_bowl

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb import analytic as an
from landlab_coulomb.cli import DEMO_DEFAULTS
from landlab_coulomb.scenes import (
    column_collapse,
    flat_layer,
    mangeney_strip,
    plane_slab,
    savage_hutter_strip,
    synthetic_valley,
    viscous_channel,
)
from landlab_coulomb.scoring import flow_event_record

RESULTS = Path(__file__).resolve().parent / "results"
# Order 1 on the demo's coarse cells warns (docs/decisions/
# order-one-on-coarse-grids.md); here it is measured on purpose.
warnings.filterwarnings("ignore", message="order=1", category=UserWarning)
G = an.G
RHO, VF = 2000.0, 0.4
#: The package's default Courant number and the larger one tried.
CFL_DEFAULT, CFL_LARGE = 0.45, 0.9
#: Deposit thicker than this (m) is the demo's footprint.
FOOTPRINT = 0.1
#: The user's question: runout within this fraction of the finest run.
RUNOUT_TOLERANCE = 0.05


def _timed(grid, parameters, advance):
    """Build the component on ``grid`` and ``advance`` it: ``(flow, CPU s,
    wall s)`` of both together."""
    cpu, wall = time.process_time(), time.perf_counter()
    flow = CoulombMixtureFlow(grid, **parameters)
    advance(flow)
    return flow, time.process_time() - cpu, time.perf_counter() - wall


def _row(grid, row=1):
    """The values of ``mass_flow__thickness`` along one grid row."""
    return grid.at_node["mass_flow__thickness"].reshape(grid.shape)[row]


# ---------------------------------------------------------------------------
# The cases: each ``run(resolution, options)`` returns a dict with ``error``,
# ``cpu_time``, ``wall_time``, ``substeps`` and what else it measures.
# ---------------------------------------------------------------------------


def dam_break(theta, delta, h0, t_end, coarse=2.0):
    """Mangeney (or, flat and frictionless, Ritter) dam break on a strip:
    relative L1 of the bed-normal depth in the fan window."""

    def run(dxi, options):
        grid, xi = mangeney_strip(theta, delta, h0, t_end, dxi, coarse)
        parameters = dict(
            bed_friction_angle=delta, internal_friction_angle=delta,
            earth_pressure="hydrostatic",
        )  # fmt: skip
        parameters.update(options)
        flow, cpu, wall = _timed(grid, parameters, lambda f: f.run_one_step(t_end))
        depth = _row(grid) * math.cos(math.radians(theta))
        if theta == 0.0 and delta == 0.0:
            c0 = math.sqrt(G * h0)
            rear, front = -c0 * t_end, 2.0 * c0 * t_end

            def exact(s):
                return an.ritter_dam_break(s, t_end, h0, G)[0]
        else:
            rear, front = an.mangeney_front_positions(t_end, h0, theta, delta, G)

            def exact(s):
                return an.mangeney_dam_break(s, t_end, h0, theta, delta, G)[0]

        error = an.window_l1(depth, xi, dxi, exact, rear, front)[0]
        return dict(error=error, cpu_time=cpu, wall_time=wall,
                    substeps=flow.substep_count)  # fmt: skip

    return run


def savage_hutter_cap(zeta, delta, phi_int, length=50.0, thickness=5.0, t_end=8.0):
    """The cap on a looped strip: relative error of L at ``t_end`` against
    the closed form with the run's closure's K."""

    def run(spacing, options):
        grid, xi = savage_hutter_strip(zeta, spacing, length, thickness, t_end)
        parameters = dict(bed_friction_angle=delta, internal_friction_angle=phi_int)
        parameters.update(options)
        flow, cpu, wall = _timed(grid, parameters, lambda f: f.run_one_step(t_end))
        core = grid.core_nodes
        mass = grid.at_node["mass_flow__thickness"][core]
        weights = mass / mass.sum()
        centroid = float(np.dot(weights, xi[core]))
        spread = math.sqrt(5.0 * float(np.dot(weights, (xi[core] - centroid) ** 2)))
        closure = parameters.get("earth_pressure", "coulomb")
        k = an.earth_pressure_coefficients(phi_int, delta)[0]
        exact_args = (t_end, length, thickness, zeta, delta,
                      k if closure == "coulomb" else 1.0)  # fmt: skip
        exact_length = float(an.savage_hutter_cap_half_length(*exact_args))
        exact_centroid = float(an.savage_hutter_cap_centroid(*exact_args))
        return dict(
            error=abs(spread / exact_length - 1.0), cpu_time=cpu, wall_time=wall,
            substeps=flow.substep_count,
            length_error=spread / exact_length - 1.0,
            centroid_error=centroid / exact_centroid - 1.0,
        )  # fmt: skip

    return run


def viscous_slab(theta=35.0, azimuth=30.0, phi=25.0, tau=1.0, t_end=1.5):
    """The viscous slab of (46) from rest, at a fixed physical size (a slab
    of 63 m with a 3-cell margin): relative speed error at its centre."""
    mu = RHO / (3.0 * VF * tau)  # h = 1 m

    def run(spacing, options):
        half = int(round(31.0 / spacing))
        grid, centre, direction, _ = plane_slab(theta, azimuth, 1.0, half, 3, spacing)
        parameters = dict(
            bed_friction_angle=phi, internal_friction_angle=phi,
            fluid_viscosity=mu, lateral_viscous_stress=False,
            mixture_density=RHO, fluid_volume_fraction=VF,
        )  # fmt: skip
        parameters.update(options)
        flow, cpu, wall = _timed(grid, parameters, lambda f: f.run_one_step(t_end))
        velocity = np.column_stack([
            grid.at_node["mass_flow__x_velocity"][centre],
            grid.at_node["mass_flow__y_velocity"][centre],
        ])  # fmt: skip
        along = velocity @ direction / math.cos(math.radians(theta))
        exact = float(
            an.translational_velocity(
                flow.time, 1.0, theta, phi, fluid_viscosity=mu,
                fluid_volume_fraction=VF, mixture_density=RHO,
            )
        )  # fmt: skip
        error = float(np.max(np.abs(along - exact))) / exact
        return dict(error=error, cpu_time=cpu, wall_time=wall,
                    substeps=flow.substep_count)  # fmt: skip

    return run


def channel_flow(aspect=2.0, depth=0.1, slope=10.0, mu=100.0, t_end=1.2):
    """Steady channel flow, (49), lambda = 1: the largest speed error across
    the middle of the slab over the exact centre-line speed."""
    width = aspect * depth
    options_49 = dict(pore_pressure_ratio=1.0, fluid_viscosity=mu,
                      fluid_volume_fraction=VF, mixture_density=RHO)  # fmt: skip

    def run(ncross, options):
        grid, middle, y = viscous_channel(ncross, width, depth, slope)
        parameters = dict(
            bed_friction_angle=30.0, internal_friction_angle=30.0,
            earth_pressure="hydrostatic", **options_49,
        )  # fmt: skip
        parameters.update(options)
        flow, cpu, wall = _timed(grid, parameters, lambda f: f.run_one_step(t_end))
        u = grid.at_node["mass_flow__x_velocity"].reshape(grid.shape)
        speed = u[1:-1, middle] / math.cos(math.radians(slope))
        exact = an.channel_velocity_profile(
            y, depth, 0.5 * width, slope, 30.0, **options_49
        )
        centre = float(
            an.channel_velocity_profile(
                0.5 * width, depth, 0.5 * width, slope, 30.0, **options_49
            )
        )
        error = float(np.max(np.abs(speed - exact))) / centre
        return dict(error=error, cpu_time=cpu, wall_time=wall,
                    substeps=flow.substep_count)  # fmt: skip

    return run


def drainage(kappa=0.6, diffusivity=0.01, depth=1.0, xis=(2.0, 1.0, 0.5, 0.25)):
    """A static layer draining by (63), advanced in calls of ``chunk`` s:
    the largest |lambda - (63)| / kappa at the ``xis`` = h / sqrt(4 D t)."""
    times = [depth**2 / (4.0 * diffusivity * xi**2) for xi in xis]

    def advance_and_compare(flow, chunk, errors):
        grid = flow.grid
        core = grid.core_nodes
        for t in times:
            while t - flow.time > 1e-9 * t:
                flow.run_one_step(min(chunk, t - flow.time))
            p = grid.at_node["mass_flow__basal_pore_pressure"][core]
            lam = p / (RHO * G * grid.at_node["mass_flow__thickness"][core])
            exact = float(an.basal_pore_pressure_ratio(depth, flow.time,
                                                       diffusivity, kappa))  # fmt: skip
            errors.append(float(np.max(np.abs(lam - exact))) / kappa)

    def run(chunk, options):
        errors = []
        parameters = dict(
            bed_friction_angle=20.0, pore_pressure_ratio=kappa,
            hydraulic_diffusivity=diffusivity, mixture_density=RHO,
        )  # fmt: skip
        parameters.update(options)
        flow, cpu, wall = _timed(
            flat_layer(6, depth), parameters,
            lambda f: advance_and_compare(f, chunk, errors),
        )  # fmt: skip
        return dict(error=max(errors), cpu_time=cpu, wall_time=wall,
                    substeps=flow.substep_count)  # fmt: skip

    return run


def bowl():
    """Thacker's bowl, one period, by ``benchmarks/thacker_bowl.py``."""

    def run(cells, options):
        options = dict(options)
        metric = options.pop("terrain_metric", False)
        error, drift, cpu, substeps, wall = thacker_bowl.run(cells, metric, **options)
        return dict(error=error, cpu_time=cpu, wall_time=wall, substeps=substeps,
                    volume_error=drift)  # fmt: skip

    return run


def column(max_time=5.0):
    """Column collapse to rest: the 99 % runout (m from the wall)."""

    def run(cells, options):
        grid = column_collapse(cells)
        parameters = dict(internal_friction_angle=40.0, bed_friction_angle=30.0,
                          closed_boundaries="rough")  # fmt: skip
        parameters.update(options)
        flow, cpu, wall = _timed(grid, parameters, lambda f: f.run_until_rest(max_time))
        h = _row(grid)[1:-1]
        edges = np.arange(h.size + 1) * grid.dx
        volume = np.concatenate([[0.0], np.cumsum(h)])
        runout = float(np.interp(0.99 * volume[-1], volume, edges))
        return dict(runout=runout, at_rest=flow.is_at_rest, cpu_time=cpu,
                    wall_time=wall, substeps=flow.substep_count)  # fmt: skip

    return run


def demo():
    """The bundled demo (``cli.DEMO_DEFAULTS``) to rest or its max_time."""
    max_time = DEMO_DEFAULTS["max_time"]
    defaults = {k: v for k, v in DEMO_DEFAULTS.items() if k != "max_time"}

    def run(spacing, options):
        grid = synthetic_valley(spacing=spacing)
        release = grid.at_node["mass_flow__thickness"].copy()
        surface = grid.at_node["topographic__elevation"] + release
        parameters = dict(defaults, order=2)
        parameters.update(options)
        elapsed = []
        flow, cpu, wall = _timed(
            grid, parameters, lambda f: elapsed.append(f.run_until_rest(max_time))
        )
        record = flow_event_record(
            flow, release, surface, elapsed[0] if flow.is_at_rest else None,
            flow.time, threshold=FOOTPRINT, outflow_volume=flow.outflow_volume,
        )  # fmt: skip
        deposit = grid.at_node["mass_flow__thickness"].reshape(grid.shape)
        return dict(
            runout=float(record["runout_length"]), max_speed=float(record["max_speed"]),
            time_to_rest=elapsed[0] if flow.is_at_rest else None,
            cpu_time=cpu, wall_time=wall, substeps=flow.substep_count,
            footprint=deposit > FOOTPRINT, spacing=spacing,
        )  # fmt: skip

    return run


def _sampled(footprint, spacing, x, y):
    """A footprint of cells ``spacing`` wide sampled at points ``(x, y)``."""
    rows = np.clip(np.rint(y / spacing).astype(int), 0, footprint.shape[0] - 1)
    cols = np.clip(np.rint(x / spacing).astype(int), 0, footprint.shape[1] - 1)
    return footprint[rows, cols]


def _against_finest(points, finest):
    """Errors of self-referenced cases: the runout against the finest run's;
    for the demo also the footprint overlap on the finest grid."""
    reference = finest["runout"]
    if "footprint" in finest:
        ny, nx = finest["footprint"].shape
        y, x = np.mgrid[0:ny, 0:nx] * finest["spacing"]
        target = finest["footprint"]
    for point in points + [finest]:
        point["error"] = abs(point["runout"] / reference - 1.0)
        if "footprint" in point:
            mine = _sampled(point.pop("footprint"), point.pop("spacing"), x, y)
            union = np.count_nonzero(mine | target)
            point["footprint_overlap"] = np.count_nonzero(mine & target) / union
    finest.pop("footprint", None)
    finest.pop("spacing", None)


# ---------------------------------------------------------------------------
# The suite
# ---------------------------------------------------------------------------

HYDROSTATIC = {"earth_pressure": "hydrostatic"}
COULOMB = {"earth_pressure": "coulomb"}


@dataclass
class Case:
    """One chart panel: ``run`` at each resolution in each variant."""

    name: str
    title: str
    error_norm: str
    resolution_name: str
    run: object
    resolutions: tuple
    quick: tuple
    #: The reference setting (order 2, CFL 0.45, and the closure the exact
    #: solution is for); the generic variants change one thing in it.
    base: dict = field(default_factory=dict)
    #: The one other setting, besides order 1 and CFL 0.9: (label, options).
    other: tuple | None = None
    #: Self-referenced: the finest resolution run once as the reference.
    finest: float | None = None
    quick_finest: float | None = None


CASES = [
    Case("mangeney30", "Mangeney dam break, 30°/20°", "relative L1 of h",
         "cell (m)", dam_break(30.0, 20.0, 20.0, 10.0), (2.0, 1.0, 0.5),
         (2.0, 1.0), HYDROSTATIC),
    Case("mangeney35", "Mangeney dam break, 35°/20°", "relative L1 of h",
         "cell (m)", dam_break(35.0, 20.0, 20.0, 10.0), (2.0, 1.0, 0.5),
         (2.0, 1.0), HYDROSTATIC),
    Case("ritter", "Ritter dam break", "relative L1 of h", "cell (m)",
         dam_break(0.0, 0.0, 1.0, 5.0, coarse=0.5), (0.5, 0.25, 0.125),
         (0.5, 0.25), HYDROSTATIC),
    Case("cap_gentle", "SH cap, 20°/12°, φ_int 30°", "|L / L_exact − 1| at 8 s",
         "cell (m)", savage_hutter_cap(20.0, 12.0, 30.0), (2.0, 1.0, 0.5),
         (2.0, 1.0), COULOMB, ("hydrostatic", HYDROSTATIC)),
    Case("cap_steep", "SH cap, 35°/20°, φ_int 35°", "|L / L_exact − 1| at 8 s",
         "cell (m)", savage_hutter_cap(35.0, 20.0, 35.0), (2.0, 1.0, 0.5),
         (2.0, 1.0), COULOMB, ("hydrostatic", HYDROSTATIC)),
    Case("slab", "viscous slab (46), 35°", "relative speed error", "cell (m)",
         viscous_slab(), (2.0, 1.0, 0.5), (2.0, 1.0), HYDROSTATIC,
         ("coulomb", COULOMB)),
    Case("channel", "channel flow (49), 2Y/H = 2", "max speed error / centre",
         "cells across", channel_flow(), (10, 20, 40), (10, 20), HYDROSTATIC,
         ("coulomb", COULOMB)),
    Case("drainage", "drainage of a layer (63)", "max |λ − (63)| / κ",
         "call length (s)", drainage(), (100.0, 10.0, 1.0), (100.0, 10.0),
         COULOMB, ("first term", {"pore_pressure_diffusion": "first_term"})),
    Case("bowl", "Thacker's bowl, one period", "relative L1 of H", "cells",
         bowl(), (50, 100, 200), (25, 50), {"terrain_metric": False},
         ("terrain metric", {"terrain_metric": True})),
    Case("column", "column collapse (finest as reference)",
         "99 % runout against finest", "cells per width", column(),
         (8, 16, 32), (8, 16), COULOMB, ("hydrostatic", HYDROSTATIC),
         finest=64, quick_finest=32),
    Case("demo", "demo valley to fan (finest as reference)",
         "runout against finest", "cell (m)", demo(), (40.0, 20.0, 10.0),
         (80.0, 40.0), COULOMB, ("hydrostatic", HYDROSTATIC),
         finest=5.0, quick_finest=20.0),
]  # fmt: skip


def variants(case):
    """``[(label, options)]``: the reference setting first."""
    base = dict(case.base)
    out = [("order 2", base), ("order 1", dict(base, order=1)),
           (f"CFL {CFL_LARGE:g}", dict(base, cfl=CFL_LARGE))]  # fmt: skip
    if case.other is not None:
        out.append((case.other[0], dict(base, **case.other[1])))
    return out


def measure(case, resolution, options, repeats):
    """``case.run`` ``repeats`` times: the first's results, median times."""
    runs = [case.run(resolution, dict(options)) for _ in range(repeats)]
    point = runs[0]
    point["cpu_time"] = statistics.median(r["cpu_time"] for r in runs)
    point["wall_time"] = statistics.median(r["wall_time"] for r in runs)
    return point


def pareto(points):
    """Flag ``pareto`` on every point no other point dominates (as cheap in
    CPU and as accurate, and strictly better in one)."""
    for p in points:
        p["pareto"] = not any(
            q["cpu_time"] <= p["cpu_time"] and q["error"] <= p["error"]
            and (q["cpu_time"] < p["cpu_time"] or q["error"] < p["error"])
            for q in points
        )  # fmt: skip


def observed_orders(points, resolutions):
    """Per variant, log(e_coarse / e_fine) / log(refinement) between
    successive resolutions (``None`` where an error is 0)."""
    orders = {}
    for label in dict.fromkeys(p["variant"] for p in points):
        errors = {p["resolution"]: p["error"] for p in points if p["variant"] == label}
        values = []
        for coarse, fine in zip(resolutions, resolutions[1:], strict=False):
            ratio = max(coarse, fine) / min(coarse, fine)
            if errors[coarse] > 0.0 and errors[fine] > 0.0:
                values.append(math.log(errors[coarse] / errors[fine]) / math.log(ratio))
            else:
                values.append(None)
        orders[label] = values
    return orders


def run_case(case, quick, repeats):
    resolutions = case.quick if quick else case.resolutions
    points = []
    for resolution in resolutions:
        for label, options in variants(case):
            point = measure(case, resolution, options, repeats)
            point.update(resolution=resolution, variant=label,
                         order=options.get("order", 2),
                         cfl=options.get("cfl", CFL_DEFAULT),
                         options=options)  # fmt: skip
            points.append(point)
    out = {"name": case.name, "title": case.title, "error_norm": case.error_norm,
           "resolution_name": case.resolution_name,
           "resolutions": list(resolutions)}  # fmt: skip
    finest = case.quick_finest if quick else case.finest
    if finest is not None:
        reference = measure(case, finest, dict(case.base), repeats)
        reference.update(resolution=finest, variant="reference")
        _against_finest(points, reference)
        out["reference"] = reference
    for point in points:
        print(
            f"{case.name:11s} {point['resolution']:>6g} {point['variant']:15s} "
            f"error {point['error']:.3e}  CPU {point['cpu_time']:7.2f} s  "
            f"wall {point['wall_time']:7.2f} s",
            flush=True,
        )
    pareto(points)
    out["points"] = points
    out["observed_orders"] = observed_orders(points, list(resolutions))
    out["pareto_front"] = [
        f"{p['resolution']:g} {p['variant']}"
        for p in sorted(points, key=lambda p: p["cpu_time"])
        if p["pareto"]
    ]
    return out


def demo_answer(case, tolerance=RUNOUT_TOLERANCE, spacing=10.0):
    """The settings at ``spacing`` whose runout is within ``tolerance`` of
    the finest run's, cheapest first, and the cheapest of all that are."""
    within = sorted(
        (p for p in case["points"] if p["error"] <= tolerance),
        key=lambda p: p["cpu_time"],
    )
    keys = ("resolution", "variant", "error", "cpu_time", "wall_time",
            "footprint_overlap", "max_speed", "time_to_rest")  # fmt: skip
    return {
        "tolerance": tolerance,
        "spacing": spacing,
        "at_spacing": [{k: p.get(k) for k in keys} for p in within
                       if p["resolution"] == spacing],
        "cheapest": {k: within[0].get(k) for k in keys} if within else None,
        "reference": {k: case["reference"].get(k) for k in keys},
    }  # fmt: skip


def warm_up():
    """Compile or load the kernels on small runs (not counted)."""
    for options in ({}, {"order": 1}, HYDROSTATIC):
        savage_hutter_cap(20.0, 12.0, 30.0, t_end=0.5)(4.0, options)
    drainage(xis=(2.0,))(1.0, {})
    channel_flow(t_end=0.01)(4, {})
    thacker_bowl.run(10, False)


def _json_ready(value):
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_ready(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def run_suite(quick=False, repeats=1, cases=None):
    """Run the suite (every case, or those named in ``cases``) and return the
    record that is written as JSON."""
    warm_up()
    cpu, wall = time.process_time(), time.perf_counter()
    results = [run_case(c, quick, repeats) for c in CASES
               if cases is None or c.name in cases]  # fmt: skip
    record = {
        "command": "python benchmarks/accuracy_suite.py"
        + (" --quick" if quick else "")
        + (f" --repeats {repeats}" if repeats > 1 else ""),
        "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d"),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores (shared)",
        "numba_threads": numba.get_num_threads(),
        "repeats": repeats,
        "quick": quick,
        "cfl_default": CFL_DEFAULT,
        "cases": results,
        "references": [
            {
                "case": "bowl",
                "label": label,
                "error": error,
                "cpu_time": cost,
                "source": "speed-against-accuracy issue (quoted, not re-run)",
            }
            for label, error, cost in thacker_bowl.REFERENCES
        ],  # fmt: skip
    }
    demo_case = next((c for c in results if c["name"] == "demo"), None)
    if demo_case is not None:
        record["demo_answer"] = demo_answer(demo_case, spacing=40.0 if quick else 10.0)
    record["total_cpu_time"] = time.process_time() - cpu
    record["total_wall_time"] = time.perf_counter() - wall
    return _json_ready(record)


COLOURS = {"order 2": "tab:blue", "order 1": "tab:orange", "CFL 0.9": "tab:green"}


def plot(record, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    cases = record["cases"]
    ncols = 4
    nrows = math.ceil(len(cases) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 3.6 * nrows))
    floor = 1e-16  # round-off errors of 0 are drawn here
    for ax, case in zip(axes.flat, cases, strict=False):
        for label in dict.fromkeys(p["variant"] for p in case["points"]):
            mine = [p for p in case["points"] if p["variant"] == label]
            ax.loglog(
                [p["cpu_time"] for p in mine],
                [max(p["error"], floor) for p in mine],
                "o-", ms=4, lw=0.8, color=COLOURS.get(label, "tab:red"), label=label,
            )  # fmt: skip
            for p in mine:
                where = (p["cpu_time"], max(p["error"], floor))
                ax.annotate(f"{p['resolution']:g}", where, textcoords="offset points",
                            xytext=(3, 3), fontsize=6)  # fmt: skip
        front = sorted((p for p in case["points"] if p["pareto"]),
                       key=lambda p: p["cpu_time"])  # fmt: skip
        ax.step([p["cpu_time"] for p in front], [max(p["error"], floor) for p in front],
                "k--", where="post", lw=1.2, label="Pareto front")  # fmt: skip
        if case["name"] == "bowl":
            for ref in record["references"]:
                if ref["cpu_time"] is None:
                    ax.axhline(ref["error"], color="0.5", ls=":", lw=1)
                    ax.text(ax.get_xlim()[0], ref["error"], " " + ref["label"],
                            va="bottom", fontsize=6)  # fmt: skip
                else:
                    ax.plot(ref["cpu_time"], ref["error"], "k^")
                    ax.annotate(ref["label"], (ref["cpu_time"], ref["error"]),
                                textcoords="offset points", xytext=(4, -12),
                                fontsize=6, ha="right")  # fmt: skip
        ax.set_title(case["title"], fontsize=9)
        ax.set_xlabel("CPU s (one thread)", fontsize=8)
        ax.set_ylabel(case["error_norm"], fontsize=8)
        ax.tick_params(labelsize=7)
        # Minor tick labels of a log axis spanning under a decade overlap.
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.yaxis.set_minor_formatter(NullFormatter())
        ax.legend(fontsize=6, title=case["resolution_name"] + " labelled",
                  title_fontsize=6)  # fmt: skip
    for ax in list(axes.flat)[len(cases) :]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--cases", nargs="*", default=None)
    parser.add_argument(
        "--replot", action="store_true", help="redraw the figure from the JSON"
    )
    args = parser.parse_args(argv)
    numba.set_num_threads(1)
    stem = RESULTS / ("accuracy_suite_quick" if args.quick else "accuracy_suite")
    if args.replot:
        plot(
            json.loads(stem.with_suffix(".json").read_text()), stem.with_suffix(".png")
        )
        return
    record = run_suite(args.quick, args.repeats, args.cases)
    RESULTS.mkdir(exist_ok=True)
    stem.with_suffix(".json").write_text(json.dumps(record, indent=1) + "\n")
    plot(record, stem.with_suffix(".png"))
    print(f"total CPU {record['total_cpu_time']:.0f} s, wall "
          f"{record['total_wall_time']:.0f} s; wrote {stem}.json and .png")  # fmt: skip


if __name__ == "__main__":
    main()
