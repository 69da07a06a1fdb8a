"""Command-line runs of :class:`~landlab_coulomb.CoulombMixtureFlow` scenes.

``landlab-coulomb demo`` runs the synthetic valley of
:func:`landlab_coulomb.scenes.synthetic_valley` from release to rest;
``landlab-coulomb msh2021`` runs the 2021 Mount St. Helens debris flow of
:func:`landlab_coulomb.scenes.msh2021` and compares the result with the observed
DEM of Difference. Both print a progress bar (stderr) and a summary (stdout),
and write ``deposit_thickness.png`` and ``final_fields.nc`` to the output
folder.

Defaults. Both scenes use ``bed_friction_angle=30`` with an initial
pore-pressure ratio ``kappa`` carried by the flow as a ratio
(``pore_pressure_transport="ratio"``), so that the body keeps
``tan(phi_eff) = (1 - kappa) tan(phi_bed)`` until it drains:

* demo: ``kappa = 0.55``, ``phi_eff = 14.6`` degrees, no drainage; the release
  comes to rest on the fan.
* msh2021: ``kappa = 0.65``, ``phi_eff = 11.4`` degrees, chosen on this event
  (the best overlap with the observed changed cells in a sweep of ``kappa``
  from 0.5 to 0.7, and still the best threat score of 0.55 to 0.70 with the
  drainage below). ``hydraulic_diffusivity = 1e-5`` m2/s, the middle of the
  paper's range for debris-flow mixtures of sand and gravel (1e-7 to 1e-3,
  section 7), not chosen on this event: by (63) the metre-thick body
  keeps its pore pressure through the runout while films of a centimetre
  drain within seconds, regain ``phi_bed`` and stop. With D = 0 films on
  slopes steeper than ``phi_eff`` never stop (``docs/sensitivity.md``). It
  uses the component's ``dry_thickness`` (1e-6 m).

Transporting the pore pressure itself (``--pore-pressure-transport pressure``,
as in (59)) lets a spreading flow keep its source's pressure, so its thin
parts liquefy and run away unless they drain.
"""

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from .coulomb_mixture_flow import CoulombMixtureFlow
from .scenes import msh2021, synthetic_valley

__all__ = [
    "ProgressBar",
    "compare_with_observed",
    "format_comparison",
    "format_summary",
    "main",
    "plot_deposit",
    "run_to_rest",
    "runout",
    "summarize",
    "write_fields",
]

#: Friction defaults of the two commands (see the module docstring).
DEMO_DEFAULTS = {
    "bed_friction_angle": 30.0,
    "internal_friction_angle": 35.0,
    "earth_pressure": "coulomb",
    "pore_pressure_ratio": 0.55,
    "hydraulic_diffusivity": 0.0,
    "fluid_viscosity": 0.0,
    "basal_rheology": "coulomb",
    "turbulence_coefficient": 500.0,
    "dry_thickness": 1e-6,
    "max_time": 600.0,
    "pore_pressure_transport": "ratio",
}
MSH2021_DEFAULTS = {
    "bed_friction_angle": 30.0,
    "internal_friction_angle": 35.0,
    "earth_pressure": "coulomb",
    "pore_pressure_ratio": 0.65,
    "hydraulic_diffusivity": 1e-5,
    "fluid_viscosity": 0.0,
    "basal_rheology": "coulomb",
    "turbulence_coefficient": 500.0,
    "dry_thickness": 1e-6,
    "max_time": 600.0,
    "pore_pressure_transport": "ratio",
}


class ProgressBar:
    """A one-line text progress bar of simulated time.

    Parameters
    ----------
    total : float
        The value (simulated seconds) that fills the bar.
    stream : file_like, optional
        Where to draw (``sys.stderr`` by default).
    width : int, optional
        Number of characters in the bar.

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> bar = ProgressBar(10.0, stream=out, width=10)
    >>> bar.update(5.0, "running")
    >>> out.getvalue()
    '\\r[#####.....]    5.0 /   10.0 s  running'
    """

    def __init__(self, total, stream=None, width=30):
        self._total = float(total)
        self._stream = sys.stderr if stream is None else stream
        self._width = int(width)
        self._length = 0
        self._filled = -1
        # Redrawing only when the bar grows keeps logs (not a terminal) short.
        isatty = getattr(self._stream, "isatty", None)
        self._interactive = bool(isatty and isatty())

    def update(self, value, note="", fraction=None, force=False):
        """Redraw the bar at ``value`` with an optional ``note`` after it.

        ``fraction`` (in [0, 1]) overrides how much of the bar is filled. On a
        stream that is not a terminal the bar is redrawn only when it grows, or
        when ``force`` is true.
        """
        if fraction is None:
            fraction = value / self._total if self._total > 0 else 1.0
        fraction = min(max(fraction, 0.0), 1.0)
        filled = int(round(fraction * self._width))
        if not (self._interactive or force) and filled == self._filled:
            return
        self._filled = filled
        bar = "#" * filled + "." * (self._width - filled)
        line = f"[{bar}] {value:6.1f} / {self._total:6.1f} s  {note}".rstrip()
        padding = " " * max(self._length - len(line), 0)
        self._length = len(line)
        self._stream.write(f"\r{line}{padding}")
        self._stream.flush()

    def close(self):
        """End the line."""
        self._stream.write("\n")
        self._stream.flush()


def run_to_rest(flow, max_time, chunk=2.0, progress=None):
    """Run ``flow`` until it is at rest or ``max_time`` simulated seconds pass.

    Parameters
    ----------
    flow : CoulombMixtureFlow
        The component.
    max_time : float
        Most simulated seconds to run.
    chunk : float, optional
        Simulated seconds between progress updates.
    progress : ProgressBar, optional
        Bar to update after each chunk.

    Returns
    -------
    float or None
        Simulated time at which the flow came to rest, or None if it did not.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((10, 10), xy_spacing=1.0)
    >>> _ = grid.add_zeros("topographic__elevation", at="node")
    >>> h = grid.add_zeros("mass_flow__thickness", at="node")
    >>> h[grid.core_nodes[:8]] = 0.5
    >>> flow = CoulombMixtureFlow(grid, bed_friction_angle=25.0)
    >>> rest = run_to_rest(flow, 60.0)
    >>> rest is not None and rest < 60.0
    True
    """
    start = flow.time
    # A tolerance, so that rounding in the sum of sub-steps adds no sliver step.
    while flow.time - start < max_time * (1.0 - 1e-12):
        step = min(chunk, max_time - (flow.time - start))
        flow.run_until_rest(step)
        if progress is not None:
            speed = _current_speed(flow.grid)
            progress.update(flow.time - start, f"max speed now {speed:5.1f} m/s")
        if flow.is_at_rest:
            if progress is not None:
                progress.update(flow.time - start, "at rest", fraction=1.0, force=True)
            return flow.time - start
    if progress is not None:
        progress.update(flow.time - start, "not at rest", force=True)
    return None


def _current_speed(grid):
    u = grid.at_node["mass_flow__x_velocity"]
    v = grid.at_node["mass_flow__y_velocity"]
    return float(np.hypot(u, v).max())


def runout(grid, initial_thickness, final_thickness, fraction=0.99):
    """Runout distance, drop and ``H/L`` of a deposit.

    The runout ``L`` is the horizontal distance from the centroid of the release
    to the nearest circle around it that encloses ``fraction`` of the deposit
    volume (on core nodes). The drop ``H`` is the elevation of the release's
    centre of mass (bed plus half the thickness, volume-weighted) minus the bed
    elevation at the node where that fraction is reached.

    Parameters
    ----------
    grid : RasterModelGrid
        Grid with ``topographic__elevation`` (the bed).
    initial_thickness, final_thickness : array of float
        Thickness at nodes before and after the run (m).
    fraction : float, optional
        Fraction of the deposit volume the circle must enclose.

    Returns
    -------
    dict
        ``runout_m``, ``drop_m`` and ``h_over_l``; NaN if nothing is left.

    Examples
    --------
    A 1 m block released at x = 2 slides to x = 6, 4 m further and 2 m lower.

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 9))
    >>> z = 4.0 - 0.5 * grid.x_of_node
    >>> _ = grid.add_field("topographic__elevation", z, at="node")
    >>> before = np.where((grid.x_of_node == 2) & (grid.y_of_node == 1), 1.0, 0.0)
    >>> after = np.where((grid.x_of_node == 6) & (grid.y_of_node == 1), 1.0, 0.0)
    >>> runout(grid, before, after)
    {'runout_m': 4.0, 'drop_m': 2.5, 'h_over_l': 0.625}
    """
    core = grid.core_nodes
    h0 = np.asarray(initial_thickness)[core]
    h1 = np.asarray(final_thickness)[core]
    x = grid.x_of_node[core]
    y = grid.y_of_node[core]
    z = grid.at_node["topographic__elevation"][core]
    if h0.sum() <= 0.0 or h1.sum() <= 0.0:
        return {"runout_m": math.nan, "drop_m": math.nan, "h_over_l": math.nan}
    x0 = float((h0 * x).sum() / h0.sum())
    y0 = float((h0 * y).sum() / h0.sum())
    z0 = float((h0 * (z + 0.5 * h0)).sum() / h0.sum())

    distance = np.hypot(x - x0, y - y0)
    order = np.argsort(distance, kind="stable")
    enclosed = np.cumsum(h1[order])
    k = int(np.searchsorted(enclosed, fraction * enclosed[-1]))
    far = order[min(k, order.size - 1)]
    length = float(distance[far])
    drop = z0 - float(z[far])
    ratio = drop / length if length > 0.0 else math.nan
    return {"runout_m": length, "drop_m": drop, "h_over_l": ratio}


def summarize(
    flow,
    grid,
    initial_volume,
    initial_thickness,
    time_to_rest,
    wall_time,
    max_time,
):
    """The numbers reported after a run, as a dict.

    Parameters
    ----------
    flow : CoulombMixtureFlow
        The component after the run.
    grid : RasterModelGrid
        Its grid.
    initial_volume : float
        Volume released (m3).
    initial_thickness : array of float
        Thickness at nodes before the run (m).
    time_to_rest : float or None
        Simulated seconds to rest, None if not at rest.
    wall_time : float
        Wall-clock seconds of the run.
    max_time : float
        Simulated seconds allowed.

    Returns
    -------
    dict
        ``released_volume_m3``, ``runout_m``, ``drop_m``, ``h_over_l``,
        ``max_speed_m_s``, ``time_to_rest_s`` (None if not at rest),
        ``simulated_time_s``, ``max_time_s``, ``wall_time_s``,
        ``final_volume_m3``, ``outflow_volume_m3`` and ``volume_balance`` (the
        relative error ``(final + outflow - initial) / initial``).
    """
    final = grid.at_node["mass_flow__thickness"]
    summary = {"released_volume_m3": float(initial_volume)}
    summary.update(runout(grid, initial_thickness, final))
    summary["max_speed_m_s"] = float(
        grid.at_node["mass_flow__max_speed"][grid.core_nodes].max()
    )
    summary["time_to_rest_s"] = None if time_to_rest is None else float(time_to_rest)
    summary["simulated_time_s"] = float(flow.time)
    summary["max_time_s"] = float(max_time)
    summary["wall_time_s"] = float(wall_time)
    summary["final_volume_m3"] = flow.volume
    summary["outflow_volume_m3"] = flow.outflow_volume
    summary["volume_balance"] = (
        (flow.volume + flow.outflow_volume - initial_volume) / initial_volume
        if initial_volume > 0
        else 0.0
    )
    return summary


def format_summary(summary):
    """The summary of :func:`summarize` as printable lines.

    Examples
    --------
    >>> text = format_summary({
    ...     "released_volume_m3": 1000.0, "runout_m": 50.0, "drop_m": 20.0,
    ...     "h_over_l": 0.4, "max_speed_m_s": 3.0, "time_to_rest_s": None,
    ...     "simulated_time_s": 10.0, "max_time_s": 10.0, "wall_time_s": 0.5,
    ...     "final_volume_m3": 990.0, "outflow_volume_m3": 10.0,
    ...     "volume_balance": 0.0,
    ... })
    >>> print(text.splitlines()[4])
    time to rest        : not at rest after 10 s
    """
    rest = summary["time_to_rest_s"]
    rest_text = (
        f"not at rest after {summary['max_time_s']:g} s"
        if rest is None
        else f"{rest:.1f} s"
    )
    lines = [
        f"released volume     : {summary['released_volume_m3']:.4g} m3",
        f"runout (99% volume) : {summary['runout_m']:.0f} m from the release centroid",
        f"drop, H/L           : {summary['drop_m']:.0f} m, "
        f"H/L = {summary['h_over_l']:.3f}",
        f"max speed           : {summary['max_speed_m_s']:.1f} m/s",
        f"time to rest        : {rest_text}",
        f"wall time           : {summary['wall_time_s']:.1f} s",
        f"volume balance      : {summary['final_volume_m3']:.6g} m3 in grid + "
        f"{summary['outflow_volume_m3']:.4g} m3 out vs "
        f"{summary['released_volume_m3']:.6g} m3 released "
        f"(relative error {summary['volume_balance']:.1e})",
    ]
    return "\n".join(lines)


def compare_with_observed(grid, initial_thickness, threshold=0.1):
    """The model's change map and ``MassWastingRunout``'s, each scored against
    the observed DoD by one rule.

    The modelled elevation change is ``final - initial`` thickness (the bed does
    not change). ``MassWastingRunout`` runs with its tutorial parameters on the
    same pre-event surface and release
    (:func:`~landlab_coulomb.scoring.run_mass_wasting_runout`). Both maps and
    ``observed__elevation_change`` are classified with the same ``threshold``
    over the core nodes, and runouts are measured from the release's crown
    (:func:`~landlab_coulomb.scoring.score_change_maps`).

    Parameters
    ----------
    grid : RasterModelGrid
        Grid after the run, before ``deposit()``, with ``mass_flow__thickness``,
        ``topographic__elevation`` and ``observed__elevation_change``.
    initial_thickness : array of float
        Thickness before the run (m): the release.
    threshold : float, optional
        Smallest |change| (m) that counts, in every map.

    Returns
    -------
    dict
        ``{"CoulombMixtureFlow": score, "MassWastingRunout": score}``, each a
        :class:`~landlab_coulomb.scoring.ChangeMapScore`.
    """
    from .scoring import run_mass_wasting_runout, score_change_maps

    release = np.asarray(initial_thickness, dtype=float)
    surface = grid.at_node["topographic__elevation"] + release
    observed = grid.at_node["observed__elevation_change"]
    changes = {
        "CoulombMixtureFlow": grid.at_node["mass_flow__thickness"] - release,
        "MassWastingRunout": run_mass_wasting_runout(grid, release, surface)[0],
    }
    return {
        name: score_change_maps(
            change,
            observed,
            grid,
            threshold=threshold,
            source=release > 0.0,
            elevation=surface,
        )
        for name, change in changes.items()
    }


def format_comparison(comparison):
    """The scores of :func:`compare_with_observed` as printable lines.

    Examples
    --------
    >>> from landlab_coulomb.scoring import SCORE_FIELDS, ChangeMapScore
    >>> values = dict.fromkeys(SCORE_FIELDS, 0.0)
    >>> values.update(threshold=0.1, hits=126, false_alarms=41, misses=98)
    >>> values.update(threat_score=0.475, heidke_skill_score=0.61)
    >>> print(format_comparison({"CoulombMixtureFlow": ChangeMapScore(**values)}))
    scored at |change| > 0.1 m in each map and the DoD (core nodes):
                          hits  false alarms  misses  threat  Heidke  runout (m)
      CoulombMixtureFlow   126            41      98   0.475   0.610           0
    """
    threshold = next(iter(comparison.values())).threshold
    lines = [
        f"scored at |change| > {threshold:g} m in each map and the DoD (core nodes):",
        f"  {'':<18} {'hits':>5} {'false alarms':>13} {'misses':>7} "
        f"{'threat':>7} {'Heidke':>7} {'runout (m)':>11}",
    ]
    for name, score in comparison.items():
        lines.append(
            f"  {name:<18} {score.hits:>5} {score.false_alarms:>13} "
            f"{score.misses:>7} {score.threat_score:>7.3f} "
            f"{score.heidke_skill_score:>7.3f} {score.modelled_runout:>11.0f}"
        )
    return "\n".join(lines)


def plot_deposit(
    grid,
    path,
    title="Deposit thickness",
    threshold=0.1,
    outlines=(),
    vertical_exaggeration=1.0,
    contour_interval=None,
):
    """Save a map of ``mass_flow__thickness`` over a hillshade of the bed.

    Parameters
    ----------
    grid : RasterModelGrid
        Grid with ``topographic__elevation`` and ``mass_flow__thickness``.
    path : str or path
        Image file to write.
    title : str, optional
        Plot title.
    threshold : float, optional
        Thinner deposit (m) is left transparent.
    outlines : sequence of (array of bool, str, str), optional
        ``(nodes, colour, label)`` of areas to outline, e.g. the release or the
        observed changed cells.
    vertical_exaggeration : float, optional
        Vertical exaggeration of the hillshade.
    contour_interval : float, optional
        Elevation (m) between thin contour lines of the bed; none if omitted.
    """
    import matplotlib.pyplot as plt
    from landlab.plot import imshowhs_grid
    from matplotlib.lines import Line2D

    thickness = grid.at_node["mass_flow__thickness"]
    rows, cols = grid.shape
    fig = plt.figure(figsize=(10.0, 10.0 * rows / cols + 1.5))
    imshowhs_grid(
        grid,
        "topographic__elevation",
        plot_type="Drape1",
        drape1=thickness,
        thres_drape1=threshold,
        cmap="viridis",
        vertical_exa=vertical_exaggeration,
        var_name="Deposit thickness",
        var_units="m",
        grid_units=("m", "m"),
        color_for_closed=None,
        cbar_loc="lower right",
    )
    ax = fig.axes[0]
    ax.set_title(title)
    x = grid.x_of_node.reshape(grid.shape)
    y = grid.y_of_node.reshape(grid.shape)
    if contour_interval:
        z = grid.at_node["topographic__elevation"]
        usable = grid.status_at_node != grid.BC_NODE_IS_CLOSED
        levels = np.arange(
            np.floor(z[usable].min() / contour_interval) * contour_interval,
            z[usable].max() + contour_interval,
            contour_interval,
        )
        ax.contour(
            x, y, z.reshape(grid.shape), levels=levels, colors="0.3",
            linewidths=0.4, alpha=0.6,
        )  # fmt: skip
    handles = []
    for nodes, colour, label in outlines:
        mask = np.asarray(nodes, dtype=float).reshape(grid.shape)
        if not np.any(mask):
            continue
        ax.contour(
            x,
            y,
            mask,
            levels=[0.5],
            colors=colour,
            linewidths=1.0,
        )
        handles.append(Line2D([], [], color=colour, label=label))
    if handles:
        ax.legend(handles=handles, loc="upper right", fontsize=9)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def write_fields(grid, path, time=None):
    """Write the grid's node fields to netCDF with Landlab's writer."""
    from landlab.io.netcdf import to_netcdf

    to_netcdf(grid, path, include="at_node:*", time=time)


def _parameter(args, defaults, name):
    """The command-line value of ``name``, or the scene default if not given."""
    value = getattr(args, name)
    return defaults[name] if value is None else value


def _simulate(grid, args, defaults, progress):
    """Build the component, run it to rest; return (flow, h0, V0, rest, wall)."""
    max_time = _parameter(args, defaults, "max_time")
    initial_thickness = grid.at_node["mass_flow__thickness"].copy()
    start = time.perf_counter()
    flow = CoulombMixtureFlow(
        grid,
        **{name: _parameter(args, defaults, name) for name, _, _ in _SCENE_OPTIONS},
        order=2,
    )
    initial_volume = flow.volume
    bar = ProgressBar(max_time) if progress else None
    try:
        rest = run_to_rest(flow, max_time, chunk=args.chunk, progress=bar)
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - start
    return flow, initial_thickness, initial_volume, rest, wall


def _describe(args, defaults, scene):
    """One line naming the scene and the parameters of the run."""
    friction = _parameter(args, defaults, "bed_friction_angle")
    kappa = _parameter(args, defaults, "pore_pressure_ratio")
    tan_effective = (1.0 - kappa) * math.tan(math.radians(friction))
    effective = math.degrees(math.atan(tan_effective))
    return (
        f"{scene}: bed friction angle {friction:g} deg, pore-pressure ratio "
        f"{kappa:g} (effective friction angle {effective:.1f} deg), "
        f"{_parameter(args, defaults, 'pore_pressure_transport')} transport, "
        f"D {_parameter(args, defaults, 'hydraulic_diffusivity'):g} m2/s, "
        f"mu {_parameter(args, defaults, 'fluid_viscosity'):g} Pa s, "
        "dry thickness "
        f"{_parameter(args, defaults, 'dry_thickness'):g} m, max time "
        f"{_parameter(args, defaults, 'max_time'):g} s"
    )


def _run_scene(args, grid, defaults, scene):
    """Run a scene and print its summary; return (summary, h0, flow)."""
    print(_describe(args, defaults, scene))
    flow, h0, v0, rest, wall = _simulate(grid, args, defaults, not args.no_progress)
    max_time = _parameter(args, defaults, "max_time")
    summary = summarize(flow, grid, v0, h0, rest, wall, max_time)
    print(format_summary(summary))
    return summary, h0, flow


def _write_outputs(grid, flow, args, title, outlines, **plot_options):
    """Write the PNG (unless --no-plot) and the netCDF; print their paths."""
    out = Path(args.output_dir)
    out.mkdir(parents=True, exist_ok=True)
    if not args.no_plot:
        plot_deposit(
            grid,
            out / "deposit_thickness.png",
            title=title,
            outlines=outlines,
            **plot_options,
        )
        print(f"wrote {out / 'deposit_thickness.png'}")
    write_fields(grid, out / "final_fields.nc", time=flow.time)
    print(f"wrote {out / 'final_fields.nc'}")


def _flow_path(grid, threshold=0.1):
    """Nodes the flow covered with more than ``threshold`` metres at some time."""
    return grid.at_node["mass_flow__max_thickness"] > threshold


def _run_demo(args):
    grid = synthetic_valley(spacing=args.spacing)
    rows, cols = grid.shape
    scene = f"synthetic valley, {rows} x {cols} nodes of {args.spacing:g} m"
    summary, h0, flow = _run_scene(args, grid, DEMO_DEFAULTS, scene)
    outlines = [
        (h0 > 0.1, "tab:orange", "release (> 0.1 m)"),
        (_flow_path(grid), "tab:cyan", "flow path (max thickness > 0.1 m)"),
    ]
    title = "Synthetic valley: debris-flow deposit"
    _write_outputs(
        grid, flow, args, title, outlines,
        vertical_exaggeration=1.5, contour_interval=50.0,
    )  # fmt: skip
    return summary


def _run_msh2021(args):
    grid = msh2021(args.data_dir)
    rows, cols = grid.shape
    scene = f"Mount St. Helens 2021, {rows} x {cols} nodes of 10 m"
    summary, h0, flow = _run_scene(args, grid, MSH2021_DEFAULTS, scene)
    comparison = compare_with_observed(grid, h0, threshold=args.threshold)
    for name, score in comparison.items():
        summary[name] = score
    print(format_comparison(comparison))
    observed = grid.at_node["observed__elevation_change"] != 0.0
    outlines = [
        (h0 > 0.0, "tab:orange", "source cells"),
        (_flow_path(grid), "tab:cyan", "modelled flow path (max thickness > 0.1 m)"),
        (observed, "red", "observed change (DoD)"),
    ]
    title = "Mount St. Helens 2021: modelled deposit"
    _write_outputs(
        grid, flow, args, title, outlines,
        vertical_exaggeration=3.0, contour_interval=20.0,
    )  # fmt: skip
    return summary


# Scene parameters that the command line may override: (name, help, options).
_SCENE_OPTIONS = (
    ("bed_friction_angle", "basal friction angle, degrees", {"type": float}),
    ("internal_friction_angle", "internal friction angle, degrees", {"type": float}),
    (
        "earth_pressure",
        "lateral stress: k_act/pass and transverse shear, or k = 1",
        {"choices": ("coulomb", "hydrostatic")},
    ),
    ("pore_pressure_ratio", "initial pore-pressure ratio kappa", {"type": float}),
    (
        "pore_pressure_transport",
        "what the flow carries: the pore-pressure ratio or the pressure itself",
        {"choices": ("ratio", "pressure")},
    ),
    (
        "hydraulic_diffusivity",
        "D of the bed-normal pore-pressure diffusion (59), m2/s",
        {"type": float},
    ),
    ("fluid_viscosity", "pore-fluid viscosity mu, Pa s", {"type": float}),
    (
        "basal_rheology",
        "basal resistance: Coulomb friction, or with Voellmy's turbulent term",
        {"choices": ("coulomb", "voellmy")},
    ),
    (
        "turbulence_coefficient",
        "Voellmy's xi of --basal-rheology voellmy, m/s2",
        {"type": float},
    ),
    (
        "dry_thickness",
        "thickness below which a cell has no velocity, m",
        {"type": float},
    ),
)


def _shown(value):
    return f"{value:g}" if isinstance(value, float) else str(value)


def _parser():
    parser = argparse.ArgumentParser(
        prog="landlab-coulomb",
        description="Run CoulombMixtureFlow scenes to rest and summarize them.",
    )
    commands = parser.add_subparsers(dest="command", required=True)

    def common(sub, output, defaults):
        sub.add_argument(
            "--output-dir",
            default=output,
            help=f"folder for deposit_thickness.png and final_fields.nc "
            f"(default {output})",
        )
        sub.add_argument(
            "--max-time",
            type=float,
            default=None,
            help=f"most simulated seconds (default {defaults['max_time']:g})",
        )
        sub.add_argument("--no-plot", action="store_true", help="skip the PNG")
        sub.add_argument(
            "--no-progress", action="store_true", help="no progress bar on stderr"
        )
        for name, help_text, kwargs in _SCENE_OPTIONS:
            sub.add_argument(
                "--" + name.replace("_", "-"),
                default=None,
                help=f"{help_text} (default {_shown(defaults[name])})",
                **kwargs,
            )
        sub.add_argument(
            "--chunk",
            type=float,
            default=2.0,
            help="simulated seconds between progress updates (default 2)",
        )

    demo = commands.add_parser("demo", help="synthetic valley from release to rest")
    common(demo, "demo_output", DEMO_DEFAULTS)
    demo.add_argument(
        "--spacing", type=float, default=10.0, help="grid spacing, m (default 10)"
    )
    demo.set_defaults(run=_run_demo)

    msh = commands.add_parser(
        "msh2021", help="2021 Mount St. Helens debris flow, compared with the DoD"
    )
    common(msh, "msh2021_output", MSH2021_DEFAULTS)
    msh.add_argument(
        "--data-dir",
        default=None,
        help="data folder holding msh2021/ (default: $LANDLAB_COULOMB_DATA or "
        "shared/data beside the repository)",
    )
    msh.add_argument(
        "--threshold",
        type=float,
        default=0.1,
        help="smallest modelled change counted as changed, m (default 0.1)",
    )
    msh.set_defaults(run=_run_msh2021)
    return parser


def main(argv=None):
    """Entry point of ``landlab-coulomb``.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (``sys.argv[1:]`` when omitted).

    Returns
    -------
    int
        Exit status (0 on success).
    """
    args = _parser().parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    try:
        args.run(args)
    except FileNotFoundError as error:
        print(f"landlab-coulomb: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
