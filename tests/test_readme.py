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
