"""The example landscape-evolution model with debris flows (landlab_coulomb.landscape).

Three centuries on a 24 x 17 valley of 10 m cells, a storm every 50 years.
The checks are made by this test on the fields it sees around every call of
the loop (the flow's ``add_release`` and ``deposit`` are wrapped), not read
from the model's own budget, which is checked against them. Volumes are
compared to round-off: 1e-13 of the soil volume on the grid (3.2e4 m3), the
bound n eps of a sum of n = 330 cells, 3e-9 m3 (measured errors: at most
9e-13 m3 with the screener, 2.7e-12 m3 with BedrockLandslider); elevations
(below 100 m) to 1e-12 m (measured: at most 7e-15 m).

Measured on the shared 2-core machine, one numba thread, kernels cached, the
machine otherwise idle (under load, about 5 times longer): the screener run
1.4 s with the MassWastingRunout comparison, the bedrock-landslide run 1.1 s,
the notebook 17 s; 30 s for this file and tests/test_scoring.py together.
"""

import time

import numba
import numpy as np
import pytest

from landlab_coulomb.landscape import DebrisFlowLandscape, initial_landscape
from landlab_coulomb.scoring import EVENT_RECORD_FIELDS, SCORE_FIELDS

DURATION = 300.0  # yr
DT = 10.0  # yr
EVENT_INTERVAL = 50.0  # yr
ROUND_OFF = 1e-13  # of the soil volume on the grid
ELEVATION_TOLERANCE = 1e-12  # m


def _instrument(model):
    """Wrap the calls of one event; return the list of per-event snapshots."""
    grid = model.grid
    at_node = grid.at_node
    flow = model.flow
    events = []

    def state():
        return {
            name: at_node[name].copy()
            for name in (
                "topographic__elevation",
                "soil__depth",
                "bedrock__elevation",
                "mass_flow__thickness",
            )
        }

    run_event = model.run_event
    add_release = flow.add_release
    deposit = flow.deposit

    def wrapped_run_event():
        events.append({"start": state(), "outflow_start": flow.outflow_volume})
        record = run_event()
        events[-1]["end"] = state()
        events[-1]["outflow_end"] = flow.outflow_volume
        return record

    def wrapped_add_release(thickness, pore_pressure_ratio=None):
        events[-1]["released"] = state()
        events[-1]["release"] = np.array(thickness, dtype=float)
        volume = add_release(thickness, pore_pressure_ratio=pore_pressure_ratio)
        events[-1]["flow_volume_after_release"] = flow.volume
        return volume

    def wrapped_deposit():
        events[-1]["before_deposit"] = state()
        events[-1]["max_thickness"] = at_node["mass_flow__max_thickness"].copy()
        events[-1]["flow_volume_before_deposit"] = flow.volume
        deposit()
        events[-1]["after_deposit"] = state()

    model.run_event = wrapped_run_event
    flow.add_release = wrapped_add_release
    flow.deposit = wrapped_deposit
    return events


def _run(model):
    """Run the loop step by step, on one numba thread (module fixtures are
    made before the suite's per-test thread setting); return the events, the
    largest |bedrock + soil - topography| on core nodes after each step and
    the wall time."""
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        return _run_steps(model)
    finally:
        numba.set_num_threads(threads)


def _run_steps(model):
    events = _instrument(model)
    grid = model.grid
    core = grid.core_nodes
    at_node = grid.at_node
    mismatches = []
    start = time.perf_counter()
    while model.time < DURATION - 1e-9:
        model.run_one_step(DT)
        mismatches.append(
            np.abs(
                at_node["bedrock__elevation"][core]
                + at_node["soil__depth"][core]
                - at_node["topographic__elevation"][core]
            ).max()
        )
    return events, np.array(mismatches), time.perf_counter() - start


@pytest.fixture(scope="module")
def screened():
    grid = initial_landscape(shape=(24, 17))
    model = DebrisFlowLandscape(
        grid, event_interval=EVENT_INTERVAL, compare_with_mass_wasting_runout=True
    )
    events, mismatches, wall = _run(model)
    return model, events, mismatches, wall


@pytest.fixture(scope="module")
def landslid():
    grid = initial_landscape(shape=(24, 17))
    model = DebrisFlowLandscape(
        grid, event_interval=EVENT_INTERVAL, trigger="bedrock_landslider"
    )
    events, mismatches, wall = _run(model)
    return model, events, mismatches, wall


def _volume(values, grid):
    return float(values[grid.core_nodes].sum()) * grid.dx * grid.dy


def test_the_loop_runs_its_events_and_some_release(screened):
    model, events, _, wall = screened
    assert len(events) == int(DURATION / EVENT_INTERVAL)
    released = [_volume(e["release"], model.grid) for e in events]
    # With seed 0 the storms of years 50, 100 and 200 are large enough.
    assert sum(volume > 0.0 for volume in released) >= 2
    assert model.records["time"].values.tolist() == [50.0 * (i + 1) for i in range(6)]
    assert wall < 60.0


def test_soil_balance_through_the_release(screened):
    model, events, _, _ = screened
    grid = model.grid
    core = grid.core_nodes
    for event in events:
        start, released = event["start"], event["released"]
        soil_volume = _volume(start["soil__depth"], grid)
        release = event["release"]
        # The screener takes soil only: bedrock is unchanged bit for bit, and the
        # soil and the surface fall by the release thickness.
        assert np.array_equal(
            start["bedrock__elevation"], released["bedrock__elevation"]
        )
        fall = start["soil__depth"][core] - released["soil__depth"][core]
        assert np.allclose(fall, release[core], rtol=0.0, atol=ELEVATION_TOLERANCE)
        drop = (
            start["topographic__elevation"][core]
            - released["topographic__elevation"][core]
        )
        assert np.allclose(drop, release[core], rtol=0.0, atol=ELEVATION_TOLERANCE)
        # The release reaches the flow through add_release, not the field.
        assert np.array_equal(
            start["mass_flow__thickness"], released["mass_flow__thickness"]
        )
        assert (
            abs(event["flow_volume_after_release"] - _volume(release, grid))
            <= ROUND_OFF * soil_volume
        )
        assert (
            abs(
                _volume(start["soil__depth"], grid)
                - _volume(released["soil__depth"], grid)
                - event["flow_volume_after_release"]
            )
            <= ROUND_OFF * soil_volume
        )


def test_volume_budget_through_runout_and_deposit(screened):
    model, events, _, _ = screened
    grid = model.grid
    for event in events:
        soil_volume = _volume(event["start"]["soil__depth"], grid)
        outflow = event["outflow_end"] - event["outflow_start"]
        # soil + flow + outflow is constant through screen -> release -> flow
        # -> deposit.
        released = event["flow_volume_after_release"]
        assert (
            abs(event["flow_volume_before_deposit"] + outflow - released)
            <= ROUND_OFF * soil_volume
        )
        soil_start = _volume(event["start"]["soil__depth"], grid)
        soil_end = _volume(event["end"]["soil__depth"], grid)
        assert abs(soil_end + outflow - soil_start) <= ROUND_OFF * soil_volume
        assert np.array_equal(
            event["start"]["bedrock__elevation"], event["end"]["bedrock__elevation"]
        )
        assert _volume(event["end"]["mass_flow__thickness"], grid) == 0.0


def test_the_models_own_budget_agrees(screened):
    model, events, _, _ = screened
    for budget, event in zip(model.budgets, events, strict=True):
        scale = ROUND_OFF * budget["soil_before"]
        for name in ("release_error", "runout_error", "event_error"):
            assert abs(budget[name]) <= scale, name
        assert budget["change_outside_deposit"] == 0.0
        assert budget["deposit_error"] <= ELEVATION_TOLERANCE
        assert budget["released"] == pytest.approx(
            _volume(event["release"], model.grid), rel=ROUND_OFF, abs=0.0
        )


def test_bedrock_plus_soil_is_topography(screened):
    model, events, mismatches, _ = screened
    scale = ELEVATION_TOLERANCE
    assert mismatches.max() <= scale
    core = model.grid.core_nodes
    for event in events:
        end = event["end"]
        mismatch = (
            end["bedrock__elevation"]
            + end["soil__depth"]
            - end["topographic__elevation"]
        )
        assert np.abs(mismatch[core]).max() <= scale


def test_deposits_change_topography_only_where_the_flow_stopped(screened):
    model, events, _, _ = screened
    core = model.grid.core_nodes
    for event in events:
        before, after = event["before_deposit"], event["after_deposit"]
        final = before["mass_flow__thickness"][core]
        change = (
            after["topographic__elevation"][core]
            - before["topographic__elevation"][core]
        )
        soil_change = after["soil__depth"][core] - before["soil__depth"][core]
        stopped = final > 0.0
        # Exactly nothing where no flow stopped ...
        assert np.all(change[~stopped] == 0.0)
        assert np.all(soil_change[~stopped] == 0.0)
        # ... and the final thickness where it did (to round-off).
        assert np.allclose(
            change[stopped], final[stopped], rtol=0.0, atol=ELEVATION_TOLERANCE
        )
        assert np.allclose(
            soil_change[stopped], final[stopped], rtol=0.0, atol=ELEVATION_TOLERANCE
        )
        # Over the whole event the surface changed only in the release or
        # where the flow passed.
        whole = (
            event["end"]["topographic__elevation"][core]
            - event["start"]["topographic__elevation"][core]
        )
        reached = (event["release"][core] > 0.0) | (event["max_thickness"][core] > 0.0)
        assert np.all(whole[~reached] == 0.0)
        assert np.all(event["max_thickness"][core][stopped] > 0.0)


def test_records_are_the_event_records_with_their_units(screened):
    model, events, _, _ = screened
    records = model.records
    assert records.sizes["event"] == len(events)
    for name in EVENT_RECORD_FIELDS:
        assert name in records
        assert records[name].attrs["units"] == EVENT_RECORD_FIELDS[name][0]
    released = records["released_volume"].values
    expected = [_volume(e["release"], model.grid) for e in events]
    assert np.allclose(released, expected, rtol=ROUND_OFF, atol=0.0)
    left = records["deposited_volume"].values + records["outflow_volume"].values
    assert np.allclose(left, released, rtol=1e-12, atol=1e-9)
    moved = released > 0.0
    # Every flow on this terrain came to rest within max_event_time (300 s).
    assert np.all(np.isfinite(records["time_to_rest"].values[moved]))
    assert np.all(records["time_to_rest"].values[moved] < 300.0)
    angle = records["fall_height"].values / records["runout_length"].values
    assert np.allclose(records["travel_angle"].values[moved], angle[moved], rtol=1e-15)
    assert np.all(records["max_speed"].values[moved] > 0.0)
    assert np.all(np.isnan(records["runout_length"].values[~moved]))


def test_comparison_with_mass_wasting_runout_on_the_same_releases(screened):
    model, events, _, _ = screened
    records = model.records
    core_count = model.grid.number_of_core_nodes
    for name in SCORE_FIELDS:
        assert "score_" + name in records
    table = (
        records["score_hits"]
        + records["score_misses"]
        + records["score_false_alarms"]
        + records["score_correct_negatives"]
    )
    assert np.all(table.values == core_count)
    assert np.array_equal(
        records["mwr_released_volume"].values, records["released_volume"].values
    )
    # MassWastingRunout keeps volume to its flux rounding (1e-8 m per cell).
    kept = (
        records["mwr_deposited_volume"]
        - records["mwr_entrained_volume"]
        + records["mwr_outflow_volume"]
    )
    assert np.allclose(kept.values, records["released_volume"].values, atol=1e-4)
    maps = model.maps
    assert maps["mwr_topography_change"].dims == ("event", "y", "x")
    moved = records["released_volume"].values > 0.0
    assert np.all(records["score_hits"].values[moved] > 0)


def test_maps_of_every_event(screened):
    model, events, _, _ = screened
    maps = model.maps
    rows, cols = model.grid.shape
    assert maps["factor_of_safety"].shape == (len(events), rows, cols)
    for i, event in enumerate(events):
        release = maps["release_thickness"].values[i].reshape(-1)
        assert np.array_equal(release, event["release"])
        change = maps["topography_change"].values[i].reshape(-1)
        expected = (
            event["end"]["topographic__elevation"]
            - event["start"]["topographic__elevation"]
        )
        assert np.array_equal(change, expected)
    fs = maps["factor_of_safety"].values
    released = maps["release_thickness"].values > 0.0
    # Released where the screener's factor of safety was below 1.
    assert np.all(fs[released] < 1.0)


def test_wall_times_are_split_by_part(screened):
    model, events, _, wall = screened
    parts = model.wall_times
    assert set(parts) == {
        "landscape",
        "screening",
        "runout",
        "deposit",
        "mass_wasting_runout",
    }
    assert sum(parts.values()) <= wall * 1.01 + 0.01
    assert len(model.event_wall_times) == len(events)


def test_bedrock_landslider_trigger_budget(landslid):
    model, events, mismatches, _ = landslid
    grid = model.grid
    core = grid.core_nodes
    released = [_volume(e["release"], grid) for e in events]
    assert sum(volume > 0.0 for volume in released) >= 1
    assert mismatches.max() <= ELEVATION_TOLERANCE
    for event in events:
        start, end = event["start"], event["end"]
        scale = ROUND_OFF * _volume(start["soil__depth"], grid)
        outflow = event["outflow_end"] - event["outflow_start"]
        # Bedrock and soil fail together; what fails reaches the flow, and
        # deposits as soil: soil + bedrock + flow + outflow is constant.
        solid_loss = _volume(
            start["soil__depth"] - event["released"]["soil__depth"], grid
        ) + _volume(
            start["bedrock__elevation"] - event["released"]["bedrock__elevation"], grid
        )
        assert abs(solid_loss - event["flow_volume_after_release"]) <= scale
        change = _volume(end["soil__depth"] - start["soil__depth"], grid) + _volume(
            end["bedrock__elevation"] - start["bedrock__elevation"], grid
        )
        assert abs(change + outflow) <= scale
        # Nothing changes where BedrockLandslider did not fail and no flow went.
        whole = end["topographic__elevation"] - start["topographic__elevation"]
        reached = (event["release"] > 0.0) | (event["max_thickness"] > 0.0)
        assert np.all(whole[core][~reached[core]] == 0.0)
        # Its own runout is taken back: no landslide deposition is left.
        assert np.all(grid.at_node["landslide__deposition"] == 0.0)


def test_initial_landscape_is_consistent():
    grid = initial_landscape(shape=(10, 7), spacing=5.0, soil_depth=0.5, seed=3)
    at_node = grid.at_node
    assert np.array_equal(
        at_node["bedrock__elevation"] + at_node["soil__depth"],
        at_node["topographic__elevation"],
    )
    outlet = np.flatnonzero(grid.status_at_node == grid.BC_NODE_IS_FIXED_VALUE)
    assert outlet.tolist() == [3]
    assert at_node["soil__depth"][outlet[0]] == 0.0
    z = at_node["topographic__elevation"]
    assert z[outlet[0]] < z[outlet[0] + 7]
    assert np.all(grid.status_at_node[grid.boundary_nodes] != grid.BC_NODE_IS_CORE)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"trigger": "earthquake"}, "trigger: must be one of"),
        ({"event_interval": 0.0}, r"event_interval: must be in \(0, inf\) yr"),
        ({"max_event_time": -1.0}, r"max_event_time: must be in \(0, inf\) s"),
        ({"uplift_rate": -1e-3}, r"uplift_rate: must be in \[0, inf\) m/yr"),
        ({"threshold": float("nan")}, "threshold: must be finite"),
        ({"flow_parameters": 3}, "flow_parameters: must be a dict"),
        (
            {"flow_parameters": {"friction": 30.0}},
            "flow_parameters: CoulombMixtureFlow has no parameter 'friction'",
        ),
        (
            {"screener_parameters": {"grid": None}},
            "screener_parameters: SourceAreaScreener has no parameter 'grid'",
        ),
    ],
)
def test_bad_parameters_raise_value_error(kwargs, message):
    grid = initial_landscape(shape=(8, 7))
    fields = set(grid.at_node)
    with pytest.raises(ValueError, match=message):
        DebrisFlowLandscape(grid, **kwargs)
    assert set(grid.at_node) == fields  # nothing was added before the error


def test_grid_without_bedrock_or_inconsistent_is_refused():
    grid = initial_landscape(shape=(8, 7))
    grid.at_node["bedrock__elevation"][24] += 1.0  # a core node
    with pytest.raises(ValueError, match="bedrock__elevation \\+ soil__depth"):
        DebrisFlowLandscape(grid)
    grid.at_node.pop("bedrock__elevation")
    with pytest.raises(ValueError, match="grid: needs the node field"):
        DebrisFlowLandscape(grid)
    with pytest.raises(ValueError, match=r"shape: rows and columns must be >= 5"):
        initial_landscape(shape=(4, 9))
    with pytest.raises(ValueError, match=r"spacing: must be in \(0, inf\) m"):
        initial_landscape(spacing=0.0)
