"""The README's example runs as written and does what it says."""

import re
from pathlib import Path

import numpy as np

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_example(capsys):
    """The release stops on the flat floor and its deposit goes into topography.

    Asserts what the example prints: the volume released (5 m over the cells
    within 40 m of the release centre, 25 m2 each), no outflow, at rest; and
    that ``deposit()`` added exactly that volume to the topography.
    """
    code = re.search(r"```python\n(.*?)```", README.read_text(), re.S).group(1)
    namespace = {}
    exec(compile(code, str(README), "exec"), namespace)
    volume, outflow, at_rest = capsys.readouterr().out.split()
    grid = namespace["grid"]
    released = (
        np.count_nonzero(
            np.hypot(grid.x_of_node - 150.0, grid.y_of_node - 420.0) < 40.0
        )
        * 5.0
        * 25.0
    )
    assert abs(float(volume) - released) < 1e-12 * released
    assert float(outflow) == 0.0
    assert at_rest == "True"
    before = 0.6 * np.maximum(grid.y_of_node - 200.0, 0.0)
    gained = (grid.at_node["topographic__elevation"] - before).sum() * 25.0
    assert abs(gained - released) < 1e-9 * released
    assert not grid.at_node["mass_flow__thickness"].any()


def test_readme_source_area_example():
    """The screening example: what was released is what the flow carries, it
    comes to rest on the grid, and the soil balance holds after deposit()."""
    code = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)[1]
    namespace = {}
    exec(compile(code, str(README), "exec"), namespace)
    grid, flow, released = namespace["grid"], namespace["flow"], namespace["released"]
    assert released > 500.0
    assert flow.time < 600.0  # run_until_rest stopped at rest (deposit() then resets)
    assert flow.outflow_volume == 0.0
    at = grid.at_node
    assert np.allclose(
        at["bedrock__elevation"] + at["soil__depth"], at["topographic__elevation"],
        rtol=0, atol=1e-12,
    )  # fmt: skip
    soil_volume = at["soil__depth"].sum() * 25.0
    assert abs(soil_volume - 2.0 * 25.0 * grid.number_of_nodes) < 1e-9 * soil_volume


def test_readme_landscape_example():
    """The landscape example: six storms in 300 years, and what each event
    released is deposited or left through the outlet."""
    code = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)[2]
    namespace = {}
    exec(compile(code, str(README), "exec"), namespace)
    records = namespace["records"]
    assert records.sizes["event"] == 6
    released = records["released_volume"].values
    assert released.max() > 1000.0
    gap = released - records["deposited_volume"].values
    assert np.all(gap >= -1e-9 * released.max())
    assert np.all(gap <= 1e-3 * released.max())
