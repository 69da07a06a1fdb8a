"""The stability map: each failure mode, the naive method failing and ours holding.

Each case is a small scene run twice: with the naive treatment of one term (a
study-only kernel set of ``naive_variants.py`` or ``explicit_switch.py``, or a
package option for first order) and with ours (the package defaults, except
what the case is about). A measured quantity and a physically justified
PASS/FAIL criterion are evaluated for both; the map expects ours to pass and
the naive method to fail. The cases (``docs/stability_map.md``):

- ``earth_pressure``: the explicit k_act/k_pass switch against the implicit
  projection, a column collapse under refinement (``earth_pressure_stability``);
- ``basal_friction``: explicit friction against the projection, a decelerating
  slab against its exact arrest (46);
- ``static_face``: the static-interface rule off and on, a stable cone;
- ``thin_mass``: D-Claw-like deletion of thin cells against keeping their
  mass, Thacker's bowl for one period;
- ``cfl_redo``: going on above CFL 1 against redoing the step, a thin slab
  released on a 30 degree plane (its fronts are wet-dry fronts);
- ``basal_drag``: explicit against exponential viscous drag on a 1 cm layer;
- ``reconstruction``: first against second order, a 5 cm slab on 31 degrees
  with 1 m cells.

Then a CFL sweep of ours (0.3 to 0.99; the component refuses cfl >= 1) on
Thacker's bowl, the column collapse, the Savage-Hutter cap (a slide) and the
thin-slab release: redone steps, sub-steps, error, volume, NaN, speed bound, and
the largest CFL at which ours is stable and accurate.

Writes ``benchmarks/results/stability_map.json`` and ``stability_map.png``
(``_quick`` with ``--quick``: smaller grids, shorter times) and exits 1 if any
of ours fails. Timings are CPU seconds of one run (not medians: they are
only indicative) on one numba thread, kernels compiled by a warm-up that is
not counted.

Run: ``python benchmarks/stability_map.py [--quick]`` (one numba thread).
"""

import argparse
import json
import math
import os
import platform
import sys
import time
import warnings
from datetime import UTC, datetime
from pathlib import Path

import cfl_wave_speed as cws
import earth_pressure_stability as eps
import numba
import numpy as np
from landlab import RasterModelGrid
from naive_variants import (
    DeleteThinMass,
    Diverged,
    ExplicitDrag,
    ExplicitFriction,
    NoRedo,
    NoStaticFaceRule,
    StageCFL,
)

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb import analytic as an
from landlab_coulomb.analytic import G, thacker_planar_bowl
from landlab_coulomb.physics.basal_drag import drag_coefficient
from landlab_coulomb.scenes import thacker_bowl

RESULTS = Path(__file__).resolve().parent / "results"
#: Relative volume change that is round-off on these grids.
VOLUME_TOLERANCE = 1e-12
SWEEP_CFLS = (0.3, 0.45, 0.6, 0.75, 0.9, 0.99)
DEFAULT_CFL = 0.45


# -- scenes --------------------------------------------------------------------


def slab(theta, h, half=30, margin=10, v0=0.0, **options):
    """A uniform slab of bed-normal thickness ``h`` on a plane of ``theta``
    degrees falling in +x, 2 half + 1 one-metre cells long with ``margin`` dry
    cells on each side, on the looped strip of ``cfl_wave_speed.strip``
    (closed ends). Returns ``(grid, flow, centre, cos_theta)``; ``centre``
    marks the three middle cells, which no edge wave reaches in these runs.
    ``internal_friction_angle`` defaults to ``bed_friction_angle``, so that
    k = 1 (25): with k_act < 1 the implicit earth-pressure chain would carry
    the slab's ends to its centre at once (3.9e-3 m/s in the friction case).
    """
    options.setdefault(
        "internal_friction_angle", options.get("bed_friction_angle", 30.0)
    )
    grid, x = cws.strip(2 * half + 1 + 2 * margin, 1.0)
    along = x - (half + margin + 0.5)
    cos_t = math.cos(math.radians(theta))
    grid.at_node["topographic__elevation"][:] = -math.tan(math.radians(theta)) * x
    inside = np.abs(along) <= half
    inside[grid.boundary_nodes] = False
    grid.at_node["mass_flow__thickness"][inside] = h / cos_t
    grid.at_node["mass_flow__x_velocity"][inside] = v0 * cos_t
    flow = CoulombMixtureFlow(grid, **options)
    return grid, flow, inside & (np.abs(along) <= 1.0), cos_t


def cone(n=41, dx=0.5, apex=2.0, phi=30.0, slope_fraction=0.6):
    """A cone of surface slope ``slope_fraction tan(phi)`` on a flat bed: the
    stable pile of ``tests/test_static_and_energy.py``."""
    grid = RasterModelGrid((n, n), xy_spacing=dx)
    radius = np.hypot(
        grid.x_of_node - grid.x_of_node.mean(), grid.y_of_node - grid.y_of_node.mean()
    )
    slope = slope_fraction * math.tan(math.radians(phi))
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_field(
        "mass_flow__thickness", np.maximum(apex - slope * radius, 0.0), at="node"
    )
    return grid


def bowl_flow(cells, **options):
    """Thacker's bowl with the options of ``thacker_bowl.py``: the classical
    equations, no friction, curvature or lateral viscosity."""
    grid = thacker_bowl(cells)
    flow = CoulombMixtureFlow(
        grid,
        bed_friction_angle=0.0,
        earth_pressure="hydrostatic",
        curvature=False,
        lateral_viscous_stress=False,
        terrain_metric=False,
        **options,
    )
    return grid, flow


BOWL_PERIOD = 2.0 * math.pi / math.sqrt(2.0 * G * 0.1)


def bowl_l1(grid, t):
    """Relative L1 error of the depth against Thacker's solution at ``t``."""
    exact, *_ = thacker_planar_bowl(grid.x_of_node, grid.y_of_node, t)
    core = grid.core_nodes
    h = grid.at_node["mass_flow__thickness"][core]
    return float(np.abs(h - exact[core]).sum() / exact[core].sum())


def speed_bound(grid):
    """``|u_0| + sqrt(2 g drop) + 2 sqrt(g H_0)`` of the grid's initial state,
    ``drop`` from the highest wet cell to the lowest core cell: no flow can go
    faster than its initial speed, its free fall and the dam-break front speed
    of its deepest part (``cfl_wave_speed.py``)."""
    at = grid.at_node
    h = at["mass_flow__thickness"]
    z = at["topographic__elevation"]
    speed0 = np.hypot(
        at.get("mass_flow__x_velocity", np.zeros_like(h)),
        at.get("mass_flow__y_velocity", np.zeros_like(h)),
    ).max()
    drop = z[h > 0.0].max() - z[grid.core_nodes].min()
    return float(speed0 + math.sqrt(2.0 * G * drop) + 2.0 * math.sqrt(G * h.max()))


def relative_volume_change(flow, volume0):
    return (flow.volume + flow.outflow_volume - volume0) / volume0


def _backend(variant):
    return {} if variant is None else {"backend": variant}


def _series(points):
    return [[float(t) for t, _ in points], [float(v) for _, v in points]]


# -- cases ------------------------------------------------------------------------
# Each case returns {"naive": measures, "ours": measures, ...}; a measures dict
# has "value" (the plotted number) and "passes" (the criterion).


def case_earth_pressure(quick):
    """The column collapse of ``earth_pressure_stability.py`` under refinement."""
    resolutions = (8, 16, 32) if quick else (8, 16, 32, 64)
    max_time = 3.0 if quick else 30.0
    out = {}
    for side, method in (("naive", "coulomb_explicit_switch"), ("ours", "coulomb")):
        cases = [eps.run_case(method, n, max_time) for n in resolutions]
        conv = eps.convergence(cases)
        volume = max(abs(c["volume_error"]) for c in cases)
        still = all(c.get("rest_check", {}).get("still_at_rest", False) for c in cases)
        out[side] = {
            "at_rest": [c["at_rest"] for c in cases],
            "time_s": [c["time_s"] for c in cases],
            "max_thickness_m": conv["max_thickness_m"]["values"],
            "runout_99_m": conv["runout_99_m"]["values"],
            "max_thickness_changes_m": conv["max_thickness_m"]["changes"],
            "runout_changes_m": conv["runout_99_m"]["changes"],
            "volume_error": volume,
            "run_time_s": sum(c["run_time_s"] for c in cases),
            "value": float(np.mean([c["at_rest"] for c in cases])),
            "passes": bool(
                conv["criterion_holds"] and volume < VOLUME_TOLERANCE and still
            ),
        }
    dxs = [1.0 / n for n in resolutions]
    return out | {
        "scene": f"1 m x 1 m dry column against a wall, phi_int 40, phi_bed 30 deg, "
        f"dx = L0/{resolutions[0]} ... L0/{resolutions[-1]}, at most {max_time:g} s",
        "naive_method": "explicit switch of k_act/k_pass on the sign of the strain "
        "rate at the start of the stage (explicit_switch.py)",
        "our_method": "implicit bounded inter-cell projection (default)",
        "measure": "fraction of resolutions at rest; max H and 99 % runout",
        "criterion": "every resolution at rest (and still at rest 0.5 s later), the "
        "changes of max H and of the 99 % runout each smaller than the last, "
        f"volume to {VOLUME_TOLERANCE:g}",
        "plot": {
            "kind": "series",
            "xlabel": "dx (m)",
            "ylabel": "max thickness H (m)",
            "xscale": "log",
            "naive": [dxs, out["naive"]["max_thickness_m"]],
            "ours": [dxs, out["ours"]["max_thickness_m"]],
        },
    }


def case_basal_friction(quick):
    """A slab on 20 degrees with phi_bed 30 deg released at 2 m/s: it must stop
    at t* of (46) and stay exactly at rest."""
    theta, phi, v0, chunk = 20.0, 30.0, 2.0, 0.01
    t_star = float(an.arrest_time(v0, 1.0, theta, phi))
    duration = t_star + (0.5 if quick else 2.0)
    out = {}
    for side, variant in (("naive", ExplicitFriction()), ("ours", None)):
        grid, flow, centre, cos_t = slab(
            theta, 1.0, v0=v0, bed_friction_angle=phi, **_backend(variant)
        )
        h = grid.at_node["mass_flow__thickness"]
        # Twenty cells about the centre: uniform, and no edge wave reaches them.
        middle = np.abs(grid.x_of_node - grid.x_of_node[centre].mean()) <= 10.0
        start = time.process_time()
        points, t_stop, before, residual, creep = [], None, 0.0, 0.0, 0.0
        held, previous = None, v0
        while flow.time < duration - 1e-9:
            # One sub-step per chunk (the CFL step is longer), so that the
            # speeds read are those of every step.
            flow.run_one_step(chunk)
            along = grid.at_node["mass_flow__x_velocity"][centre] / cos_t
            speed = float(np.abs(along).max())
            points.append((flow.time, speed))
            if flow.time < t_star:
                exact = float(
                    an.translational_velocity(
                        flow.time, 1.0, theta, phi, initial_velocity=v0
                    )
                )
                before = max(before, float(np.abs(along - exact).max()))
            if t_stop is None and speed == 0.0:
                t_stop = flow.time
            if flow.time >= t_star + chunk:
                residual = max(residual, speed)
                # Creep: the centre's displacement after arrest (trapezoid).
                creep += 0.5 * (previous + float(along.mean())) * chunk
                if held is None:
                    held = h[middle].copy()
            previous = float(along.mean())
        unchanged = bool(np.array_equal(h[middle], held))
        out[side] = {
            "arrest_time_s": t_stop,
            "speed_error_before_arrest_m_per_s": before,
            "residual_speed_m_per_s": residual,
            "creep_m": creep,
            "middle_unchanged_after_arrest": unchanged,
            "substeps": int(flow.substep_count),
            "run_time_s": time.process_time() - start,
            "value": residual,
            "passes": bool(
                t_stop is not None
                and t_star <= t_stop < t_star + chunk + 1e-9
                and residual == 0.0
                and creep == 0.0
                and unchanged
                and before < 1e-9 * v0
            ),
            "series": _series(points),
        }
    return out | {
        "scene": f"uniform 1 m slab on {theta:g} deg, phi_bed = phi_int = {phi:g} "
        f"deg, v0 = {v0:g} m/s, 1 m cells, read at the centre every {chunk:g} s "
        f"(one sub-step) for {duration:.2f} s; exact arrest t* = {t_star:.4f} s",
        "naive_method": "explicit Coulomb force -dt a sgn(u*) (ExplicitFriction)",
        "our_method": "projection |u| <- max(0, |u*| - dt a) in each stage (default)",
        "measure": "largest centre speed after t* + one chunk (m/s)",
        "criterion": "speed follows (46) to 1e-9 v0 before t*, is exactly 0 from "
        "the first read after t* on, the centre does not creep and the middle "
        "20 m of the slab stay bit for bit",
        "exact_arrest_time_s": t_star,
        "plot": {
            "kind": "series",
            "xlabel": "t (s)",
            "ylabel": "centre speed (m/s)",
            "naive": out["naive"]["series"],
            "ours": out["ours"]["series"],
            "vline": t_star,
        },
    }


def case_static_face(quick):
    """The stable cone of the tests (slope 0.6 tan 30, apex 2 m, 0.5 m cells)."""
    duration = 5.0 if quick else 20.0
    out = {}
    for side, variant in (("naive", NoStaticFaceRule()), ("ours", None)):
        grid = cone()
        h0 = grid.at_node["mass_flow__thickness"].copy()
        flow = CoulombMixtureFlow(grid, **_backend(variant))
        start = time.process_time()
        flow.run_one_step(duration)
        h = grid.at_node["mass_flow__thickness"]
        change = float(np.abs(h - h0).max())
        speed = float(grid.at_node["mass_flow__max_speed"].max())
        out[side] = {
            "max_thickness_change_m": change,
            "apex_m": float(h.max()),
            "wet_cells": int(np.count_nonzero(h > 0.0)),
            "initial_wet_cells": int(np.count_nonzero(h0 > 0.0)),
            "max_speed_m_per_s": speed,
            "at_rest": bool(flow.is_at_rest),
            "substeps": int(flow.substep_count),
            "run_time_s": time.process_time() - start,
            "value": change,
            "passes": bool(change == 0.0 and speed == 0.0 and flow.is_at_rest),
        }
    return out | {
        "scene": f"cone of surface slope 0.6 tan 30 deg, apex 2 m, 41 x 41 cells of "
        f"0.5 m, flat bed, phi_bed 30 deg, {duration:g} s",
        "naive_method": "plain HLL flux on every face, also between cells at rest "
        "(NoStaticFaceRule: a 1e-300 m/s velocity hides the rest from the rule)",
        "our_method": "static-interface rule: no mass between held cells at rest "
        "(default)",
        "measure": "largest |H - H_0| (m)",
        "criterion": "H bit for bit unchanged, every recorded speed 0, at rest",
        "plot": {"kind": "bar", "ylabel": "max |H - H0| (m)", "yscale": "symlog"},
    }


def case_thin_mass(quick):
    """Thacker's bowl, frictionless, for one period."""
    cells = 50 if quick else 100
    tolerance = 1e-3
    out = {}
    for side, variant in (("naive", DeleteThinMass(tolerance)), ("ours", None)):
        grid, flow = bowl_flow(cells, **_backend(variant))
        volume0 = flow.volume
        start = time.process_time()
        points = [(0.0, 0.0)]
        for _ in range(16):
            flow.run_one_step(BOWL_PERIOD / 16)
            points.append((flow.time, relative_volume_change(flow, volume0)))
        change = relative_volume_change(flow, volume0)
        out[side] = {
            "relative_volume_change": change,
            "relative_l1": bowl_l1(grid, flow.time),
            "substeps": int(flow.substep_count),
            "run_time_s": time.process_time() - start,
            "value": abs(change),
            "passes": bool(abs(change) < VOLUME_TOLERANCE),
            "series": _series(points),
        }
    return out | {
        "scene": f"Thacker's planar bowl (a = 1, h0 = 0.1, sigma = 0.5), {cells}^2 "
        "cells, classical equations, no friction, one period",
        "naive_method": f"cells thinner than {tolerance:g} m (D-Claw's shipped dry "
        "tolerance) deleted after every sub-step (DeleteThinMass)",
        "our_method": "thin cells keep their mass, only their velocity is zeroed "
        "(default, dry_thickness 1e-6 m)",
        "measure": "|relative volume change| over one period",
        "criterion": f"closed bowl: volume conserved to {VOLUME_TOLERANCE:g}",
        "plot": {
            "kind": "series",
            "xlabel": "t (s)",
            "ylabel": "relative volume change",
            "naive": out["naive"]["series"],
            "ours": out["ours"]["series"],
        },
    }


#: The thin-slab release of the cfl_redo case and of the sweep; phi_int is the
#: default 35 deg (k_act < 1), with which the release keeps its thickness.
RELEASE = {
    "theta": 30.0,
    "h": 0.05,
    "phi": 20.0,
    "phi_int": 35.0,
    "half": 15,
    "margin": 60,
}


def release_run(variant, cfl, duration):
    """The thin slab released on 30 degrees: CFL, volume, NaN, thickening, speed."""
    r = RELEASE
    grid, flow, centre, cos_t = slab(
        r["theta"],
        r["h"],
        half=r["half"],
        margin=r["margin"],
        bed_friction_angle=r["phi"],
        internal_friction_angle=r["phi_int"],
        backend=variant,
        cfl=cfl,
    )
    h0 = float(grid.at_node["mass_flow__thickness"].max())
    volume0 = flow.volume
    bound = speed_bound(grid)
    start = time.process_time()
    flow.run_one_step(duration)
    wall = time.process_time() - start
    h = grid.at_node["mass_flow__thickness"]
    exact = float(an.translational_velocity(duration, r["h"], r["theta"], r["phi"]))
    speed = float(grid.at_node["mass_flow__max_speed"].max())
    centre_speed = grid.at_node["mass_flow__x_velocity"][centre] / cos_t
    out = {
        "cfl": cfl,
        "largest_first_stage_cfl": variant.largest,
        "largest_accepted_cfl": variant.largest_accepted,
        "redone_steps": int(flow.redone_step_count),
        "substeps": int(flow.substep_count),
        "relative_volume_change": relative_volume_change(flow, volume0),
        "nan": cws.has_nan(grid),
        "thickening": float(h.max() / h0 - 1.0),
        "max_speed_m_per_s": speed,
        "speed_bound_m_per_s": bound,
        "centre_speed_error": float(np.abs(centre_speed / exact - 1.0).max()),
        "run_time_s": wall,
    }
    out["stable"] = bool(
        not out["nan"]
        and abs(out["relative_volume_change"]) < VOLUME_TOLERANCE
        and out["thickening"] < 1e-6
        and speed <= out["speed_bound_m_per_s"]
    )
    return out


def case_cfl_redo(quick):
    """The thin slab released at cfl 0.9: its first stages exceed CFL 1."""
    cfl, duration = 0.9, (2.0 if quick else 3.0)
    out = {}
    for side, variant in (("naive", NoRedo()), ("ours", StageCFL())):
        run = release_run(variant, cfl, duration)
        run["value"] = run["largest_accepted_cfl"]
        run["passes"] = bool(run["stable"] and run["largest_accepted_cfl"] <= 1.0)
        out[side] = run
    r = RELEASE
    return out | {
        "scene": f"{r['h'] * 100:g} cm slab, {2 * r['half'] + 1} cells of 1 m, "
        f"released from rest on {r['theta']:g} deg (phi_bed {r['phi']:g} deg), "
        f"cfl {cfl:g}, {duration:g} s: the step from the state at rest is too long "
        "for the state one stage later, at release and at both wet-dry fronts",
        "naive_method": "go on with a first stage above CFL 1 (NoRedo)",
        "our_method": "redo the step with dt = cfl / rate(U1) (default)",
        "measure": "largest CFL number of an accepted first stage",
        "criterion": "accepted CFL <= 1, no NaN, volume to 1e-12, the slab never "
        "thicker than at release (1e-6), speed below sqrt(2 g drop) + "
        "2 sqrt(g H0)",
        "plot": {"kind": "bar", "ylabel": "largest accepted CFL", "threshold": 1.0},
    }


def case_basal_drag(quick):
    """A 1 cm viscous layer on 30 degrees: the drag rate b = 3 v_f mu / (rho
    h^2) times the CFL step is about 4, above forward Euler's limit of 2."""
    theta, phi, h, mu, chunk = 30.0, 20.0, 0.01, 1.0, 0.25
    duration = 3.0 if quick else 5.0
    v_inf = float(an.translational_velocity(1e6, h, theta, phi, fluid_viscosity=mu))
    # b with the component's default v_f (0.4) and density (2000 kg/m3).
    rate = drag_coefficient(0.4, mu, 2000.0) / h**2
    out = {}
    for side in ("naive", "ours"):
        grid, flow, centre, cos_t = slab(
            theta, h, bed_friction_angle=phi, fluid_viscosity=mu
        )
        bound = speed_bound(grid) + v_inf
        if side == "naive":
            # The backend is set before the first step; the bound needs the grid.
            grid, flow, centre, cos_t = slab(
                theta,
                h,
                bed_friction_angle=phi,
                fluid_viscosity=mu,
                backend=ExplicitDrag(speed_limit=bound),
            )
        first_step = flow.calc_time_step()
        start = time.process_time()
        points, error, diverged = [], 0.0, None
        while flow.time < duration - 1e-9:
            try:
                flow.run_one_step(chunk)
            except Diverged as exc:
                diverged = f"{exc} in sub-step {flow.substep_count + 1}"
                break
            speed = grid.at_node["mass_flow__x_velocity"][centre] / cos_t
            exact = float(
                an.translational_velocity(flow.time, h, theta, phi, fluid_viscosity=mu)
            )
            points.append((flow.time, float(np.abs(speed).max())))
            error = max(error, float(np.abs(speed - exact).max()))
        out[side] = {
            "drag_rate_times_first_step": rate * first_step,
            "relative_speed_error": error / v_inf if diverged is None else math.inf,
            "diverged": diverged,
            "speed_bound_m_per_s": bound,
            "substeps": int(flow.substep_count),
            "run_time_s": time.process_time() - start,
            "series": _series(points),
        }
        out[side]["value"] = out[side]["relative_speed_error"]
        out[side]["passes"] = bool(diverged is None and error < 1e-9 * v_inf)
    return out | {
        "scene": f"uniform {h * 100:g} cm slab on {theta:g} deg, phi_bed {phi:g} deg, "
        f"mu = {mu:g} Pa s (b = 3 v_f mu / (rho h^2) = {rate:g} /s), released from "
        f"rest, {duration:g} s, read every {chunk:g} s; v_inf = {v_inf:.4f} m/s",
        "naive_method": "forward Euler drag u <- u_step - dt b u_old (ExplicitDrag)",
        "our_method": "exponential integration over the step (default)",
        "measure": "largest |u - u_(46)| / v_inf at the centre (inf: diverged)",
        "criterion": "speed below |u0| + sqrt(2 g drop) + 2 sqrt(g H) + v_inf "
        "throughout, and (46) to 1e-9 v_inf at every read",
        "terminal_speed_m_per_s": v_inf,
        "plot": {
            "kind": "series",
            "xlabel": "t (s)",
            "ylabel": "centre speed (m/s)",
            "naive": out["naive"]["series"],
            "ours": out["ours"]["series"],
            "yscale": "log",
        },
    }


def case_reconstruction(quick):
    """A 5 cm slab on 31 degrees with 1 m cells: dx tan(theta) = 12 H."""
    theta, h, duration = 31.0, 0.05, 1.0
    exact = float(an.translational_velocity(duration, h, theta, 0.0))
    out = {}
    for side, order in (("naive", 1), ("ours", 2)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            grid, flow, centre, cos_t = slab(
                theta, h, bed_friction_angle=0.0, order=order
            )
            start = time.process_time()
            flow.run_one_step(duration)
        speed = grid.at_node["mass_flow__x_velocity"][centre] / cos_t
        ratio = float(speed.mean() / exact)
        out[side] = {
            "speed_ratio": ratio,
            "coarse_grid_warning": any("order=1" in str(w.message) for w in caught),
            "substeps": int(flow.substep_count),
            "run_time_s": time.process_time() - start,
            "value": ratio,
            "passes": bool(abs(ratio - 1.0) < 1e-9),
        }
    return out | {
        "scene": f"uniform {h * 100:g} cm slab on {theta:g} deg, no friction, 1 m "
        f"cells (dx tan(theta) = {math.tan(math.radians(theta)) / h:.0f} H), "
        f"{duration:g} s from rest",
        "naive_method": "first-order hydrostatic reconstruction (order=1)",
        "our_method": "second order, reconstructed parallel to the bed (default)",
        "measure": "centre speed / (46)",
        "criterion": "(46) to 1e-9: a uniform slab on a plane is exact",
        "exact_speed_m_per_s": exact,
        "plot": {"kind": "bar", "ylabel": "speed / exact (46)", "threshold": 1.0},
    }


CASES = {
    "earth_pressure": case_earth_pressure,
    "basal_friction": case_basal_friction,
    "static_face": case_static_face,
    "thin_mass": case_thin_mass,
    "cfl_redo": case_cfl_redo,
    "basal_drag": case_basal_drag,
    "reconstruction": case_reconstruction,
}


# -- the CFL sweep ------------------------------------------------------------------


def sweep_bowl(cfl, quick):
    variant = StageCFL()
    grid, flow = bowl_flow(50 if quick else 100, backend=variant, cfl=cfl)
    volume0 = flow.volume
    bound = speed_bound(grid)
    flow.run_one_step(BOWL_PERIOD)
    return flow, grid, variant, volume0, bound, {"error": bowl_l1(grid, flow.time)}


def sweep_column(cfl, quick):
    variant = StageCFL()
    grid, flow, info = cws.column(16 if quick else 32, backend=variant, cfl=cfl)
    volume0 = flow.volume
    bound = speed_bound(grid)
    flow.run_until_rest(10.0)
    h = cws.profile(grid)
    return (
        flow,
        grid,
        variant,
        volume0,
        bound,
        {
            "error": None,
            "at_rest": bool(flow.is_at_rest),
            "dx_m": info["dx"],
            "runout_99_m": cws.runout(h, info["dx"], 0.99),
            "max_thickness_m": float(h.max()),
        },
    )


def sweep_cap(cfl, quick):
    variant = StageCFL()
    grid, flow, info = cws.cap(spacing=2.0 if quick else 1.0, backend=variant, cfl=cfl)
    volume0 = flow.volume
    bound = speed_bound(grid)
    flow.run_one_step(8.0)
    moments = cws.cap_moments(grid, info["xi"], flow.time)
    return (
        flow,
        grid,
        variant,
        volume0,
        bound,
        {
            "error": abs(moments["half_length_error"]),
            "centroid_error": moments["centroid_error"],
        },
    )


SWEEP_SCENES = {
    "Thacker's bowl (one period, relative L1 of H)": sweep_bowl,
    "column collapse (to rest; runout against cfl 0.3)": sweep_column,
    "Savage-Hutter cap, 8 s (|L / L_exact - 1|)": sweep_cap,
    "thin-slab release, 3 s (centre speed against (46))": None,
}


def sweep(quick):
    """Ours at every cfl of SWEEP_CFLS on every sweep scene."""
    results = {}
    for name, builder in SWEEP_SCENES.items():
        rows = []
        for cfl in SWEEP_CFLS:
            start = time.process_time()
            if builder is None:
                run = release_run(StageCFL(), cfl, 2.0 if quick else 3.0)
                row = {
                    k: run[k]
                    for k in (
                        "cfl",
                        "redone_steps",
                        "substeps",
                        "largest_accepted_cfl",
                        "relative_volume_change",
                        "nan",
                        "max_speed_m_per_s",
                        "speed_bound_m_per_s",
                        "thickening",
                    )
                }
                row["error"] = run["centre_speed_error"]
                row["stable"] = run["stable"]
            else:
                flow, grid, variant, volume0, bound, extra = builder(cfl, quick)
                speed = float(grid.at_node["mass_flow__max_speed"].max())
                row = {
                    "cfl": cfl,
                    "redone_steps": int(flow.redone_step_count),
                    "substeps": int(flow.substep_count),
                    "largest_accepted_cfl": variant.largest_accepted,
                    "relative_volume_change": relative_volume_change(flow, volume0),
                    "nan": cws.has_nan(grid),
                    "max_speed_m_per_s": speed,
                    "speed_bound_m_per_s": bound,
                    "unsettled_projections": int(flow.unsettled_projection_count),
                } | extra
                row["stable"] = bool(
                    not row["nan"]
                    and abs(row["relative_volume_change"]) < VOLUME_TOLERANCE
                    and speed <= bound
                    and row["unsettled_projections"] == 0
                    and row.get("at_rest", True)
                )
            row["run_time_s"] = time.process_time() - start
            rows.append(row)
        _accuracy(rows)
        results[name] = {"runs": rows, "largest_good_cfl": _largest_good(rows)}
        print(
            f"sweep {name}: largest stable and accurate cfl "
            f"{results[name]['largest_good_cfl']}",
            flush=True,
        )
    return results


#: Accuracy against the smallest cfl: an error at most this factor above it
#: (plus the absolute slack) is as accurate as the smallest step gives.
ACCURACY_FACTOR = 1.25
ACCURACY_SLACK = {"error": 1e-3, "max_thickness_m": 0.01}


def _accuracy(rows):
    """Mark each row accurate when its error stays within ACCURACY_FACTOR and
    ACCURACY_SLACK of the smallest cfl's; the column's (no exact solution)
    when its runout moves less than a cell and its max H less than 1 cm."""
    base = rows[0]
    for row in rows:
        if row["error"] is not None:
            row["accurate"] = bool(
                row["error"]
                <= ACCURACY_FACTOR * base["error"] + ACCURACY_SLACK["error"]
            )
        else:
            row["accurate"] = bool(
                abs(row["runout_99_m"] - base["runout_99_m"]) <= row["dx_m"]
                and abs(row["max_thickness_m"] - base["max_thickness_m"])
                <= ACCURACY_SLACK["max_thickness_m"]
            )


def _largest_good(rows):
    """The largest cfl up to which every run is stable and accurate."""
    good = None
    for row in rows:
        if not (row["stable"] and row["accurate"]):
            break
        good = row["cfl"]
    return good


# -- output -----------------------------------------------------------------------


def plot(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(results["cases"])
    fig, axes = plt.subplots(3, 3, figsize=(15, 12))
    colours = {"naive": "tab:red", "ours": "tab:blue"}
    for ax, name in zip(axes.flat, names, strict=False):
        case = results["cases"][name]
        spec = case["plot"]
        labels = {
            side: f"{side}: {'PASS' if case[side]['passes'] else 'FAIL'}"
            for side in ("naive", "ours")
        }
        if spec["kind"] == "series":
            for side in ("naive", "ours"):
                xs, ys = spec[side]
                ax.plot(xs, ys, "o-", ms=3, color=colours[side], label=labels[side])
            ax.set_xscale(spec.get("xscale", "linear"))
            if "vline" in spec:
                ax.axvline(spec["vline"], color="k", ls=":", lw=1, label="exact arrest")
            if spec.get("yscale") == "symlog":
                ax.set_yscale("symlog", linthresh=1e-3)
            elif "yscale" in spec:
                ax.set_yscale(spec["yscale"])
            ax.set_xlabel(spec["xlabel"])
        else:
            values = [case[side]["value"] for side in ("naive", "ours")]
            ax.bar(
                [labels["naive"], labels["ours"]],
                values,
                color=[colours["naive"], colours["ours"]],
            )
            if spec.get("yscale") == "symlog":
                ax.set_yscale("symlog", linthresh=1e-3)
            if "threshold" in spec:
                ax.axhline(spec["threshold"], color="k", ls="--", lw=1)
            ax.set_xlabel("PASS/FAIL: the criterion on each")
        ax.set_ylabel(spec["ylabel"])
        ax.set_title(name.replace("_", " "), fontsize=10)
        if spec["kind"] == "series":
            ax.legend(fontsize=7)
    ax = axes.flat[len(names)]
    for (name, entry), marker in zip(
        results["cfl_sweep"].items(), "osd^", strict=False
    ):
        rows = entry["runs"]
        errors = [
            r["error"] if r["error"] is not None else r["runout_99_m"] for r in rows
        ]
        base = errors[0]
        ax.plot(
            [r["cfl"] for r in rows],
            [e / base for e in errors],
            marker + "-",
            label=name.split(" (")[0],
        )
    ax.axvline(DEFAULT_CFL, color="k", ls=":", lw=1, label="default cfl")
    ax.set_xlabel("cfl")
    ax.set_ylabel("error (column: runout) / value at cfl 0.3")
    ax.set_title("CFL sweep of ours", fontsize=10)
    ax.legend(fontsize=7)
    ax = axes.flat[len(names) + 1]
    for name, entry in results["cfl_sweep"].items():
        rows = entry["runs"]
        ax.plot(
            [r["cfl"] for r in rows],
            [r["redone_steps"] for r in rows],
            "o-",
            label=name.split(" (")[0],
        )
    ax.set_xlabel("cfl")
    ax.set_ylabel("redone steps")
    ax.set_title("CFL sweep: redone (rejected) steps", fontsize=10)
    ax.legend(fontsize=7)
    fig.suptitle(f"Stability map: naive against ours ({results['mode']})")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _cell(value):
    """A table cell: 4 significant digits, yes/no, lists joined."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, list):
        return ", ".join(_cell(v) for v in value)
    return "—" if value is None else str(value).replace("|", "\\|")


def tables(results):
    """The Markdown tables of ``docs/stability_map.md``, from the results."""
    lines = [
        f"Command: `{results['command']}`. Machine: {results['machine']}; "
        f"{results['date']}; {results['numba_threads']} numba thread; "
        f"{results['timings']}; the whole map took {results['run_time_s']:.0f} s.",
        "",
        "| case | measured | naive | | ours | |",
        "|---|---|---|---|---|---|",
    ]
    for name, case in results["cases"].items():
        naive, ours = case["naive"], case["ours"]
        lines.append(
            f"| [{name}](#{name}) | {_cell(case['measure'])} | "
            f"{_cell(naive['value'])} | {'PASS' if naive['passes'] else 'FAIL'} | "
            f"{_cell(ours['value'])} | **{'PASS' if ours['passes'] else 'FAIL'}** |"
        )
    for name, case in results["cases"].items():
        lines += [
            "",
            f"### {name}",
            "",
            f"- Scene: {case['scene']}.",
            f"- Naive: {case['naive_method']}.",
            f"- Ours: {case['our_method']}.",
            f"- Criterion: {case['criterion']}.",
            "",
            "| quantity | naive | ours |",
            "|---|---|---|",
        ]
        skip = {"value", "series"}
        for key in case["ours"]:
            if key not in skip:
                lines.append(
                    f"| {key} | {_cell(case['naive'].get(key))} | "
                    f"{_cell(case['ours'][key])} |"
                )
    sweep = results.get("cfl_sweep")
    if sweep:
        lines += ["", "### CFL sweep of ours", ""]
        for name, entry in sweep.items():
            lines += [
                f"**{name}**: largest cfl stable and accurate at every cfl up to it: "
                f"{_cell(entry['largest_good_cfl'])}.",
                "",
                "| cfl | redone | sub-steps | largest accepted CFL | error | runout "
                "(m) | volume change | NaN | max speed / bound (m/s) | stable | "
                "accurate | CPU (s) |",
                "|---|---|---|---|---|---|---|---|---|---|---|---|",
            ]
            for row in entry["runs"]:
                lines.append(
                    f"| {row['cfl']} | {row['redone_steps']} | {row['substeps']} | "
                    f"{_cell(row['largest_accepted_cfl'])} | {_cell(row['error'])} | "
                    f"{_cell(row.get('runout_99_m'))} | "
                    f"{_cell(row['relative_volume_change'])} | {_cell(row['nan'])} | "
                    f"{_cell(row['max_speed_m_per_s'])} / "
                    f"{_cell(row['speed_bound_m_per_s'])} | {_cell(row['stable'])} | "
                    f"{_cell(row['accurate'])} | {_cell(row['run_time_s'])} |"
                )
            lines.append("")
        lines.append(
            f"Sweep criterion (every cfl stable, the default {DEFAULT_CFL} accurate): "
            f"{'PASS' if results['cfl_sweep_passes'] else 'FAIL'}."
        )
    lines.append("")
    lines.append(f"All of ours pass: **{_cell(results['all_ours_pass'])}**.")
    return "\n".join(lines) + "\n"


DOC = Path(__file__).resolve().parents[1] / "docs" / "stability_map.md"
BEGIN, END = "<!-- tables: begin -->", "<!-- tables: end -->"


def write_doc_tables(results, path=DOC):
    """Replace the generated block of the docs page with :func:`tables`."""
    text = path.read_text()
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    path.write_text(f"{head}{BEGIN}\n{tables(results)}{END}{tail}")


def _clean(value):
    """JSON-ready: no NaN/inf, floats rounded to 7 significant digits."""
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    if isinstance(value, float | np.floating):
        value = float(value)
        return float(f"{value:.7g}") if math.isfinite(value) else str(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def warm_up():
    """Compile (or load) every kernel the cases use, on tiny scenes."""
    for variant in (ExplicitFriction(), NoStaticFaceRule(), DeleteThinMass(), None):
        grid, flow = bowl_flow(10, **_backend(variant))
        flow.run_one_step(0.05)
    for variant in (ExplicitDrag(), None):
        slab(30.0, 0.01, half=3, margin=2, fluid_viscosity=1.0, **_backend(variant))[
            1
        ].run_one_step(0.1)
    for method in ("coulomb", "coulomb_explicit_switch"):
        eps.make_flow(eps.column_grid(4, length=2.0), method).run_one_step(0.05)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        slab(31.0, 0.05, half=3, margin=2, order=1)[1].run_one_step(0.1)


def run_map(quick=False, cases=None):
    """Run the cases (all, or the names in ``cases``) and the CFL sweep (when
    every case runs); returns the results dict."""
    warm_up()
    started = time.process_time()
    results = {
        "command": "NUMBA_NUM_THREADS=1 python benchmarks/stability_map.py"
        + (" --quick" if quick else ""),
        "mode": "quick" if quick else "full",
        "machine": f"{platform.platform()}, {os.cpu_count()} cores",
        "date": datetime.now(UTC).strftime("%Y-%m-%d"),
        "numba_threads": numba.get_num_threads(),
        "timings": "CPU seconds (process time) of one run, not medians, so only "
        "indicative; one numba thread, after a warm-up compile",
        "cases": {},
    }
    for name in cases or CASES:
        case = CASES[name](quick)
        results["cases"][name] = case
        print(
            f"{name:15s} naive {case['naive']['value']:.3g} "
            f"({'PASS' if case['naive']['passes'] else 'FAIL'}), ours "
            f"{case['ours']['value']:.3g} "
            f"({'PASS' if case['ours']['passes'] else 'FAIL'})",
            flush=True,
        )
    if cases is None:
        results["cfl_sweep"] = sweep(quick)
        default = [
            row
            for entry in results["cfl_sweep"].values()
            for row in entry["runs"]
            if row["cfl"] == DEFAULT_CFL
        ]
        everywhere = [
            row["stable"]
            for entry in results["cfl_sweep"].values()
            for row in entry["runs"]
        ]
        results["cfl_sweep_passes"] = bool(
            all(everywhere) and all(r["accurate"] for r in default)
        )
    results["all_ours_pass"] = bool(
        all(c["ours"]["passes"] for c in results["cases"].values())
        and results.get("cfl_sweep_passes", True)
    )
    results["run_time_s"] = time.process_time() - started
    return _clean(results)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--quick",
        action="store_true",
        help="small grids and short times (the CI version)",
    )
    args = parser.parse_args(argv)
    numba.set_num_threads(1)
    results = run_map(args.quick)
    RESULTS.mkdir(exist_ok=True)
    suffix = "_quick" if args.quick else ""
    path = RESULTS / f"stability_map{suffix}.json"
    path.write_text(json.dumps(results, indent=1))
    plot(results, RESULTS / f"stability_map{suffix}.png")
    if not args.quick and DOC.exists():
        write_doc_tables(results)
    print(
        f"wrote {path} and .png; all of ours pass: {results['all_ours_pass']}; "
        f"{results['run_time_s']:.1f} s"
    )
    return 0 if results["all_ours_pass"] else 1


if __name__ == "__main__":
    sys.exit(main())
