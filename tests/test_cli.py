"""Tests of the scenes (landlab_coulomb.scenes) and the command line (cli)."""

import numpy as np
import pytest
import xarray as xr
from conftest import msh2021_or_skip
from landlab import NodeStatus

from landlab_coulomb import cli
from landlab_coulomb.scenes import find_data_dir, msh2021, synthetic_valley

SUMMARY_LABELS = (
    "released volume",
    "runout (99% volume)",
    "drop, H/L",
    "max speed",
    "time to rest",
    "wall time",
    "volume balance",
)


# ---------------------------------------------------------------------------
# synthetic valley
# ---------------------------------------------------------------------------


def test_synthetic_valley_shape_and_release():
    grid = synthetic_valley(spacing=10.0)
    assert grid.shape == (150, 250)
    h = grid.at_node["mass_flow__thickness"]
    volume = h.sum() * grid.dx * grid.dy
    # (pi / 12) * 10 m * 300 m * 130 m = 102,102 m3 for the continuous lens
    assert volume == pytest.approx(np.pi / 12 * 10.0 * 300.0 * 130.0, rel=0.02)
    assert h.max() <= 10.0
    assert np.all(h[grid.boundary_nodes] == 0.0)


def test_synthetic_valley_terrain():
    grid = synthetic_valley(spacing=10.0)
    z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    # The channel floor (lowest node of each column) falls steeply at the head
    # and gently on the fan.
    floor = z[1:-1].min(axis=0)
    steep = np.degrees(np.arctan((floor[20] - floor[40]) / 200.0))
    gentle = np.degrees(np.arctan((floor[200] - floor[240]) / 400.0))
    assert 25.0 < steep < 35.0
    assert 1.0 < gentle < 6.0
    assert np.all(np.diff(floor) < 0.0)
    # Walls rise on both sides of the channel in the upper valley.
    column = z[:, 50]
    lowest = int(np.argmin(column))
    assert column[1] > column[lowest] + 100.0
    assert column[-2] > column[lowest] + 100.0


def test_synthetic_valley_is_deterministic_and_resolution_free():
    a = synthetic_valley(spacing=25.0)
    b = synthetic_valley(spacing=25.0)
    assert np.array_equal(
        a.at_node["topographic__elevation"], b.at_node["topographic__elevation"]
    )
    assert a.shape == (60, 100)


def test_synthetic_valley_boundaries():
    grid = synthetic_valley(spacing=50.0)
    status = grid.status_at_node
    for edge in (
        grid.nodes_at_left_edge,
        grid.nodes_at_top_edge,
        grid.nodes_at_bottom_edge,
    ):
        assert np.all(status[edge] == NodeStatus.CLOSED)
    assert np.all(status[grid.nodes_at_right_edge[1:-1]] == NodeStatus.FIXED_VALUE)


def test_synthetic_valley_rejects_bad_spacing():
    with pytest.raises(ValueError, match="spacing"):
        synthetic_valley(spacing=0.0)
    with pytest.raises(ValueError, match="spacing"):
        synthetic_valley(spacing=600.0)


# ---------------------------------------------------------------------------
# summary helpers
# ---------------------------------------------------------------------------


def test_runout_of_a_moved_block():
    # A 1 m block moves 3 m along a plane of gradient 0.5 and 4 m across:
    # L = hypot(3, 4) = 5, drop = (z0 + 0.5) - (z0 - 1.5) = 2.0, H/L = 0.4.
    from landlab import RasterModelGrid

    grid = RasterModelGrid((7, 7))
    grid.add_field("topographic__elevation", 10.0 - 0.5 * grid.x_of_node, at="node")
    before = np.zeros(grid.number_of_nodes)
    after = np.zeros(grid.number_of_nodes)
    before[grid.grid_coords_to_node_id(1, 1)] = 1.0
    after[grid.grid_coords_to_node_id(5, 4)] = 1.0
    result = cli.runout(grid, before, after)
    assert result["runout_m"] == pytest.approx(5.0)
    assert result["drop_m"] == pytest.approx(2.0)
    assert result["h_over_l"] == pytest.approx(0.4)


def test_runout_ignores_the_last_percent():
    from landlab import RasterModelGrid

    grid = RasterModelGrid((3, 40))
    grid.add_zeros("topographic__elevation", at="node")
    before = np.zeros(grid.number_of_nodes)
    after = np.zeros(grid.number_of_nodes)
    before[grid.grid_coords_to_node_id(1, 1)] = 1.0
    after[grid.grid_coords_to_node_id(1, 10)] = 99.5
    after[grid.grid_coords_to_node_id(1, 38)] = 0.5  # a 0.5 % stray film
    assert cli.runout(grid, before, after)["runout_m"] == pytest.approx(9.0)


def test_progress_bar_draws_to_its_stream():
    import io

    stream = io.StringIO()
    bar = cli.ProgressBar(20.0, stream=stream, width=4)
    bar.update(10.0)
    bar.update(20.0, "done")
    bar.close()
    assert stream.getvalue() == (
        "\r[##..]   10.0 /   20.0 s\r[####]   20.0 /   20.0 s  done\n"
    )


# ---------------------------------------------------------------------------
# the demo command, on a coarse grid
# ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def coarse_demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    import contextlib
    import io

    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        status = cli.main(
            ["demo", "--output-dir", str(out), "--spacing", "50", "--max-time", "20"]
        )
    return status, out, stdout.getvalue(), stderr.getvalue()


def test_demo_writes_its_files(coarse_demo):
    status, out, _, _ = coarse_demo
    assert status == 0
    assert (out / "deposit_thickness.png").stat().st_size > 0
    assert (out / "final_fields.nc").stat().st_size > 0


def test_demo_netcdf_has_the_final_fields(coarse_demo):
    _, out, _, _ = coarse_demo
    with xr.open_dataset(out / "final_fields.nc") as ds:
        for name in (
            "mass_flow__thickness",
            "mass_flow__max_thickness",
            "mass_flow__max_speed",
            "topographic__elevation",
        ):
            assert f"at_node:{name}" in ds.variables
        thickness = ds["at_node:mass_flow__thickness"].values
    assert thickness.size == 30 * 50
    assert np.nanmax(thickness) > 0.0


def test_demo_prints_the_summary(coarse_demo):
    _, _, stdout, stderr = coarse_demo
    for label in SUMMARY_LABELS:
        assert label in stdout
    assert "[" in stderr and "]" in stderr  # the progress bar


def test_demo_volume_balance(coarse_demo):
    _, _, stdout, _ = coarse_demo
    line = next(s for s in stdout.splitlines() if s.startswith("volume balance"))
    error = float(line.rsplit("relative error", 1)[1].strip(" )"))
    assert abs(error) < 1e-10


def test_summarize_returns_the_numbers(tmp_path):
    grid = synthetic_valley(spacing=50.0)
    h0 = grid.at_node["mass_flow__thickness"].copy()
    flow = cli.CoulombMixtureFlow(grid, bed_friction_angle=20.0)
    v0 = flow.volume
    rest = cli.run_to_rest(flow, 5.0)
    summary = cli.summarize(flow, grid, v0, h0, rest, 1.0, 5.0)
    assert summary["released_volume_m3"] == pytest.approx(v0)
    assert summary["time_to_rest_s"] is None  # 5 s is far too short
    assert summary["simulated_time_s"] == pytest.approx(5.0)
    assert summary["max_speed_m_s"] > 0.0
    assert summary["runout_m"] > 0.0
    assert abs(summary["volume_balance"]) < 1e-10
    assert "not at rest after 5 s" in cli.format_summary(summary)


def test_no_plot_skips_the_png(tmp_path):
    status = cli.main(
        [
            "demo",
            "--output-dir",
            str(tmp_path),
            "--spacing",
            "100",
            "--max-time",
            "2",
            "--no-plot",
            "--no-progress",
        ]
    )
    assert status == 0
    assert not (tmp_path / "deposit_thickness.png").exists()
    assert (tmp_path / "final_fields.nc").exists()


def test_missing_data_folder_is_a_clean_error(tmp_path, capsys):
    status = cli.main(["msh2021", "--data-dir", str(tmp_path / "absent")])
    assert status == 1
    assert "no scene data folder" in capsys.readouterr().err


# ---------------------------------------------------------------------------
# the Mount St. Helens 2021 scene
# ---------------------------------------------------------------------------


def test_find_data_dir_error_names_the_variable(tmp_path):
    with pytest.raises(FileNotFoundError, match="LANDLAB_COULOMB_DATA"):
        find_data_dir(tmp_path / "absent")


def test_find_data_dir_reads_the_environment(tmp_path, monkeypatch):
    monkeypatch.setenv("LANDLAB_COULOMB_DATA", str(tmp_path))
    assert find_data_dir() == tmp_path.resolve()


def test_msh2021_source():
    grid = msh2021_or_skip()
    folder = find_data_dir() / "msh2021"
    assert grid.shape == (122, 80)
    h = grid.at_node["mass_flow__thickness"]
    assert int((h > 0).sum()) == 30

    # Total source volume from the file itself: sum of -depth x 100 m2.
    from landlab.io import esri_ascii

    with open(folder / "landslide_depth.asc") as stream:
        depth = esri_ascii.load(stream, at="node", name="depth").at_node["depth"]
    source = depth != -9999.0
    expected = float(-depth[source].sum() * 100.0)
    assert expected == pytest.approx(22_500.0, rel=0.01)
    assert float(h.sum() * grid.dx * grid.dy) == pytest.approx(expected, rel=1e-12)
    np.testing.assert_array_equal(h > 0, source)


def test_msh2021_bed_is_lowered_under_the_source():
    grid = msh2021_or_skip()
    from landlab.io import esri_ascii

    with open(find_data_dir() / "msh2021" / "pre_runout_DEM.asc") as stream:
        dem = esri_ascii.load(stream, at="node", name="z").at_node["z"]
    z = grid.at_node["topographic__elevation"]
    h = grid.at_node["mass_flow__thickness"]
    valid = dem != -9999.0
    # bed + thickness is the pre-event surface everywhere the DEM has data
    np.testing.assert_allclose((z + h)[valid], dem[valid], rtol=0, atol=1e-9)
    assert np.all(z[h > 0] < dem[h > 0])


def test_msh2021_closed_last_column():
    grid = msh2021_or_skip()
    status = grid.status_at_node.reshape(grid.shape)
    assert np.all(status[:, -1] == NodeStatus.CLOSED)
    assert not np.any(status[1:-1, 1:-1] == NodeStatus.CLOSED)
    z = grid.at_node["topographic__elevation"]
    assert np.all(np.isfinite(z)) and z.min() > 0.0  # no -9999 left


def test_msh2021_observed_change():
    grid = msh2021_or_skip()
    observed = grid.at_node["observed__elevation_change"]
    assert int((observed != 0).sum()) == 224
    assert int(grid.at_node["landslide__source"].sum()) == 30


def test_msh2021_command_compares_with_observed(tmp_path, capsys):
    try:
        find_data_dir()
        msh2021()
    except FileNotFoundError as error:
        pytest.skip(f"msh2021 data folder not available: {error}")
    status = cli.main(
        [
            "msh2021",
            "--output-dir",
            str(tmp_path),
            "--max-time",
            "10",
            "--no-plot",
            "--no-progress",
        ]
    )
    assert status == 0
    stdout = capsys.readouterr().out
    for label in (*SUMMARY_LABELS, "threat", "CoulombMixtureFlow", "MassWastingRunout"):
        assert label in stdout
    # One rule for both models, the package's scorer: core nodes, 0.1 m in
    # every map, so each row's hits and misses add up to the DoD's 213 cells
    # over 0.1 m (docs/coupling.md), not to its 224 non-zero ones.
    rows = {
        line.split()[0]: [int(value) for value in line.split()[1:4]]
        for line in stdout.splitlines()
        if line.strip().startswith(("CoulombMixtureFlow", "MassWastingRunout"))
    }
    assert set(rows) == {"CoulombMixtureFlow", "MassWastingRunout"}
    for hits, _, misses in rows.values():
        assert hits + misses == 213
    with xr.open_dataset(tmp_path / "final_fields.nc") as ds:
        assert "at_node:observed__elevation_change" in ds.variables
