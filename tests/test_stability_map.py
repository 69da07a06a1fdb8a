"""The stability map's reduced version (``benchmarks/stability_map.py --quick``).

Every one of ours must pass its criterion, and every naive variant must fail
it where ``docs/stability_map.md`` says it fails, with the measured quantity on
the failing side of a physical bound: the same criterion fails on the naive
runs, so it is not vacuous.
"""

import json
import math

import pytest
import stability_map as sm


@pytest.fixture(scope="module")
def results():
    return sm.run_map(quick=True)


@pytest.mark.parametrize("name", list(sm.CASES))
def test_ours_passes(results, name):
    case = results["cases"][name]
    assert case["ours"]["passes"], (name, case["ours"])


@pytest.mark.parametrize("name", list(sm.CASES))
def test_naive_fails(results, name):
    case = results["cases"][name]
    assert not case["naive"]["passes"], (name, case["naive"])


def test_naive_failures_are_the_documented_ones(results):
    """What each naive method does, beyond failing the criterion."""
    cases = results["cases"]
    # The explicit switch is still moving at the end at every resolution.
    assert not any(cases["earth_pressure"]["naive"]["at_rest"])
    # Explicit friction never stops: it chatters after t*.
    friction = cases["basal_friction"]["naive"]
    assert friction["arrest_time_s"] is None
    assert friction["residual_speed_m_per_s"] > 1e-3
    # Without the static-interface rule the stable cone spreads.
    assert cases["static_face"]["naive"]["max_thickness_change_m"] > 0.1
    # Deleting thin cells loses more than 5 % of the bowl in one period.
    assert cases["thin_mass"]["naive"]["relative_volume_change"] < -0.05
    # Without the redo, first stages above CFL 1 are kept and the slab thickens.
    redo = cases["cfl_redo"]["naive"]
    assert redo["largest_accepted_cfl"] > 1.2
    assert redo["thickening"] > 1e-3
    assert redo["max_speed_m_per_s"] > cases["cfl_redo"]["ours"]["max_speed_m_per_s"]
    # Forward Euler drag at b dt > 2 leaves the speed bound.
    drag = cases["basal_drag"]["naive"]
    assert drag["drag_rate_times_first_step"] > 2.0
    assert drag["diverged"] is not None
    # First order keeps a few per cent of the driving force, and warns.
    order = cases["reconstruction"]["naive"]
    assert order["speed_ratio"] < 0.1 and order["coarse_grid_warning"]


def test_cfl_sweep(results):
    """Ours is stable at every cfl of the sweep, accurate at the default, and
    needs no redo there."""
    sweep = results["cfl_sweep"]
    assert set(sweep) == set(sm.SWEEP_SCENES)
    for name, entry in sweep.items():
        cfls = [row["cfl"] for row in entry["runs"]]
        assert cfls == list(sm.SWEEP_CFLS), name
        for row in entry["runs"]:
            assert row["stable"], (name, row)
            assert abs(row["relative_volume_change"]) < sm.VOLUME_TOLERANCE
            assert not row["nan"]
            assert row["largest_accepted_cfl"] <= 1.0, (name, row)
        default = entry["runs"][cfls.index(sm.DEFAULT_CFL)]
        assert default["accurate"] and default["redone_steps"] == 0, (name, default)
        assert entry["largest_good_cfl"] >= sm.DEFAULT_CFL, name
    assert results["cfl_sweep_passes"] and results["all_ours_pass"]


def test_main_exit_status(results, monkeypatch, tmp_path):
    """``main`` writes the JSON and the figure, and exits 1 once one of ours
    fails."""
    monkeypatch.setattr(sm, "RESULTS", tmp_path)
    monkeypatch.setattr(sm, "run_map", lambda quick: results)
    assert sm.main(["--quick"]) == 0
    written = json.loads((tmp_path / "stability_map_quick.json").read_text())
    assert written["all_ours_pass"] is True
    assert (tmp_path / "stability_map_quick.png").stat().st_size > 0
    failing = results | {"all_ours_pass": False}
    monkeypatch.setattr(sm, "run_map", lambda quick: failing)
    assert sm.main(["--quick"]) == 1


def test_largest_good_cfl_stops_at_the_first_bad_run():
    rows = [
        {"cfl": 0.3, "stable": True, "accurate": True},
        {"cfl": 0.6, "stable": True, "accurate": False},
        {"cfl": 0.9, "stable": True, "accurate": True},
    ]
    assert sm._largest_good(rows) == 0.3
    rows[0]["stable"] = False
    assert sm._largest_good(rows) is None


def test_speed_bound_of_a_column():
    """sqrt(2 g drop) + 2 sqrt(g H) for a 1 m column on a flat bed: 2 sqrt(g)."""
    grid, _, _ = sm.cws.column(4)
    assert sm.speed_bound(grid) == pytest.approx(2.0 * math.sqrt(sm.G), rel=1e-12)


def test_docs_tables_match_the_committed_results():
    """``docs/stability_map.md`` shows the tables of the committed full run."""
    results = json.loads((sm.RESULTS / "stability_map.json").read_text())
    assert results["mode"] == "full"
    block = sm.DOC.read_text().split(sm.BEGIN)[1].split(sm.END)[0]
    assert block.strip() == sm.tables(results).strip()
