"""Order 1 on grids too coarse for the layer (speed-against-accuracy issue):
it must warn where it cannot drive the flow, not go quietly to rest."""

import math
import warnings

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow


def _slide(spacing, order):
    """A 5 m release on a 30 degree slope (friction 20 degrees) above a plain."""
    grid = RasterModelGrid((int(60 / spacing), int(400 / spacing)), xy_spacing=spacing)
    x = grid.x_of_node
    slope = math.tan(math.radians(30.0)) * np.maximum(x - 150.0, 0.0)
    grid.add_field("topographic__elevation", slope, at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[(x > 300.0) & (x < 350.0) & (np.abs(grid.y_of_node - 30.0) < 15.0)] = 5.0
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=20.0, earth_pressure="hydrostatic", order=order
    )
    return grid, flow


def test_order_one_warns_where_it_cannot_start_a_slide():
    """On 10 m cells the bed drops 5.8 m per cell under a 5 m layer: order 1
    keeps 43 % of the driving force, friction needs 63 %, and the release was
    declared at rest after its first sub-step (0.37 s) without a word. Now it
    warns, once; order 2 on the same grid moves the release 214 m in 30 s."""
    grid, flow = _slide(10.0, 1)
    h = grid.at_node["mass_flow__thickness"]
    start = (h * grid.x_of_node).sum() / h.sum()
    with pytest.warns(UserWarning, match=r"order=1: 100 % .* 100 % cannot start"):
        flow.run_until_rest(30.0)
    assert flow.is_at_rest and flow.time < 1.0
    assert (h * grid.x_of_node).sum() / h.sum() == pytest.approx(start)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        flow.run_one_step(1.0)  # once per component
    grid, flow = _slide(10.0, 2)
    h = grid.at_node["mass_flow__thickness"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        flow.run_until_rest(30.0)
    assert start - (h * grid.x_of_node).sum() / h.sum() > 200.0


def test_order_one_on_a_fine_enough_grid_is_quiet():
    """On 1.25 m cells the drop is 0.72 m per cell, under 0.2 H: no warning."""
    _, flow = _slide(1.25, 1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        flow.run_one_step(0.0)
