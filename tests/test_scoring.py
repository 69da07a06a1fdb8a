"""The scorer and the per-event record of landlab_coulomb.scoring, by hand.

Every expected number below is counted or computed by hand from the small
grids drawn in the comments (rows are printed top row first, as on a map).
"""

import math

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb.scoring import (
    EVENT_RECORD_FIELDS,
    MASS_WASTING_RUNOUT_TUTORIAL,
    SCORE_FIELDS,
    ChangeMapScore,
    event_record,
    flow_event_record,
    run_mass_wasting_runout,
    runout_length,
    runout_origin,
    score_change_maps,
    stack_event_records,
)


def _map(grid, rows):
    """A node array from rows written top row first."""
    return np.asarray(rows, dtype=float)[::-1].reshape(-1).copy()


@pytest.fixture
def grid():
    # 5 rows x 6 columns, 10 m cells: the core is the inner 3 x 4 = 12 nodes.
    return RasterModelGrid((5, 6), xy_spacing=10.0)


def test_contingency_counts_and_skill_by_hand(grid):
    modelled = _map(
        grid,
        [
            [0, 0, 0, 0, 0, 0],
            [0, -2.0, 0.5, 0.0, 0.0, 0],
            [0, 0.0, 0.3, 0.2, 0.05, 0],
            [0, 0.0, 0.0, 0.0, 0.0, 0],
            [0, 0, 0, 0, 0, 0],
        ],
    )
    observed = _map(
        grid,
        [
            [0, 0, 0, 0, 0, 0],
            [0, -1.5, 0.0, 0.0, 0.0, 0],
            [0, 0.0, 0.4, 0.6, 0.3, 0],
            [0, 0.0, 0.0, 0.2, 0.0, 0],
            [0, 0, 0, 0, 0, 0],
        ],
    )
    score = score_change_maps(modelled, observed, grid, threshold=0.1)
    # Changed (|change| > 0.1): modelled {scar, 0.5, 0.3, 0.2} = 4 cells;
    # observed {scar, 0.4, 0.6, 0.3, 0.2 (bottom row)} = 5 cells. Both: the
    # scar, 0.3/0.4 and 0.2/0.6 -> 3 hits; the 0.5 cell is a false alarm; the
    # 0.05/0.3 and 0.0/0.2 cells are misses; 12 - 3 - 1 - 2 = 6 correct
    # negatives.
    assert (score.hits, score.false_alarms, score.misses) == (3, 1, 2)
    assert score.correct_negatives == 6
    assert score.threat_score == pytest.approx(3 / 6, abs=1e-15)
    # Heidke: 2 (a d - b c) / ((a + c)(c + d) + (a + b)(b + d))
    #       = 2 (18 - 2) / (5 * 8 + 4 * 7) = 32 / 68.
    assert score.heidke_skill_score == pytest.approx(32 / 68, abs=1e-15)
    # Deposits above 0.1 m, times 100 m2: modelled 0.5 + 0.3 + 0.2 = 1.0;
    # observed 0.4 + 0.6 + 0.3 + 0.2 = 1.5.
    assert score.modelled_deposited_volume == pytest.approx(100.0, rel=1e-14)
    assert score.observed_deposited_volume == pytest.approx(150.0, rel=1e-14)
    assert math.isnan(score.modelled_runout)  # no source given


def test_threshold_is_strict_and_applied_to_both_maps(grid):
    modelled = np.zeros(grid.number_of_nodes)
    observed = np.zeros(grid.number_of_nodes)
    node = int(grid.core_nodes[0])
    modelled[node] = 0.1
    observed[node] = 0.1 + 1e-12
    score = score_change_maps(modelled, observed, grid, threshold=0.1)
    # 0.1 is not above 0.1: a miss, not a hit.
    assert (score.hits, score.misses, score.false_alarms) == (0, 1, 0)
    assert score.correct_negatives == 11
    score = score_change_maps(modelled, observed, grid, threshold=0.05)
    assert (score.hits, score.misses, score.false_alarms) == (1, 0, 0)
    assert score.threat_score == 1.0
    assert score.heidke_skill_score == 1.0


def test_only_the_domain_counts(grid):
    modelled = np.zeros(grid.number_of_nodes)
    observed = np.zeros(grid.number_of_nodes)
    modelled[0] = 5.0  # a boundary node: ignored by default
    observed[0] = 5.0
    score = score_change_maps(modelled, observed, grid)
    assert (score.hits, score.correct_negatives) == (0, 12)
    assert math.isnan(score.threat_score)
    assert math.isnan(score.heidke_skill_score)
    everything = np.ones(grid.number_of_nodes, dtype=bool)
    score = score_change_maps(modelled, observed, grid, domain=everything)
    assert (score.hits, score.correct_negatives) == (1, 29)


def test_cell_area_of_unequal_spacing():
    grid = RasterModelGrid((3, 3), xy_spacing=(2.0, 3.0))
    change = np.zeros(9)
    change[4] = 0.5
    score = score_change_maps(change, change, grid, threshold=0.1)
    assert score.modelled_deposited_volume == 0.5 * 6.0


def test_runout_from_the_crown_of_the_source(grid):
    # The source is nodes 7 and 8 (row 1, columns 1-2); the pre-event surface
    # rises to the right, so the crown is node 8 at x = 20 m.
    elevation = grid.x_of_node.copy()
    source = np.zeros(grid.number_of_nodes, dtype=bool)
    source[[7, 8]] = True
    assert runout_origin(grid, source, elevation) == 8
    modelled = np.zeros(grid.number_of_nodes)
    observed = np.zeros(grid.number_of_nodes)
    modelled[[8, 9, 16]] = [-1.0, 0.5, 0.5]  # 16: x = 40, y = 20
    observed[[8, 21]] = [-1.0, 0.5]  # 21: x = 30, y = 30
    score = score_change_maps(
        modelled, observed, grid, threshold=0.1, source=source, elevation=elevation
    )
    assert score.modelled_runout == pytest.approx(math.hypot(20.0, 10.0), rel=1e-15)
    assert score.observed_runout == pytest.approx(math.hypot(10.0, 20.0), rel=1e-15)


def test_runout_quantile_leaves_out_the_farthest_percent():
    # 101 reached cells along a row at 0, 1, ..., 100 m from the origin: the
    # 99 % quantile is the 100th smallest distance, 99 m (100/101 >= 0.99,
    # 99/101 < 0.99).
    grid = RasterModelGrid((3, 103), xy_spacing=1.0)
    reached = np.zeros(grid.number_of_nodes, dtype=bool)
    reached[103 + 1 : 103 + 102] = True
    length, toe = runout_length(grid, reached, 104)
    assert length == 99.0
    assert toe == 104 + 99
    assert runout_length(grid, np.zeros_like(reached), 104)[1] is None


def test_thickness_correlation_inside_the_observed_deposit(grid):
    core = grid.core_nodes
    observed = np.zeros(grid.number_of_nodes)
    modelled = np.zeros(grid.number_of_nodes)
    observed[core[:3]] = [1.0, 2.0, 3.0]
    modelled[core[:3]] = [2.0, 4.0, 6.0]
    modelled[core[5]] = 9.0  # outside the observed deposit: not counted
    score = score_change_maps(modelled, observed, grid)
    assert score.thickness_correlation == pytest.approx(1.0, abs=1e-15)
    modelled[core[:3]] = [3.0, 2.0, 1.0]
    score = score_change_maps(modelled, observed, grid)
    assert score.thickness_correlation == pytest.approx(-1.0, abs=1e-15)
    # r of (1, 2, 3) against (1, 3, 2): cov 0.5 / (var 1 * var 1) = 0.5.
    modelled[core[:3]] = [1.0, 3.0, 2.0]
    score = score_change_maps(modelled, observed, grid)
    assert score.thickness_correlation == pytest.approx(0.5, abs=1e-15)
    observed[core[1:3]] = 0.0  # one deposit cell left: no correlation
    assert math.isnan(score_change_maps(modelled, observed, grid).thickness_correlation)


def test_score_as_dict_has_every_documented_field(grid):
    score = score_change_maps(np.zeros(30), np.zeros(30), grid)
    assert isinstance(score, ChangeMapScore)
    assert list(score.as_dict()) == list(SCORE_FIELDS)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"threshold": -0.1}, "threshold: must be in"),
        ({"threshold": float("nan")}, "threshold: must be in"),
        ({"threshold": True}, "threshold: must be a number"),
        ({"modelled_change": np.zeros(29)}, "modelled_change: must be an array"),
        ({"observed_change": np.full(30, np.nan)}, "observed_change: must be finite"),
        ({"source": np.zeros(30, dtype=int)}, None),
        ({"source": np.zeros(30)}, "source: must be a boolean"),
        ({"source": np.full(30, 2)}, "source: must hold only 0 and 1"),
        ({"domain": np.zeros(7, dtype=bool)}, "domain: must be a boolean"),
    ],
)
def test_bad_input_raises_value_error_naming_the_parameter(grid, kwargs, message):
    arguments = {
        "modelled_change": np.zeros(30),
        "observed_change": np.zeros(30),
        "grid": grid,
        "elevation": np.zeros(30),
    }
    arguments.update(kwargs)
    if message is None:
        score_change_maps(**arguments)  # 0/1 integers are a valid mask
        return
    with pytest.raises(ValueError, match=message):
        score_change_maps(**arguments)


def test_event_record_by_hand():
    # 5 x 7 grid of 10 m cells on a plane falling 2 m per cell to the right.
    grid = RasterModelGrid((5, 7), xy_spacing=10.0)
    bed = 20.0 - 0.2 * grid.x_of_node
    release = np.zeros(35)
    release[[8, 15]] = [1.0, 2.0]  # (row 1, col 1) and (row 2, col 1)
    surface = bed + release
    # The crown is node 15, surface 18 + 2 = 20 m (node 8: 18 + 1 = 19 m).
    inundation = np.zeros(35)
    inundation[[8, 15, 16, 10, 24]] = [1.0, 2.0, 0.5, 0.4, 0.3]
    inundation[12] = 0.05  # below the threshold
    deposit = np.zeros(35)
    deposit[[10, 24]] = [1.5, 1.6]
    deposit[16] = -0.2  # entrained
    record = event_record(
        grid,
        release,
        surface,
        inundation,
        deposit,
        threshold=0.1,
        time=50.0,
        time_to_rest=None,
        simulated_time=30.0,
        max_speed=7.5,
        outflow_volume=0.0,
        wall_time=0.25,
    )
    assert list(record) == list(EVENT_RECORD_FIELDS)
    assert record["released_cells"] == 2.0
    assert record["released_volume"] == pytest.approx(300.0, rel=1e-15)
    assert record["deposited_volume"] == pytest.approx(310.0, rel=1e-15)
    assert record["entrained_volume"] == pytest.approx(20.0, rel=1e-14)
    assert record["inundated_area"] == 500.0
    # Distances from node 15 (x 10, y 20): 8 -> 10, 16 -> 10,
    # 10 (x 30, y 10) -> sqrt(500), 24 (x 30, y 30) -> sqrt(500). Five
    # cells: the quantile is the largest, sqrt(500), reached by 10 and 24;
    # both lie at x = 30 (bed 14 m), so the toe's surface is 14 m.
    assert record["runout_length"] == pytest.approx(math.sqrt(500.0), rel=1e-15)
    assert record["fall_height"] == pytest.approx(6.0, rel=1e-14)
    assert record["travel_angle"] == pytest.approx(6.0 / math.sqrt(500.0), rel=1e-14)
    assert record["travel_angle_degrees"] == pytest.approx(
        math.degrees(math.atan(6.0 / math.sqrt(500.0))), rel=1e-14
    )
    assert math.isnan(record["time_to_rest"])
    assert (record["time"], record["simulated_time"], record["max_speed"]) == (
        50.0,
        30.0,
        7.5,
    )


def test_event_record_toe_is_the_lowest_cell_at_the_runout_distance():
    grid = RasterModelGrid((5, 5), xy_spacing=1.0)
    surface = np.zeros(25)
    release = np.zeros(25)
    release[12] = 1.0  # centre, x = y = 2
    surface[12] = 5.0
    inundation = np.zeros(25)
    inundation[[12, 11, 13]] = 1.0  # both 1 m from the crown
    surface[11], surface[13] = 1.0, -2.0
    record = event_record(grid, release, surface, inundation, np.zeros(25))
    assert record["runout_length"] == 1.0
    assert record["fall_height"] == 7.0


def test_event_record_with_nothing_released():
    grid = RasterModelGrid((4, 4))
    zeros = np.zeros(16)
    record = event_record(grid, zeros, zeros, zeros, zeros, time_to_rest=0.0)
    assert record["released_volume"] == 0.0
    assert record["inundated_area"] == 0.0
    assert record["time_to_rest"] == 0.0
    for name in ("runout_length", "fall_height", "travel_angle"):
        assert math.isnan(record[name])


def test_event_record_rejects_negative_release():
    grid = RasterModelGrid((4, 4))
    release = np.zeros(16)
    release[5] = -1.0
    with pytest.raises(ValueError, match="release_thickness: must be in"):
        event_record(grid, release, np.zeros(16), np.zeros(16), np.zeros(16))


def test_stack_event_records_into_a_dataset():
    grid = RasterModelGrid((4, 4))
    zeros = np.zeros(16)
    release = zeros.copy()
    release[5] = 2.0
    records = [
        event_record(grid, release, zeros, release, release, time=10.0),
        event_record(grid, zeros, zeros, zeros, zeros, time=20.0),
    ]
    data = stack_event_records(records)
    assert data.sizes["event"] == 2
    assert data["time"].values.tolist() == [10.0, 20.0]
    assert data["released_volume"].values.tolist() == [2.0, 0.0]
    assert data["runout_length"].attrs["units"] == "m"
    assert set(data.data_vars) == set(EVENT_RECORD_FIELDS)
    scores = stack_event_records(
        [score_change_maps(release, release, grid)], prefix="score_", events=[7]
    )
    assert scores["score_hits"].values.tolist() == [1.0]
    assert scores["event"].values.tolist() == [7]
    assert scores["score_heidke_skill_score"].attrs["units"] == "1"
    with pytest.raises(ValueError, match="records: record 1 has keys"):
        stack_event_records([{"a": 1.0}, {"b": 2.0}])
    with pytest.raises(ValueError, match="events: must have one value per record"):
        stack_event_records(records, events=[1])


def test_flow_event_record_reads_the_flow_fields():
    from landlab_coulomb import CoulombMixtureFlow

    grid = RasterModelGrid((8, 10), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    z = grid.add_field("topographic__elevation", 0.6 * (10.0 - grid.x_of_node))
    thickness = grid.add_zeros("mass_flow__thickness", at="node")
    flow = CoulombMixtureFlow(grid, bed_friction_angle=25.0, order=1)
    release = np.zeros(grid.number_of_nodes)
    release[[32, 42]] = 1.0  # column 2 of rows 3 and 4
    surface = z + release
    flow.add_release(release)
    flow.reset_maxima()
    elapsed = flow.run_until_rest(60.0)
    record = flow_event_record(flow, release, surface, elapsed, elapsed)
    core = grid.core_nodes
    assert record["released_volume"] == 2.0
    assert record["deposited_volume"] == pytest.approx(thickness[core].sum(), rel=1e-12)
    reached = grid.at_node["mass_flow__max_thickness"] > 0.1
    assert record["inundated_area"] == float(reached[core].sum())
    assert record["max_speed"] == grid.at_node["mass_flow__max_speed"][core].max()
    assert record["time_to_rest"] == elapsed


def test_mass_wasting_runout_conserves_volume_on_a_small_slope():
    grid = RasterModelGrid((12, 7), xy_spacing=10.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    # A 0.4 slope above y = 50 m running onto a floor of 0.02 slope, inside
    # walls: nothing can leave.
    surface = 0.4 * np.maximum(grid.y_of_node - 50.0, 0.0)
    surface += 0.02 * np.abs(grid.x_of_node - 30.0) + 0.02 * grid.y_of_node
    release = np.zeros(grid.number_of_nodes)
    release[[73, 66, 67]] = 3.0
    before = surface.copy()
    change, runout = run_mass_wasting_runout(grid, release, surface)
    assert np.array_equal(surface, before)  # the caller's arrays are not changed
    assert change[[73, 66, 67]].max() < 0.0  # the scar
    core = grid.core_nodes
    # MassWastingRunout rounds its fluxes to 1e-8 m; the volume on the grid
    # is kept to that.
    assert abs(change[core].sum()) * 100.0 < 1e-5
    assert change[core].max() > 0.1  # something was deposited
    assert runout.grid is not grid
    with pytest.raises(ValueError, match="parameters: unknown"):
        run_mass_wasting_runout(grid, release, surface, parameters={"qsc": 1.0})


def test_tutorial_parameters_are_the_tutorials():
    assert MASS_WASTING_RUNOUT_TUTORIAL["critical_slope"] == (0.156,)
    assert MASS_WASTING_RUNOUT_TUTORIAL["threshold_flux"] == 0.766
    assert MASS_WASTING_RUNOUT_TUTORIAL["erosion_coefficient"] == 0.0337443


def test_mass_wasting_runout_on_mount_st_helens_matches_landlab_reference():
    """Landlab's tutorial reports 308 changed cells, 188 of the 224 observed."""
    from landlab_coulomb.scenes import msh2021

    try:
        grid = msh2021()
    except FileNotFoundError:
        pytest.skip("the msh2021 data are not available")
    thickness = grid.at_node["mass_flow__thickness"]
    surface = grid.at_node["topographic__elevation"] + thickness
    change, _ = run_mass_wasting_runout(grid, thickness, surface)
    observed = grid.at_node["observed__elevation_change"]
    score = score_change_maps(
        change, observed, grid, threshold=0.0, source=thickness > 0, elevation=surface
    )
    # Measured: 310 changed (189 hits + 121 false alarms), 35 misses; the
    # tutorial's own set-up gives 308, 188, 120 and 36.
    assert (score.hits, score.false_alarms, score.misses) == (189, 121, 35)
    assert score.hits + score.misses == 224
