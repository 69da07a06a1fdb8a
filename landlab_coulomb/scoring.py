"""One score for elevation-change maps, and one record per mass-flow event.

A modelled map is compared with an observed one (a DEM of Difference) or with
a second model's, at one stated threshold applied to both
(:func:`score_change_maps`); an event run (a release, its runout and its
deposit) is summarised in one record of the quantities a geomorphologist reads
(:func:`event_record`, :func:`flow_event_record`), and records are stacked into
an :class:`xarray.Dataset` over an ``event`` dimension
(:func:`stack_event_records`). The command line, the notebooks, the landscape
loop of :mod:`landlab_coulomb.landscape` and the tests use these, so every
comparison is made the same way. Landlab's ``MassWastingRunout`` runs through
:func:`run_mass_wasting_runout`, with its tutorial parameters unless told
otherwise, so that a comparison with it is always like with like.

Definitions (``docs/coupling.md``):

- A cell is *changed* where ``|change| > threshold`` and *inundated* where the
  largest flow thickness exceeds ``threshold``. Only the cells of the domain
  (the core nodes unless a ``domain`` is given) count.
- The *runout origin* is the source's *crown*: the source node with the highest
  pre-event surface (ties: the lowest node id). The runout length ``L`` is the
  99 % quantile, by cell count, of the horizontal distances from the crown to
  the changed (or inundated) cells, taken as the smallest distance within which
  at least 99 % of the cells lie (``numpy.quantile(..., method="inverted_cdf")``,
  so it is one cell's distance; with 100 cells or fewer it is the largest).
- The *toe* is the cell at distance ``L`` (of several, the lowest); the fall
  height ``H`` is the pre-event surface at the crown minus that at the toe, and
  the travel angle is ``H / L``, Heim's *Fahrboeschung* (crown to toe).

The crown, not the centroid of the source, is the origin because ``H / L`` from
the crown to the toe is the travel angle of landslide inventories (Heim 1932;
Corominas 1996); :func:`landlab_coulomb.cli.runout` measures from the centroid
of the release instead, for the centre-of-mass path.

References
----------
Iverson, R. M., & Denlinger, R. P. (2001). Flow of variably fluidized granular
masses across three-dimensional terrain: 1. Coulomb mixture theory. Journal of
Geophysical Research, 106(B1), 537-552. https://doi.org/10.1029/2000JB900329

Keck, J., Istanbulluoglu, E., Campforts, B., Tucker, G., & Horner-Devine, A.
(2024). A landslide runout model for sediment transport, landscape evolution,
and hazard assessment applications. Earth Surface Dynamics, 12, 1165-1191.
https://doi.org/10.5194/esurf-12-1165-2024

Heidke, P. (1926). Berechnung des Erfolges und der Guete der
Windstaerkevorhersagen im Sturmwarnungsdienst. Geografiska Annaler, 8,
301-349.

Corominas, J. (1996). The angle of reach as a mobility index for small and
large landslides. Canadian Geotechnical Journal, 33(2), 260-271.
"""

import math
from dataclasses import asdict, dataclass

import numpy as np

__all__ = [
    "ChangeMapScore",
    "EVENT_RECORD_FIELDS",
    "MASS_WASTING_RUNOUT_TUTORIAL",
    "RUNOUT_QUANTILE",
    "SCORE_FIELDS",
    "event_record",
    "flow_event_record",
    "run_mass_wasting_runout",
    "runout_origin",
    "runout_length",
    "score_change_maps",
    "stack_event_records",
]

#: Quantile of the distances from the crown that defines the runout length.
RUNOUT_QUANTILE = 0.99

#: ``MassWastingRunout`` parameters of Landlab's tutorial
#: ``docs/source/tutorials/mass_wasting_runout/landslide_runout_animation.ipynb``
#: (calibrated on the 2021 Mount St. Helens event on a 10 m grid; Keck et al.
#: 2024), with the tutorial's grain size (m) and uniform regolith depth (m).
MASS_WASTING_RUNOUT_TUTORIAL = {
    "critical_slope": (0.156,),
    "threshold_flux": 0.766,
    "erosion_coefficient": 0.0337443,
    "typical_flow_thickness_of_erosion_zone": 2.0,
    "typical_slope_of_erosion_zone": 0.25,
    "max_flow_depth_observed_in_field": 5.0,
    "particle_diameter": 0.316,
    "regolith_thickness": 1.2,
}

#: Units and meaning of the fields of :func:`event_record`.
EVENT_RECORD_FIELDS = {
    "time": ("yr", "model time of the event (NaN if not given)"),
    "threshold": ("m", "thickness threshold of the inundated area and the runout"),
    "released_cells": ("1", "number of core nodes with released material"),
    "released_volume": ("m3", "volume released (sum of the release thickness)"),
    "deposited_volume": (
        "m3",
        "volume added to the bed on the grid by the runout (its positive change)",
    ),
    "entrained_volume": (
        "m3",
        "bed volume eroded along the path by the runout (its negative change; "
        "0 for CoulombMixtureFlow, which does not entrain)",
    ),
    "outflow_volume": ("m3", "volume that left the grid (NaN if not given)"),
    "inundated_area": ("m2", "area of the cells whose flow exceeded the threshold"),
    "runout_length": (
        "m",
        "99 % quantile of the horizontal distance from the crown to the "
        "inundated cells",
    ),
    "fall_height": ("m", "pre-event surface at the crown minus that at the toe"),
    "travel_angle": ("1", "H / L, fall height over runout length (tangent)"),
    "travel_angle_degrees": ("degree", "arctan(H / L)"),
    "time_to_rest": ("s", "simulated time to rest (NaN if not at rest)"),
    "simulated_time": ("s", "simulated time the runout ran"),
    "max_speed": ("m/s", "largest along-bed flow speed (NaN if not known)"),
    "wall_time": ("s", "wall-clock time of the runout (NaN if not given)"),
}

#: Units and meaning of the fields of :class:`ChangeMapScore`.
SCORE_FIELDS = {
    "threshold": ("m", "smallest |change| counted as changed, in both maps"),
    "hits": ("1", "cells changed in both maps"),
    "misses": ("1", "cells changed in the observed map only"),
    "false_alarms": ("1", "cells changed in the modelled map only"),
    "correct_negatives": ("1", "cells changed in neither map"),
    "threat_score": ("1", "hits / (hits + misses + false alarms)"),
    "heidke_skill_score": ("1", "Heidke skill score of the changed-cell maps"),
    "modelled_runout": ("m", "runout length of the modelled changed cells"),
    "observed_runout": ("m", "runout length of the observed changed cells"),
    "modelled_deposited_volume": (
        "m3",
        "sum of the modelled change over the cells where it exceeds the threshold",
    ),
    "observed_deposited_volume": (
        "m3",
        "sum of the observed change over the cells where it exceeds the threshold",
    ),
    "thickness_correlation": (
        "1",
        "Pearson correlation of the two changes inside the observed deposit",
    ),
}


@dataclass(frozen=True)
class ChangeMapScore:
    """The score of a modelled change map against an observed one.

    Cell counts come from the contingency table of "changed" (``|change| >
    threshold``) in the two maps over the domain; see
    :data:`SCORE_FIELDS` for the units and meaning of every field, and
    :func:`score_change_maps` for how each is computed.
    """

    threshold: float
    hits: int
    misses: int
    false_alarms: int
    correct_negatives: int
    threat_score: float
    heidke_skill_score: float
    modelled_runout: float
    observed_runout: float
    modelled_deposited_volume: float
    observed_deposited_volume: float
    thickness_correlation: float

    def as_dict(self):
        """The fields as a dict of plain Python numbers."""
        return asdict(self)


def _node_array(values, name, number_of_nodes):
    """A finite float node array, or a ValueError naming ``name``."""
    array = np.asarray(values, dtype=float)
    if array.shape != (number_of_nodes,):
        raise ValueError(
            f"{name}: must be an array of one value per node ({number_of_nodes}), "
            f"not shape {array.shape}"
        )
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: must be finite on every node (no NaN or inf)")
    return array


def _node_mask(values, name, number_of_nodes):
    """A boolean node mask, or a ValueError naming ``name``."""
    mask = np.asarray(values)
    if mask.shape != (number_of_nodes,) or mask.dtype.kind not in "biu":
        raise ValueError(
            f"{name}: must be a boolean (or 0/1) array of one value per node "
            f"({number_of_nodes})"
        )
    if mask.dtype.kind != "b" and np.any((mask != 0) & (mask != 1)):
        raise ValueError(f"{name}: must hold only 0 and 1 (or True and False)")
    return mask.astype(bool)


def _threshold(threshold):
    if isinstance(threshold, (bool, np.bool_, str, bytes)):
        raise ValueError(
            f"threshold: must be a number in [0, inf) m, not {threshold!r}"
        )
    value = float(threshold)
    if not math.isfinite(value) or value < 0.0:
        raise ValueError(f"threshold: must be in [0, inf) m, not {threshold!r}")
    return value


def _domain(grid, domain):
    if domain is None:
        mask = np.zeros(grid.number_of_nodes, dtype=bool)
        mask[grid.core_nodes] = True
        return mask
    return _node_mask(domain, "domain", grid.number_of_nodes)


def runout_origin(grid, source, elevation):
    """The crown of a source: its node with the highest ``elevation``.

    Parameters
    ----------
    grid : RasterModelGrid
        The grid.
    source : array of bool
        Source nodes (one value per node).
    elevation : array of float
        Pre-event surface elevation (m), one value per node.

    Returns
    -------
    int or None
        The node id (the lowest of equally high ones); None if ``source`` is
        empty.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4))
    >>> source = np.zeros(12, dtype=bool); source[[5, 6]] = True
    >>> runout_origin(grid, source, grid.x_of_node)
    6
    """
    nodes = grid.number_of_nodes
    mask = _node_mask(source, "source", nodes)
    z = _node_array(elevation, "elevation", nodes)
    if not np.any(mask):
        return None
    candidates = np.flatnonzero(mask)
    return int(candidates[np.argmax(z[candidates])])


def runout_length(grid, reached, origin, quantile=RUNOUT_QUANTILE):
    """The runout length from ``origin`` over the ``reached`` cells, and its toe.

    The length is the smallest horizontal distance from ``origin`` within
    which at least ``quantile`` of the reached cells lie (by cell count; the
    ``inverted_cdf`` quantile, so it is the distance of one cell).

    Parameters
    ----------
    grid : RasterModelGrid
        The grid.
    reached : array of bool
        The cells the flow reached (one value per node).
    origin : int
        Node the distances are measured from (the crown).
    quantile : float, optional
        In (0, 1].

    Returns
    -------
    (float, int or None)
        The length (m) and the toe, the reached node at that distance (of
        several, the one with the lowest id; callers that know the elevation
        pick the lowest, as :func:`event_record` does); ``(nan, None)`` if no
        cell was reached.

    Examples
    --------
    Five cells in a row reached from node 6: with 100 cells or fewer the 99 %
    quantile is the farthest.

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 6), xy_spacing=2.0)
    >>> reached = np.zeros(18, dtype=bool); reached[6:11] = True
    >>> runout_length(grid, reached, 6)
    (8.0, 10)
    >>> runout_length(grid, reached, 6, quantile=0.5)
    (4.0, 8)
    """
    mask = _node_mask(reached, "reached", grid.number_of_nodes)
    if not (0.0 < quantile <= 1.0):
        raise ValueError(f"quantile: must be in (0, 1], not {quantile!r}")
    nodes = np.flatnonzero(mask)
    if nodes.size == 0:
        return math.nan, None
    distance = np.hypot(
        grid.x_of_node[nodes] - grid.x_of_node[origin],
        grid.y_of_node[nodes] - grid.y_of_node[origin],
    )
    length = float(np.quantile(distance, quantile, method="inverted_cdf"))
    toe = int(nodes[np.flatnonzero(distance == length)[0]])
    return length, toe


def score_change_maps(
    modelled_change,
    observed_change,
    grid,
    threshold=0.1,
    source=None,
    elevation=None,
    domain=None,
):
    """Score a modelled elevation-change map against an observed one.

    Both maps are classified with the same ``threshold``: a cell is changed
    where ``|change| > threshold``. Over the ``domain`` (the core nodes by
    default) the contingency table gives ``a`` hits (changed in both), ``b``
    false alarms (modelled only), ``c`` misses (observed only) and ``d``
    correct negatives, and

    - threat score (critical success index) ``a / (a + b + c)``;
    - Heidke skill score
      ``2 (a d - b c) / ((a + c)(c + d) + (a + b)(b + d))``: 1 for a perfect
      map, 0 for no more skill than chance, negative for less;
    - runout of each map: :func:`runout_length` of its changed cells from the
      crown of ``source`` (:func:`runout_origin` with ``elevation``), the same
      crown for both; NaN without a source;
    - deposited volume of each map: the sum of the change over the cells where
      it exceeds ``threshold``, times the cell area;
    - thickness correlation: Pearson's r of the modelled against the observed
      change over the observed deposit (observed change > ``threshold``).

    Ratios with a zero denominator (no changed cell anywhere, fewer than two
    deposit cells, a constant map) are NaN.

    Parameters
    ----------
    modelled_change : array of float
        Modelled elevation change (after minus before, m), one value per node.
    observed_change : array of float
        Observed change (e.g. a DEM of Difference, 0 where unchanged) or a
        second model's, one value per node.
    grid : RasterModelGrid
        The grid of both maps: node coordinates, cell area and core nodes.
    threshold : float, optional
        Smallest ``|change|`` (m, >= 0) counted as changed, in both maps.
    source : array of bool, optional
        Source nodes (the release), for the runout origin.
    elevation : array of float, optional
        Pre-event surface (m) that picks the crown of ``source``; the grid's
        ``topographic__elevation`` if omitted.
    domain : array of bool, optional
        Nodes that count (default: the core nodes).

    Returns
    -------
    ChangeMapScore

    Examples
    --------
    A 3 x 5 grid has 3 core nodes, 6, 7 and 8. The model changed 6 and 7, the
    observation 7 and 8: one hit, one false alarm, one miss, no correct
    negative.

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 5), xy_spacing=10.0)
    >>> modelled = np.zeros(15); modelled[[6, 7]] = [-1.0, 0.5]
    >>> observed = np.zeros(15); observed[[7, 8]] = [0.4, 0.3]
    >>> score = score_change_maps(modelled, observed, grid, threshold=0.1)
    >>> score.hits, score.false_alarms, score.misses, score.correct_negatives
    (1, 1, 1, 0)
    >>> round(score.threat_score, 4), round(score.heidke_skill_score, 4)
    (0.3333, -0.5)
    >>> score.modelled_deposited_volume, round(score.observed_deposited_volume, 6)
    (50.0, 70.0)
    """
    nodes = grid.number_of_nodes
    threshold = _threshold(threshold)
    modelled = _node_array(modelled_change, "modelled_change", nodes)
    observed = _node_array(observed_change, "observed_change", nodes)
    inside = _domain(grid, domain)
    cell_area = float(grid.dx * grid.dy)

    modelled_changed = inside & (np.abs(modelled) > threshold)
    observed_changed = inside & (np.abs(observed) > threshold)
    a = int(np.sum(modelled_changed & observed_changed))
    b = int(np.sum(modelled_changed & ~observed_changed))
    c = int(np.sum(~modelled_changed & observed_changed))
    d = int(np.sum(inside & ~modelled_changed & ~observed_changed))
    threat = a / (a + b + c) if a + b + c > 0 else math.nan
    heidke_denominator = (a + c) * (c + d) + (a + b) * (b + d)
    heidke = (
        2.0 * (a * d - b * c) / heidke_denominator
        if heidke_denominator > 0
        else math.nan
    )

    modelled_runout = observed_runout = math.nan
    if source is not None:
        if elevation is None:
            if "topographic__elevation" not in grid.at_node:
                raise ValueError(
                    "elevation: needed to find the crown of source (the grid has "
                    "no topographic__elevation)"
                )
            elevation = grid.at_node["topographic__elevation"]
        crown = runout_origin(grid, source, elevation)
        if crown is not None:
            modelled_runout = runout_length(grid, modelled_changed, crown)[0]
            observed_runout = runout_length(grid, observed_changed, crown)[0]

    modelled_deposit = inside & (modelled > threshold)
    observed_deposit = inside & (observed > threshold)
    correlation = _pearson(modelled[observed_deposit], observed[observed_deposit])
    return ChangeMapScore(
        threshold=threshold,
        hits=a,
        misses=c,
        false_alarms=b,
        correct_negatives=d,
        threat_score=threat,
        heidke_skill_score=heidke,
        modelled_runout=modelled_runout,
        observed_runout=observed_runout,
        modelled_deposited_volume=float(modelled[modelled_deposit].sum()) * cell_area,
        observed_deposited_volume=float(observed[observed_deposit].sum()) * cell_area,
        thickness_correlation=correlation,
    )


def _pearson(x, y):
    """Pearson's r; NaN for fewer than two values or a constant series."""
    if x.size < 2:
        return math.nan
    dx = x - x.mean()
    dy = y - y.mean()
    denominator = math.sqrt(float(np.dot(dx, dx)) * float(np.dot(dy, dy)))
    if denominator == 0.0:
        return math.nan
    return float(np.dot(dx, dy)) / denominator


def event_record(
    grid,
    release_thickness,
    surface_before,
    inundation,
    deposit,
    threshold=0.1,
    time=math.nan,
    time_to_rest=math.nan,
    simulated_time=math.nan,
    max_speed=math.nan,
    outflow_volume=math.nan,
    wall_time=math.nan,
):
    """One event's record: the fields of :data:`EVENT_RECORD_FIELDS`.

    Parameters
    ----------
    grid : RasterModelGrid
        The grid; only its core nodes count.
    release_thickness : array of float
        Released vertical thickness (m, >= 0), one value per node.
    surface_before : array of float
        Surface elevation before the release (m): the crown is the released
        node where it is highest, and the fall height is read from it.
    inundation : array of float
        What marks the inundated cells where it exceeds ``threshold``: the
        largest flow thickness (``mass_flow__max_thickness``) for
        ``CoulombMixtureFlow``, ``|elevation change|`` for a model that keeps
        no flow thickness, such as ``MassWastingRunout``.
    deposit : array of float
        Change of the bed by the runout after the release (m): the final flow
        thickness for ``CoulombMixtureFlow``; positive parts count as
        deposited, negative ones as entrained.
    threshold : float, optional
        Thickness (m, >= 0) above which a cell is inundated.
    time, time_to_rest, simulated_time : float, optional
        Model time of the event (yr), simulated seconds to rest (None or NaN:
        not at rest) and simulated seconds run, copied into the record.
    max_speed, outflow_volume, wall_time : float, optional
        Copied into the record (NaN when not known).

    Returns
    -------
    dict
        Every key of :data:`EVENT_RECORD_FIELDS`, as floats. With nothing
        released, the volumes and areas are 0 and the lengths and angles NaN.

    Examples
    --------
    A 1 m block on node 7 of a 3 x 6 plane dropping 0.5 m per 1 m cell ends
    on nodes 9 and 10. The crown is the block's top, 4.5 m high; the toe,
    node 10, is 3 m away and 2.5 m lower: H/L = 0.8333.

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 6))
    >>> z = 4.0 - 0.5 * grid.x_of_node
    >>> release = np.zeros(18); release[7] = 1.0
    >>> final = np.zeros(18); final[[9, 10]] = 0.5
    >>> reached = np.zeros(18); reached[[7, 8, 9, 10]] = [1.0, 1.0, 0.8, 0.5]
    >>> record = event_record(grid, release, z + release, reached, final)
    >>> record["runout_length"], record["fall_height"]
    (3.0, 2.5)
    >>> round(record["travel_angle"], 4), round(record["travel_angle_degrees"], 2)
    (0.8333, 39.81)
    >>> record["released_volume"], record["deposited_volume"]
    (1.0, 1.0)
    >>> record["inundated_area"]
    4.0
    """
    nodes = grid.number_of_nodes
    threshold = _threshold(threshold)
    release = _node_array(release_thickness, "release_thickness", nodes)
    if np.any(release < 0.0):
        raise ValueError("release_thickness: must be in [0, inf) m on every node")
    surface = _node_array(surface_before, "surface_before", nodes)
    reached = _node_array(inundation, "inundation", nodes)
    change = _node_array(deposit, "deposit", nodes)
    core = _domain(grid, None)
    cell_area = float(grid.dx * grid.dy)

    source = core & (release > 0.0)
    inundated = core & (reached > threshold)
    record = {
        "time": float(time),
        "threshold": threshold,
        "released_cells": float(np.sum(source)),
        "released_volume": float(release[source].sum()) * cell_area,
        "deposited_volume": float(np.clip(change[core], 0.0, None).sum()) * cell_area,
        "entrained_volume": float(np.clip(-change[core], 0.0, None).sum()) * cell_area,
        "outflow_volume": float(outflow_volume),
        "inundated_area": float(np.sum(inundated)) * cell_area,
    }
    length = height = math.nan
    crown = runout_origin(grid, source, surface)
    if crown is not None and np.any(inundated):
        length = runout_length(grid, inundated, crown)[0]
        distance = np.hypot(
            grid.x_of_node - grid.x_of_node[crown],
            grid.y_of_node - grid.y_of_node[crown],
        )
        at_length = np.flatnonzero(inundated & (distance == length))
        toe = at_length[np.argmin(surface[at_length])]
        height = float(surface[crown] - surface[toe])
    angle = height / length if length > 0.0 else math.nan
    record.update(
        runout_length=length,
        fall_height=height,
        travel_angle=angle,
        travel_angle_degrees=math.degrees(math.atan(angle))
        if math.isfinite(angle)
        else math.nan,
        time_to_rest=math.nan if time_to_rest is None else float(time_to_rest),
        simulated_time=float(simulated_time),
        max_speed=float(max_speed),
        wall_time=float(wall_time),
    )
    return record


def flow_event_record(
    flow,
    release_thickness,
    surface_before,
    time_to_rest,
    simulated_time,
    threshold=0.1,
    time=math.nan,
    outflow_volume=math.nan,
    wall_time=math.nan,
):
    """:func:`event_record` of a ``CoulombMixtureFlow`` run, before ``deposit()``.

    Reads ``mass_flow__max_thickness`` (inundation), ``mass_flow__thickness``
    (the deposit-to-be) and ``mass_flow__max_speed`` from the flow's grid, so
    call :meth:`~landlab_coulomb.CoulombMixtureFlow.reset_maxima` before the
    event and this before :meth:`~landlab_coulomb.CoulombMixtureFlow.deposit`.

    Parameters
    ----------
    flow : CoulombMixtureFlow
        The component after the run.
    release_thickness, surface_before : array of float
        As for :func:`event_record`.
    time_to_rest : float or None
        Simulated seconds to rest; None (or NaN) if the flow is not at rest.
    simulated_time : float
        Simulated seconds the runout ran.
    threshold, time, outflow_volume, wall_time : float, optional
        As for :func:`event_record`.

    Returns
    -------
    dict
    """
    grid = flow.grid
    at_node = grid.at_node
    core = grid.core_nodes
    speed = at_node["mass_flow__max_speed"][core]
    final_thickness = np.zeros(grid.number_of_nodes)
    final_thickness[core] = at_node["mass_flow__thickness"][core]
    return event_record(
        grid,
        release_thickness,
        surface_before,
        at_node["mass_flow__max_thickness"],
        final_thickness,
        threshold=threshold,
        time=time,
        time_to_rest=time_to_rest,
        simulated_time=simulated_time,
        max_speed=float(speed.max()) if speed.size else math.nan,
        outflow_volume=outflow_volume,
        wall_time=wall_time,
    )


def stack_event_records(records, prefix="", events=None):
    """Stack per-event records into an :class:`xarray.Dataset` over ``event``.

    Parameters
    ----------
    records : sequence of dict or ChangeMapScore
        One per event, all with the same keys (e.g. from :func:`event_record`
        or :func:`score_change_maps`).
    prefix : str, optional
        Put before every variable name, e.g. ``"mwr_"`` to merge a second
        model's records with :func:`xarray.merge`.
    events : sequence, optional
        Values of the ``event`` coordinate (default 0, 1, ...).

    Returns
    -------
    xarray.Dataset
        One variable per key, with ``units`` and ``description`` attributes
        from :data:`EVENT_RECORD_FIELDS` or :data:`SCORE_FIELDS`.

    Examples
    --------
    >>> data = stack_event_records(
    ...     [{"released_volume": 10.0}, {"released_volume": 20.0}]
    ... )
    >>> data["released_volume"].values.tolist(), data["released_volume"].units
    ([10.0, 20.0], 'm3')
    """
    import xarray as xr

    rows = [r.as_dict() if isinstance(r, ChangeMapScore) else dict(r) for r in records]
    keys = list(rows[0]) if rows else []
    for i, row in enumerate(rows):
        if list(row) != keys:
            raise ValueError(
                f"records: record {i} has keys {sorted(row)}, not those of "
                f"record 0, {sorted(keys)}"
            )
    if events is None:
        events = np.arange(len(rows))
    elif len(events) != len(rows):
        raise ValueError(
            f"events: must have one value per record ({len(rows)}), not {len(events)}"
        )
    known = {**SCORE_FIELDS, **EVENT_RECORD_FIELDS}
    variables = {}
    for key in keys:
        units, description = known.get(key, ("", ""))
        values = np.array([row[key] for row in rows], dtype=float)
        variables[prefix + key] = xr.Variable(
            "event", values, {"units": units, "description": description}
        )
    return xr.Dataset(variables, coords={"event": np.asarray(events)})


def run_mass_wasting_runout(
    grid,
    release_thickness,
    surface_before,
    regolith_thickness=None,
    parameters=None,
):
    """Run Landlab's ``MassWastingRunout`` on a copy of ``grid``.

    The copy has the grid's shape, spacing, origin and node status, the
    pre-event surface as ``topographic__elevation``, ``soil__thickness`` equal
    to ``regolith_thickness`` outside the release and to the release thickness
    inside it (``MassWastingRunout`` removes the source's soil from the
    surface itself), ``mass__wasting_id`` 1 on the released core nodes, a
    uniform ``particle__diameter``, and multiple-flow-direction routing
    (``FlowDirectorMFD``, diagonals, partition by slope), as in Landlab's
    tutorial. ``grid`` is not changed.

    Parameters
    ----------
    grid : RasterModelGrid
        The grid the event happens on.
    release_thickness : array of float
        Released vertical thickness (m, >= 0), one value per node.
    surface_before : array of float
        Surface before the release (m), with the release still in place.
    regolith_thickness : float or array of float, optional
        Erodible regolith (m, >= 0) outside the release; the tutorial's
        uniform 1.2 m if omitted.
    parameters : dict, optional
        ``MassWastingRunout`` keyword arguments, plus ``particle_diameter``
        (m); each key given replaces the one of
        :data:`MASS_WASTING_RUNOUT_TUTORIAL`.

    Returns
    -------
    (array of float, MassWastingRunout)
        The elevation change (m, after minus ``surface_before``; the source
        scar is negative) and the component, whose ``grid`` is the copy.

    Examples
    --------
    With the tutorial parameters on the 2021 Mount St. Helens scene this
    changes 310 cells, 189 of them among the 224 observed (Landlab's
    reference: 308 and 188; ``docs/coupling.md``).
    """
    from landlab import RasterModelGrid
    from landlab.components import FlowDirectorMFD
    from landlab.components.mass_wasting_runout import MassWastingRunout

    nodes = grid.number_of_nodes
    release = _node_array(release_thickness, "release_thickness", nodes)
    if np.any(release < 0.0):
        raise ValueError("release_thickness: must be in [0, inf) m on every node")
    surface = _node_array(surface_before, "surface_before", nodes)
    options = dict(MASS_WASTING_RUNOUT_TUTORIAL)
    for key in parameters or {}:
        if key not in options and key not in _MWR_KEYWORDS:
            raise ValueError(f"parameters: unknown MassWastingRunout parameter {key!r}")
    options.update(parameters or {})
    diameter = options.pop("particle_diameter")
    default_regolith = options.pop("regolith_thickness")
    if regolith_thickness is None:
        regolith_thickness = default_regolith
    regolith = np.broadcast_to(
        np.asarray(regolith_thickness, dtype=float), (nodes,)
    ).copy()
    if not np.all(np.isfinite(regolith)) or np.any(regolith < 0.0):
        raise ValueError("regolith_thickness: must be finite and in [0, inf) m")

    copy = RasterModelGrid(
        grid.shape,
        xy_spacing=(grid.dx, grid.dy),
        xy_of_lower_left=grid.xy_of_lower_left,
    )
    copy.status_at_node[:] = grid.status_at_node
    source = (grid.status_at_node == grid.BC_NODE_IS_CORE) & (release > 0.0)
    copy.add_field("topographic__elevation", surface.copy(), at="node")
    copy.add_field("soil__thickness", np.where(source, release, regolith), at="node")
    copy.add_field("mass__wasting_id", source.astype(int), at="node")
    copy.add_field("particle__diameter", np.full(nodes, float(diameter)), at="node")
    FlowDirectorMFD(copy, diagonals=True, partition_method="slope").run_one_step()
    options["critical_slope"] = list(options["critical_slope"])
    runout = MassWastingRunout(
        copy, tracked_attributes=["particle__diameter"], **options
    )
    if np.any(source):
        runout.run_one_step()
    change = copy.at_node["topographic__elevation"] - surface
    return change, runout


_MWR_KEYWORDS = (
    "deposition_rule",
    "grain_shear",
    "effective_qsi",
    "settle_deposit",
    "E_constraint",
    "save",
    "erosion_exponent",
    "vol_solids_concentration",
    "density_solids",
    "density_fluid",
    "gravity",
    "dist_to_full_qsc_constraint",
    "itL",
    "run_id",
)
