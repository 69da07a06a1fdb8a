"""An example landscape-evolution model with debris flows.

A small Landlab landscape-evolution model (LEM): rock uplift, flow routing
(``FlowAccumulator``), river incision and sediment transport
(``SpaceLargeScaleEroder``), soil production (``ExponentialWeatherer``) and
soil creep (``DepthDependentDiffuser``). Every ``event_interval`` years a storm
wets the soil, :class:`~landlab_coulomb.SourceAreaScreener` finds where the
soil mantle fails, ``release()`` moves the failed soil into
``mass_flow__thickness``, one :class:`~landlab_coulomb.CoulombMixtureFlow`
(built once and reused) runs it to rest, and ``deposit()`` adds the deposit to
the topography and the soil. Each event leaves a record
(:func:`landlab_coulomb.scoring.flow_event_record`) and a volume budget.

Two alternatives sit in the same loop:

- ``trigger="bedrock_landslider"``: Landlab's ``BedrockLandslider`` (Campforts
  et al. 2020) picks the failures instead of the screener; its failed volume is
  run out by ``CoulombMixtureFlow`` instead of its own non-local deposition
  rule (routing then uses ``PriorityFloodFlowRouter``, which provides the
  hillslope flow fields ``BedrockLandslider`` needs);
- ``compare_with_mass_wasting_runout=True``: every release is also run, from
  the same pre-event surface, by Landlab's ``MassWastingRunout`` with its
  tutorial parameters (:func:`landlab_coulomb.scoring.run_mass_wasting_runout`),
  and the two are scored against each other
  (:func:`landlab_coulomb.scoring.score_change_maps`). The landscape itself
  evolves with ``CoulombMixtureFlow``'s deposits only.

``docs/coupling.md`` describes the field contract, the budget and the record
schema.

References
----------
Iverson, R. M., & Denlinger, R. P. (2001). Flow of variably fluidized granular
masses across three-dimensional terrain: 1. Coulomb mixture theory. Journal of
Geophysical Research, 106(B1), 537-552. https://doi.org/10.1029/2000JB900329

Shobe, C. M., Tucker, G. E., & Barnhart, K. R. (2017). The SPACE 1.0 model: a
Landlab component for 2-D calculation of sediment transport, bedrock erosion,
and landscape evolution. Geoscientific Model Development, 10, 4577-4604.

Campforts, B., Shobe, C. M., Steer, P., Vanmaercke, M., Lague, D., & Braun, J.
(2020). HyLands 1.0: a hybrid landscape evolution model to simulate the impact
of landslides and landslide-derived sediment on landscape evolution.
Geoscientific Model Development, 13, 3863-3886.

Johnstone, S. A., & Hilley, G. E. (2015). Lithologic control on the form of
soil-mantled hillslopes. Geology, 43(1), 83-86 (``DepthDependentDiffuser``).

Barnhart, K. R., et al. (2020). Short communication: Landlab v2.0: a software
package for Earth surface dynamics. Earth Surface Dynamics, 8, 379-397.

Keck, J., Istanbulluoglu, E., Campforts, B., Tucker, G., & Horner-Devine, A.
(2024). A landslide runout model for sediment transport, landscape evolution,
and hazard assessment applications. Earth Surface Dynamics, 12, 1165-1191.

Pack, R. T., Tarboton, D. G., & Goodwin, C. N. (1998). The SINMAP approach to
terrain stability mapping. 8th Congress of the International Association of
Engineering Geology, Vancouver (the steady-state wetness index).
"""

import inspect
import math
import time as _clock

import numpy as np
from landlab import RasterModelGrid

from .coulomb_mixture_flow import CoulombMixtureFlow
from .scoring import (
    flow_event_record,
    run_mass_wasting_runout,
    score_change_maps,
    stack_event_records,
)
from .source_area_screener import SourceAreaScreener

__all__ = [
    "BEDROCK_LANDSLIDER_DEFAULTS",
    "DIFFUSER_DEFAULTS",
    "ERODER_DEFAULTS",
    "FLOW_DEFAULTS",
    "SCREENER_DEFAULTS",
    "WEATHERER_DEFAULTS",
    "DebrisFlowLandscape",
    "initial_landscape",
    "relative_wetness",
]

#: ``SpaceLargeScaleEroder`` parameters (discharge in m3/yr, so K in
#: (m3/yr)^-m_sp / yr): slow incision, a few mm per century in the channel.
ERODER_DEFAULTS = {
    "K_sed": 1e-4,
    "K_br": 1e-5,
    "F_f": 0.0,
    "phi": 0.0,
    "H_star": 0.5,
    "v_s": 1.0,
    "m_sp": 0.5,
    "n_sp": 1.0,
}
#: ``ExponentialWeatherer``: bare bedrock weathers at 0.5 mm/yr, decaying over
#: 0.5 m of soil.
WEATHERER_DEFAULTS = {
    "soil_production_maximum_rate": 5e-4,
    "soil_production_decay_depth": 0.5,
}
#: ``DepthDependentDiffuser``: creep velocity (m/yr) and decay depth (m), a
#: diffusivity of about 5e-3 m2/yr under thick soil.
DIFFUSER_DEFAULTS = {
    "soil_transport_velocity": 0.01,
    "soil_transport_decay_depth": 0.5,
}
#: ``SourceAreaScreener``: static (peak) strength of the soil mantle, root
#: cohesion included, so that thin soil holds and a scar must refill first.
SCREENER_DEFAULTS = {
    "bed_friction_angle": 36.0,
    "internal_friction_angle": 36.0,
    "cohesion": 1000.0,
    "mixture_density": 2000.0,
    "fluid_density": 1000.0,
    "failure_depth_count": 4,
}
#: ``CoulombMixtureFlow``: the moving mixture's (dynamic) friction, lower than
#: the screener's peak strength; the pore-pressure ratio is carried as a ratio
#: (``docs/coupling.md``); films thinner than 1 cm have no velocity.
FLOW_DEFAULTS = {
    "bed_friction_angle": 30.0,
    "internal_friction_angle": 35.0,
    "mixture_density": 2000.0,
    "pore_pressure_ratio": 0.3,
    "pore_pressure_transport": "ratio",
    "dry_thickness": 0.01,
}
#: ``BedrockLandslider`` (Campforts et al. 2020) for the alternative trigger:
#: internal friction 0.6 (31 degrees), weak rock, landslides recurring about
#: every 2000 years where a slope is high enough; porosity 0 so that its
#: failed volume is the volume run out.
BEDROCK_LANDSLIDER_DEFAULTS = {
    "angle_int_frict": 0.6,
    "cohesion_eff": 1000.0,
    "landslides_return_time": 2000.0,
    "rho_r": 2000.0,
    "phi": 0.0,
    "fraction_fines_LS": 0.0,
    "landslides_on_boundary_nodes": False,
    "seed": 2021,
}

_TRIGGERS = ("screener", "bedrock_landslider")


def initial_landscape(
    shape=(24, 17),
    spacing=10.0,
    hillslope_gradient=0.6,
    channel_gradient=0.12,
    hollow_spacing=60.0,
    hollow_depth=6.0,
    soil_depth=1.0,
    roughness=0.1,
    seed=0,
):
    """A small soil-mantled valley to start the model from.

    The valley drains down its centre line to one outlet on the bottom edge;
    hillslopes of ``hillslope_gradient`` rise on both sides, scored by
    hollows (zero-order basins) every ``hollow_spacing`` metres, whose depth
    grows to ``hollow_depth`` at the valley sides, where they converge water
    and soil. The surface carries random ``roughness`` (m) and a uniform soil.
    Every edge is closed except the outlet (a fixed-value node).

    Parameters
    ----------
    shape : tuple of int, optional
        ``(rows, columns)``, each at least 5.
    spacing : float, optional
        Node spacing (m, > 0).
    hillslope_gradient : float, optional
        Gradient of the valley sides (>= 0).
    channel_gradient : float, optional
        Gradient of the valley axis (> 0).
    hollow_spacing : float, optional
        Distance between hollows along the valley (m, > 0).
    hollow_depth : float, optional
        Depth of the hollows at the valley sides (m, >= 0).
    soil_depth : float, optional
        Initial soil depth (m, >= 0).
    roughness : float, optional
        Standard deviation of the random surface roughness (m, >= 0).
    seed : int, optional
        Seed of the roughness.

    Returns
    -------
    RasterModelGrid
        With ``topographic__elevation``, ``bedrock__elevation`` and
        ``soil__depth`` at nodes; ``bedrock__elevation + soil__depth ==
        topographic__elevation`` on every node.

    Examples
    --------
    >>> grid = initial_landscape(shape=(12, 9))
    >>> grid.shape, int(grid.number_of_core_nodes)
    ((12, 9), 70)
    >>> at_node = grid.at_node
    >>> z = at_node["bedrock__elevation"] + at_node["soil__depth"]
    >>> bool(np.all(z == at_node["topographic__elevation"]))
    True
    >>> outlet = np.flatnonzero(grid.status_at_node == grid.BC_NODE_IS_FIXED_VALUE)
    >>> outlet.tolist()
    [4]
    """
    rows, cols = _grid_shape(shape)
    spacing = _positive(spacing, "spacing", "m")
    for value, name in (
        (hillslope_gradient, "hillslope_gradient"),
        (hollow_depth, "hollow_depth"),
        (soil_depth, "soil_depth"),
        (roughness, "roughness"),
    ):
        _non_negative(value, name)
    channel_gradient = _positive(channel_gradient, "channel_gradient", "")
    hollow_spacing = _positive(hollow_spacing, "hollow_spacing", "m")

    grid = RasterModelGrid((rows, cols), xy_spacing=spacing)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    x, y = grid.x_of_node, grid.y_of_node
    centre = x[cols // 2]
    across = np.abs(x - centre)
    half_width = max(float(across.max()), spacing)
    rng = np.random.default_rng(seed)
    hollows = (1.0 - np.cos(2.0 * np.pi * y / hollow_spacing)) / 2.0
    surface = (
        channel_gradient * y
        + hillslope_gradient * across
        + hollow_depth * hollows * (across / half_width)
        + roughness * rng.standard_normal(x.size)
    )
    outlet = cols // 2
    surface[outlet] = surface[outlet + cols] - channel_gradient * spacing
    grid.status_at_node[outlet] = grid.BC_NODE_IS_FIXED_VALUE
    soil = np.full(x.size, float(soil_depth))
    soil[outlet] = 0.0
    grid.add_field("soil__depth", soil, at="node", units="m")
    grid.add_field("bedrock__elevation", surface - soil, at="node", units="m")
    bedrock = grid.at_node["bedrock__elevation"]
    grid.add_field("topographic__elevation", bedrock + soil, at="node", units="m")
    return grid


def relative_wetness(grid, recharge_over_transmissivity, storm_scale=1.0):
    """The steady-state relative wetness of the soil after a storm.

    ``w = min(1, s (R/T) a / (b sin(theta)))``, the wetness index of SINMAP
    (Pack et al. 1998) and of Landlab's ``LandslideProbability``: ``a`` is the
    drainage area (``drainage_area``), ``b`` the node spacing, ``theta`` the
    steepest downhill slope (``topographic__steepest_slope``, floored at
    1e-3), ``R/T`` recharge over transmissivity and ``s`` the storm's size.
    Run a flow router first; ``w`` is 0 on boundary nodes.

    Parameters
    ----------
    grid : RasterModelGrid
        With ``drainage_area`` and ``topographic__steepest_slope`` at nodes.
    recharge_over_transmissivity : float
        ``R/T`` (1/m, >= 0).
    storm_scale : float, optional
        ``s`` (>= 0).

    Returns
    -------
    ndarray of float
        ``w`` in [0, 1], one value per node.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 3), xy_spacing=10.0)
    >>> _ = grid.add_full("drainage_area", 500.0, at="node")
    >>> _ = grid.add_full("topographic__steepest_slope", 0.75, at="node")
    >>> float(relative_wetness(grid, 0.003)[4])  # 0.003 * 500 / (10 * 0.6)
    0.25
    """
    ratio = _non_negative(
        recharge_over_transmissivity, "recharge_over_transmissivity", "1/m"
    )
    storm_scale = _non_negative(storm_scale, "storm_scale")
    at_node = grid.at_node
    slope = np.maximum(np.asarray(at_node["topographic__steepest_slope"]), 1e-3)
    if slope.ndim > 1:
        slope = slope.max(axis=1)
    sine = slope / np.sqrt(1.0 + slope * slope)
    wetness = np.zeros(grid.number_of_nodes)
    core = grid.core_nodes
    wetness[core] = np.clip(
        storm_scale * ratio * at_node["drainage_area"][core] / (grid.dx * sine[core]),
        0.0,
        1.0,
    )
    return wetness


class DebrisFlowLandscape:
    """A landscape-evolution model whose soil fails in storms as debris flows.

    Each :meth:`run_one_step` advances the landscape by ``dt`` years:

    1. rock uplift of the core nodes at ``uplift_rate`` (bedrock and surface);
    2. flow routing, D8 with lakes filled (``FlowAccumulator`` with
       ``DepressionFinderAndRouter``; ``PriorityFloodFlowRouter`` with the
       bedrock-landslide trigger);
    3. river incision and sediment transport (``SpaceLargeScaleEroder``);
    4. soil production (``ExponentialWeatherer``) and depth-dependent creep
       (``DepthDependentDiffuser``), which turns produced soil over from the
       bedrock and keeps ``bedrock + soil == topography``;

    and when an event falls due (every ``event_interval`` years), runs
    :meth:`run_event`:

    1. a storm sets the relative wetness of the soil, ``w = min(1, s (R/T)
       a / (b sin(theta)))`` (the steady-state wetness index of SINMAP, as in
       Landlab's ``LandslideProbability``): ``a`` the drainage area, ``b`` the
       node spacing, ``R/T`` = ``recharge_over_transmissivity`` and ``s`` the
       storm's size, 1 or drawn at random (``storm_variability``);
    2. :class:`~landlab_coulomb.SourceAreaScreener` evaluates the static limit
       (50)-(51) of the paper's momentum balance (39) with that wetness (the
       basal pore-pressure ratio ``lambda = w rho_w / rho``) and ``release()``
       moves every unstable layer into ``mass_flow__thickness``;
    3. the release is handed to the flow with its own ``lambda``
       (:meth:`~landlab_coulomb.CoulombMixtureFlow.add_release`), the maxima
       are reset, and :meth:`~landlab_coulomb.CoulombMixtureFlow.run_until_rest`
       runs it (mass balance (19), momentum balance (39));
    4. the record is taken, then
       :meth:`~landlab_coulomb.CoulombMixtureFlow.deposit` adds the deposit to
       ``topographic__elevation`` and ``soil__depth``.

    Parameters
    ----------
    grid : RasterModelGrid
        With ``topographic__elevation``, ``soil__depth`` and
        ``bedrock__elevation`` (``bedrock + soil == topography``), e.g. from
        :func:`initial_landscape`.
    uplift_rate : float, optional
        Rock uplift rate (m/yr, >= 0).
    event_interval : float, optional
        Years between storms that may trigger debris flows (> 0).
    max_event_time : float, optional
        Most simulated seconds a runout may take (> 0); a flow still moving
        then is deposited where it is, and its record says so
        (``time_to_rest`` NaN).
    trigger : {"screener", "bedrock_landslider"}, optional
        What picks the failures.
    recharge_over_transmissivity : float, optional
        ``R/T`` (1/m, >= 0) of the wetness index of a design storm.
    storm_variability : float, optional
        Coefficient of variation (>= 0) of the storm size ``s``, drawn from a
        gamma distribution of mean 1; 0: every storm is the design storm.
    threshold : float, optional
        Thickness (m, > 0) that marks a cell as inundated (and changed) in the
        records and scores.
    compare_with_mass_wasting_runout : bool, optional
        Also run every release with ``MassWastingRunout`` and score the two.
    mass_wasting_runout_parameters : dict, optional
        Replace parameters of
        :data:`~landlab_coulomb.scoring.MASS_WASTING_RUNOUT_TUTORIAL`.
    keep_maps : bool, optional
        Keep the maps of every event (:attr:`maps`).
    seed : int, optional
        Seed of the storm sizes.
    eroder_parameters, weatherer_parameters, diffuser_parameters : dict, optional
        Replace entries of :data:`ERODER_DEFAULTS`, :data:`WEATHERER_DEFAULTS`
        and :data:`DIFFUSER_DEFAULTS`.
    screener_parameters, flow_parameters : dict, optional
        Replace entries of :data:`SCREENER_DEFAULTS` and
        :data:`FLOW_DEFAULTS`.
    landslider_parameters : dict, optional
        Replace entries of :data:`BEDROCK_LANDSLIDER_DEFAULTS`.

    Examples
    --------
    Two centuries on a small valley with a storm every 100 years (the flow's
    kernels are compiled on first use, which takes minutes; later runs read
    them from the numba cache):

    >>> grid = initial_landscape(shape=(12, 9))
    >>> model = DebrisFlowLandscape(grid, event_interval=100.0)
    >>> model.run(200.0, dt=50.0)
    >>> records = model.records
    >>> records.sizes["event"], records["time"].values.tolist()
    (2, [100.0, 200.0])
    >>> budget = model.budgets[0]
    >>> bool(abs(budget["event_error"]) < 1e-9 * budget["soil_before"])
    True

    References
    ----------
    Iverson & Denlinger (2001) for the flow and the screening; Shobe et al.
    (2017), SPACE; Campforts et al. (2020), BedrockLandslider; Keck et al.
    (2024), MassWastingRunout; Pack et al. (1998), the wetness index. Full
    entries in the module docstring.
    """

    def __init__(
        self,
        grid,
        uplift_rate=1e-3,
        event_interval=50.0,
        max_event_time=300.0,
        trigger="screener",
        recharge_over_transmissivity=0.003,
        storm_variability=0.5,
        threshold=0.1,
        compare_with_mass_wasting_runout=False,
        mass_wasting_runout_parameters=None,
        keep_maps=True,
        seed=0,
        eroder_parameters=None,
        weatherer_parameters=None,
        diffuser_parameters=None,
        screener_parameters=None,
        flow_parameters=None,
        landslider_parameters=None,
    ):
        from landlab.components import (
            DepthDependentDiffuser,
            ExponentialWeatherer,
            FlowAccumulator,
            SpaceLargeScaleEroder,
        )

        if not isinstance(grid, RasterModelGrid):
            raise ValueError(
                f"grid: must be a RasterModelGrid, not {type(grid).__name__}"
            )
        for name in ("topographic__elevation", "soil__depth", "bedrock__elevation"):
            if name not in grid.at_node:
                raise ValueError(f"grid: needs the node field {name!r}")
        at_node = grid.at_node
        core = grid.core_nodes
        mismatch = np.abs(
            at_node["bedrock__elevation"][core]
            + at_node["soil__depth"][core]
            - at_node["topographic__elevation"][core]
        )
        if mismatch.size and mismatch.max() > 1e-9 * (
            1.0 + np.abs(at_node["topographic__elevation"][core]).max()
        ):
            raise ValueError(
                "grid: bedrock__elevation + soil__depth must equal "
                "topographic__elevation on core nodes"
            )
        if trigger not in _TRIGGERS:
            raise ValueError(f"trigger: must be one of {_TRIGGERS}, not {trigger!r}")
        self._grid = grid
        self._uplift_rate = _non_negative(uplift_rate, "uplift_rate", "m/yr")
        self._event_interval = _positive(event_interval, "event_interval", "yr")
        self._max_event_time = _positive(max_event_time, "max_event_time", "s")
        self._trigger = trigger
        self._recharge_over_transmissivity = _non_negative(
            recharge_over_transmissivity, "recharge_over_transmissivity", "1/m"
        )
        self._storm_variability = _non_negative(
            storm_variability, "storm_variability", ""
        )
        self._threshold = _positive(threshold, "threshold", "m")
        self._compare = bool(compare_with_mass_wasting_runout)
        self._mwr_parameters = dict(mass_wasting_runout_parameters or {})
        self._keep_maps = bool(keep_maps)
        self._rng = np.random.default_rng(seed)

        from landlab.components import BedrockLandslider, PriorityFloodFlowRouter

        # Every option is checked before the grid gets a field.
        options = {
            "eroder": _merged(
                ERODER_DEFAULTS,
                eroder_parameters,
                "eroder_parameters",
                SpaceLargeScaleEroder,
            ),
            "weatherer": _merged(
                WEATHERER_DEFAULTS,
                weatherer_parameters,
                "weatherer_parameters",
                ExponentialWeatherer,
            ),
            "diffuser": _merged(
                DIFFUSER_DEFAULTS,
                diffuser_parameters,
                "diffuser_parameters",
                DepthDependentDiffuser,
            ),
            "screener": _merged(
                SCREENER_DEFAULTS,
                screener_parameters,
                "screener_parameters",
                SourceAreaScreener,
            ),
            "landslider": _merged(
                BEDROCK_LANDSLIDER_DEFAULTS,
                landslider_parameters,
                "landslider_parameters",
                BedrockLandslider,
            ),
            "flow": _merged(
                FLOW_DEFAULTS, flow_parameters, "flow_parameters", CoulombMixtureFlow
            ),
        }

        if "mass_flow__thickness" not in at_node:
            grid.add_zeros("mass_flow__thickness", at="node", units="m")
        if "soil__relative_wetness" not in at_node:
            grid.add_zeros("soil__relative_wetness", at="node", units="-")

        if trigger == "screener":
            self._router = FlowAccumulator(
                grid,
                flow_director="D8",
                depression_finder="DepressionFinderAndRouter",
            )
        else:
            self._router = PriorityFloodFlowRouter(
                grid,
                flow_metric="D8",
                separate_hill_flow=True,
                hill_flow_metric="Quinn",
                update_hill_flow_instantaneous=True,
                suppress_out=True,
            )
        self._router.run_one_step()
        self._eroder = SpaceLargeScaleEroder(grid, **options["eroder"])
        self._weatherer = ExponentialWeatherer(grid, **options["weatherer"])
        self._diffuser = DepthDependentDiffuser(grid, **options["diffuser"])
        self._screener = SourceAreaScreener(
            grid, relative_wetness="soil__relative_wetness", **options["screener"]
        )
        self._landslider = None
        if trigger == "bedrock_landslider":
            self._landslider = BedrockLandslider(grid, **options["landslider"])
        self._flow = CoulombMixtureFlow(grid, **options["flow"])

        self._time = 0.0
        self._next_event = self._event_interval
        self._records = []
        self._mwr_records = []
        self._scores = []
        self._storms = []
        self._budgets = []
        self._maps = []
        self._wall = dict.fromkeys(
            ("landscape", "screening", "runout", "deposit", "mass_wasting_runout"),
            0.0,
        )
        self._event_walls = []

    # -- public API -------------------------------------------------------------

    @property
    def grid(self):
        """The model grid."""
        return self._grid

    @property
    def flow(self):
        """The :class:`~landlab_coulomb.CoulombMixtureFlow` the events run on."""
        return self._flow

    @property
    def screener(self):
        """The :class:`~landlab_coulomb.SourceAreaScreener`."""
        return self._screener

    @property
    def time(self):
        """Model time (yr)."""
        return self._time

    @property
    def records(self):
        """Per-event records as an :class:`xarray.Dataset` over ``event``.

        The variables of :data:`~landlab_coulomb.scoring.EVENT_RECORD_FIELDS`
        for ``CoulombMixtureFlow``, ``storm_scale``, and, when compared, the
        same fields for ``MassWastingRunout`` (prefix ``mwr_``) and the score
        of ``CoulombMixtureFlow``'s change map (modelled) against
        ``MassWastingRunout``'s (prefix ``score_``).
        """
        import xarray as xr

        data = stack_event_records(self._records)
        data["storm_scale"] = ("event", np.array(self._storms, dtype=float))
        data["storm_scale"].attrs.update(units="1", description="storm size s")
        parts = [data]
        if self._compare and self._records:
            parts.append(stack_event_records(self._mwr_records, prefix="mwr_"))
            parts.append(stack_event_records(self._scores, prefix="score_"))
        return xr.merge(parts, combine_attrs="drop_conflicts")

    @property
    def budgets(self):
        """Per-event volume budgets (a list of dicts, m3; see :meth:`run_event`)."""
        return [dict(budget) for budget in self._budgets]

    @property
    def maps(self):
        """The maps of every event, an :class:`xarray.Dataset` over
        ``(event, y, x)`` (empty unless ``keep_maps``).

        ``factor_of_safety`` (the screening before the release; inf where
        nothing drives), ``release_thickness``, ``max_thickness`` and
        ``max_speed`` of the runout, ``deposit_thickness``,
        ``topography_before`` (before the release), ``topography_change``
        (after the deposit minus before the release) and, when compared,
        ``mwr_topography_change``.
        """
        import xarray as xr

        rows, cols = self._grid.shape
        coords = {
            "y": self._grid.y_of_node.reshape(rows, cols)[:, 0],
            "x": self._grid.x_of_node.reshape(rows, cols)[0, :],
            "event": np.arange(len(self._maps)),
        }
        if not self._maps:
            return xr.Dataset(coords=coords)
        names = list(self._maps[0])
        return xr.Dataset(
            {
                name: (
                    ("event", "y", "x"),
                    np.stack([m[name].reshape(rows, cols) for m in self._maps]),
                )
                for name in names
            },
            coords=coords,
        )

    @property
    def wall_times(self):
        """Wall-clock seconds spent so far, by part of the loop: ``landscape``
        (the LEM steps), ``screening`` (trigger and release), ``runout``
        (``run_until_rest``), ``deposit`` (records, budget and deposit) and
        ``mass_wasting_runout`` (the comparison)."""
        return dict(self._wall)

    @property
    def event_wall_times(self):
        """Wall-clock seconds of every event, comparison excluded."""
        return list(self._event_walls)

    def run(self, duration, dt):
        """Run :meth:`run_one_step` with steps of ``dt`` years for ``duration``
        years (the last step is shortened to end at ``duration``)."""
        duration = _non_negative(duration, "duration", "yr")
        dt = _positive(dt, "dt", "yr")
        end = self._time + duration
        while self._time < end - 1e-9 * max(1.0, end):
            self.run_one_step(min(dt, end - self._time))

    def run_one_step(self, dt):
        """Advance the landscape by ``dt`` years, then run the event that falls
        due, if any.

        Parameters
        ----------
        dt : float
            Time step (yr, > 0).

        Returns
        -------
        dict or None
            The record of the event run at the end of the step, or None.
        """
        dt = _positive(dt, "dt", "yr")
        start = _clock.perf_counter()
        grid = self._grid
        core = grid.core_nodes
        at_node = grid.at_node
        bedrock = at_node["bedrock__elevation"]
        bedrock[core] += self._uplift_rate * dt
        at_node["topographic__elevation"][core] = (
            bedrock[core] + at_node["soil__depth"][core]
        )
        self._router.run_one_step()
        self._eroder.run_one_step(dt)
        self._weatherer.run_one_step()
        self._diffuser.run_one_step(dt)
        self._time += dt
        self._wall["landscape"] += _clock.perf_counter() - start
        if self._time >= self._next_event - 1e-9 * max(1.0, self._time):
            self._next_event += self._event_interval
            return self.run_event()
        return None

    def run_event(self):
        """Trigger, release, run out and deposit one event now.

        Returns
        -------
        dict
            The event's record (:func:`~landlab_coulomb.scoring.event_record`).

        Notes
        -----
        The budget of the event (appended to :attr:`budgets`) holds, in m3 on
        the core nodes: ``soil_before``, ``released``, ``flow_after_release``,
        ``flow_after_runout``, ``outflow`` (this event's), ``soil_after`` and
        ``bedrock_change`` (0 with the screener, whose failures lie in the
        soil), and the errors, each 0 to round-off:

        - ``release_error``: change of soil + bedrock + flow through the
          release (m3);
        - ``runout_error``: change of flow + outflow through the runout (m3);
        - ``event_error``: change of soil + bedrock + outflow through the whole
          event, the deposit included (m3);
        - ``deposit_error``: largest ``|topography change by deposit() - final
          thickness|`` (m), and ``change_outside_deposit`` the largest
          topography change by ``deposit()`` where the final thickness is 0
          (m, exactly 0);
        - ``bedrock_soil_mismatch``: largest ``|bedrock + soil - topography|``
          after the event (m).
        """
        grid = self._grid
        at_node = grid.at_node
        core = grid.core_nodes
        cell_area = grid.dx * grid.dy
        flow = self._flow
        soil = at_node["soil__depth"]
        bedrock = at_node["bedrock__elevation"]
        thickness = at_node["mass_flow__thickness"]
        event_start = _clock.perf_counter()

        surface_before = at_node["topographic__elevation"].copy()
        soil_before = soil.copy()
        bedrock_before = bedrock.copy()
        flow_before = float(thickness[core].sum()) * cell_area
        storm = self._storm_scale()
        if self._trigger == "screener":
            factor_of_safety, release, ratio = self._screener_release(storm)
        else:
            factor_of_safety, release, ratio = self._landslider_release(storm)
        self._storms.append(storm)
        solid_change = _volume_change(
            soil, soil_before, bedrock, bedrock_before, core, cell_area
        )
        flow.add_release(release, pore_pressure_ratio=ratio)
        flow.reset_maxima()
        flow_after_release = flow.volume
        released = float(release[core].sum()) * cell_area
        self._wall["screening"] += _clock.perf_counter() - event_start

        start = _clock.perf_counter()
        outflow_start = flow.outflow_volume
        time_start = flow.time
        if released > 0.0:
            flow.run_until_rest(self._max_event_time)
        simulated = flow.time - time_start
        at_rest = released == 0.0 or flow.is_at_rest
        runout_wall = _clock.perf_counter() - start
        self._wall["runout"] += runout_wall

        start = _clock.perf_counter()
        outflow = flow.outflow_volume - outflow_start
        flow_after_runout = flow.volume
        record = flow_event_record(
            flow,
            release,
            surface_before,
            time_to_rest=simulated if at_rest else None,
            simulated_time=simulated,
            threshold=self._threshold,
            time=self._time,
            outflow_volume=outflow,
            wall_time=runout_wall,
        )
        final_thickness = np.zeros(grid.number_of_nodes)
        final_thickness[core] = thickness[core]
        max_thickness = at_node["mass_flow__max_thickness"].copy()
        max_speed = at_node["mass_flow__max_speed"].copy()
        surface_after_release = at_node["topographic__elevation"].copy()
        flow.deposit()
        surface_after = at_node["topographic__elevation"]
        deposited = (surface_after - surface_after_release)[core]
        stopped = final_thickness[core] > 0.0
        self._budgets.append(
            {
                "soil_before": float(soil_before[core].sum()) * cell_area,
                "released": released,
                "flow_after_release": flow_after_release,
                "flow_after_runout": flow_after_runout,
                "outflow": outflow,
                "soil_after": float(soil[core].sum()) * cell_area,
                "bedrock_change": float((bedrock - bedrock_before)[core].sum())
                * cell_area,
                "release_error": solid_change + flow_after_release - flow_before,
                "runout_error": flow_after_runout + outflow - flow_after_release,
                "event_error": _volume_change(
                    soil, soil_before, bedrock, bedrock_before, core, cell_area
                )
                + flow.volume
                + outflow
                - flow_before,
                "deposit_error": float(
                    np.abs(deposited - final_thickness[core]).max(initial=0.0)
                ),
                "change_outside_deposit": float(
                    np.abs(deposited[~stopped]).max(initial=0.0)
                ),
                "bedrock_soil_mismatch": float(
                    np.abs(bedrock + soil - surface_after)[core].max(initial=0.0)
                ),
            }
        )
        self._records.append(record)
        self._wall["deposit"] += _clock.perf_counter() - start
        self._event_walls.append(_clock.perf_counter() - event_start)

        mwr_change = None
        if self._compare:
            start = _clock.perf_counter()
            mwr_change, _ = run_mass_wasting_runout(
                grid,
                release,
                surface_before,
                regolith_thickness=soil_before,
                parameters=self._mwr_parameters,
            )
            mwr_wall = _clock.perf_counter() - start
            self._wall["mass_wasting_runout"] += mwr_wall
            self._mwr_records.append(
                self._mwr_record(release, surface_before, mwr_change, mwr_wall)
            )
            self._scores.append(
                score_change_maps(
                    surface_after - surface_before,
                    mwr_change,
                    grid,
                    threshold=self._threshold,
                    source=release > 0.0,
                    elevation=surface_before,
                )
            )
        if self._keep_maps:
            maps = {
                "factor_of_safety": factor_of_safety,
                "release_thickness": release,
                "max_thickness": max_thickness,
                "max_speed": max_speed,
                "deposit_thickness": final_thickness,
                "topography_before": surface_before,
                "topography_change": surface_after - surface_before,
            }
            if mwr_change is not None:
                maps["mwr_topography_change"] = mwr_change
            self._maps.append(maps)
        return record

    # -- the two triggers ---------------------------------------------------------

    def _storm_scale(self):
        """The size ``s`` of the next storm: 1, or a gamma draw of mean 1."""
        cv = self._storm_variability
        if cv == 0.0:
            return 1.0
        return float(self._rng.gamma(1.0 / cv**2, cv**2))

    def _update_wetness(self, storm):
        """Route flow on the current surface and set the storm's wetness."""
        self._router.run_one_step()
        self._grid.at_node["soil__relative_wetness"][:] = relative_wetness(
            self._grid, self._recharge_over_transmissivity, storm
        )

    def _screener_release(self, storm):
        """Screen and release with the screener; the release leaves the
        thickness field again, to reach the flow through ``add_release``."""
        self._update_wetness(storm)
        thickness = self._grid.at_node["mass_flow__thickness"]
        kept = thickness.copy()
        self._screener.release()
        thickness[:] = kept
        factor_of_safety = self._grid.at_node["mass_flow__factor_of_safety"].copy()
        return (
            factor_of_safety,
            self._screener.released_thickness,
            self._screener.released_pore_pressure_ratio,
        )

    def _landslider_release(self, storm):
        """Fail with ``BedrockLandslider`` and take its runout back.

        ``BedrockLandslider.run_one_step`` fails slopes and then spreads the
        failed volume with its own non-local rule, recorded in
        ``landslide__deposition``. Where nothing failed
        (``landslide__erosion`` is 0) soil, bedrock and surface are restored
        to their values before the call, bit for bit; where it failed its
        deposition is taken off the soil again and the surface set to bedrock
        + soil. The release is the fall of the surface there.
        """
        grid = self._grid
        at_node = grid.at_node
        self._update_wetness(storm)
        self._screener.run_one_step()
        factor_of_safety = at_node["mass_flow__factor_of_safety"].copy()
        z = at_node["topographic__elevation"]
        soil = at_node["soil__depth"]
        bedrock = at_node["bedrock__elevation"]
        before = (z.copy(), soil.copy(), bedrock.copy())
        self._landslider.run_one_step(dt=self._event_interval)
        failed = at_node["landslide__erosion"] > 0.0
        failed &= grid.status_at_node == grid.BC_NODE_IS_CORE
        deposition = at_node["landslide__deposition"]
        for field, value in zip((z, soil, bedrock), before, strict=True):
            field[~failed] = value[~failed]
        soil[failed] = np.maximum(soil[failed] - deposition[failed], 0.0)
        z[failed] = bedrock[failed] + soil[failed]
        deposition[:] = 0.0
        release = np.zeros(grid.number_of_nodes)
        release[failed] = np.maximum(before[0][failed] - z[failed], 0.0)
        return factor_of_safety, release, None

    def _mwr_record(self, release, surface_before, change, wall_time):
        """The record of a ``MassWastingRunout`` run: inundated where
        ``|change| > threshold``; its change after the release is deposit
        (> 0) or entrainment (< 0); what left the grid is the fall of the
        surface volume."""
        from .scoring import event_record

        grid = self._grid
        core = grid.core_nodes
        return event_record(
            grid,
            release,
            surface_before,
            np.abs(change),
            change + release,
            threshold=self._threshold,
            time=self._time,
            outflow_volume=-float(change[core].sum()) * grid.dx * grid.dy,
            wall_time=wall_time,
        )


def _volume_change(soil, soil_before, bedrock, bedrock_before, core, cell_area):
    """Change of the soil + bedrock volume on the core nodes (m3)."""
    change = (soil - soil_before) + (bedrock - bedrock_before)
    return float(change[core].sum()) * cell_area


def _merged(defaults, given, name, component):
    """``defaults`` updated with ``given``; a key that ``component`` does not
    take raises a ValueError naming ``name`` (the component checks values)."""
    if given is None:
        return dict(defaults)
    if not isinstance(given, dict):
        raise ValueError(f"{name}: must be a dict of keyword arguments, not {given!r}")
    accepted = inspect.signature(component.__init__).parameters
    for key in given:
        if key not in accepted or key in ("self", "grid"):
            raise ValueError(f"{name}: {component.__name__} has no parameter {key!r}")
    return {**defaults, **given}


def _grid_shape(shape):
    try:
        rows, cols = (int(n) for n in shape)
    except (TypeError, ValueError):
        raise ValueError(f"shape: must be (rows, columns), not {shape!r}") from None
    if rows < 5 or cols < 5:
        raise ValueError(f"shape: rows and columns must be >= 5, not {shape!r}")
    return rows, cols


def _number(value, name):
    if isinstance(value, (bool, np.bool_, str, bytes)):
        raise ValueError(f"{name}: must be a number, not {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise ValueError(f"{name}: must be finite, not {value!r}")
    return number


def _positive(value, name, units=""):
    number = _number(value, name)
    if number <= 0.0:
        unit = f" {units}" if units else ""
        raise ValueError(f"{name}: must be in (0, inf){unit}, not {value!r}")
    return number


def _non_negative(value, name, units=""):
    number = _number(value, name)
    if number < 0.0:
        unit = f" {units}" if units else ""
        raise ValueError(f"{name}: must be in [0, inf){unit}, not {value!r}")
    return number
