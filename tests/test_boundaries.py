"""Open edges: flows leave through them at their own speed, and a lake beside
one stays at rest (the reliability issue's item 0; docs/decisions/open-edges.md).

Before the outflow ghost continued the bed slope, the last core column saw a
flat bed: on the issue's 38.7 degree plane 6.6 % of the release left in 60 s at
order 2 and a 7.35 m pile stood in the first column.
"""

import math

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow


@pytest.mark.parametrize("earth_pressure", ["coulomb", "hydrostatic"])
def test_release_beside_an_open_edge_leaves(earth_pressure):
    """12 x 12 grid of 20 m cells, a 38.7 degree plane falling to the open left
    edge, phi_bed 30, kappa 0.4, 12,000 m3 released beside the edge. Measured
    after: 100.0 % out, first column 1e-6 m (before: 6.6 %, 7.35 m)."""
    grid = RasterModelGrid((12, 12), xy_spacing=20.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, False, True)
    grid.add_field(
        "topographic__elevation",
        np.tan(np.radians(38.7)) * grid.x_of_node,
        at="node",
    )
    h = grid.add_zeros("mass_flow__thickness", at="node")
    core = grid.core_nodes
    x, y = grid.x_of_node[core], grid.y_of_node[core]
    release = core[(x <= 60.0) & (abs(y - 110.0) < 40.0)]
    h[release] = 12000.0 / (release.size * 400.0)
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=30.0, pore_pressure_ratio=0.4,
        earth_pressure=earth_pressure,
    )  # fmt: skip
    flow.run_until_rest(60.0)
    assert flow.outflow_volume >= 0.999 * 12000.0
    assert abs(flow.volume + flow.outflow_volume - 12000.0) <= 1e-9 * 12000.0
    assert h.reshape(grid.shape)[1:-1, 1].max() < 1e-3


def _slab_towards(side, order, earth_pressure, theta=20.0, speed=3.0):
    """A uniform 1 m slab sliding at ``speed`` on a plane that falls towards the
    open edge ``side``, friction angle = slope angle (steady), periodic across;
    returns ``(outflow, crossed, edge_max)`` after 4 s: the outflow volume, the
    time integral of the edge cell's own flux H u_n times the width, and the
    largest thickness in the edge row or column."""
    along_x = side in ("left", "right")
    shape = (6, 40) if along_x else (40, 6)
    grid = RasterModelGrid(shape, xy_spacing=1.0)
    grid.set_looped_boundaries(along_x, not along_x)
    edges = {
        "left": grid.nodes_at_left_edge,
        "right": grid.nodes_at_right_edge,
        "bottom": grid.nodes_at_bottom_edge,
        "top": grid.nodes_at_top_edge,
    }
    opposite = {"left": "right", "right": "left", "bottom": "top", "top": "bottom"}
    grid.status_at_node[edges[side]] = grid.BC_NODE_IS_FIXED_VALUE
    grid.status_at_node[edges[opposite[side]]] = grid.BC_NODE_IS_CLOSED
    downhill = -1.0 if side in ("left", "bottom") else 1.0
    coordinate = grid.x_of_node if along_x else grid.y_of_node
    tan_t, cos_t = math.tan(math.radians(theta)), math.cos(math.radians(theta))
    grid.add_field("topographic__elevation", -downhill * tan_t * coordinate, at="node")
    h = grid.add_field("mass_flow__thickness", np.ones(grid.number_of_nodes), at="node")
    u = grid.add_zeros("mass_flow__x_velocity", at="node")
    v = grid.add_zeros("mass_flow__y_velocity", at="node")
    (u if along_x else v)[:] = downhill * speed * cos_t
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=theta, earth_pressure=earth_pressure, order=order
    )
    index = {"left": (slice(1, -1), 1), "right": (slice(1, -1), -2),
             "bottom": (1, slice(1, -1)), "top": (-2, slice(1, -1))}[side]  # fmt: skip
    width = (shape[0] - 2) if along_x else (shape[1] - 2)

    def edge_flux():
        normal = (u if along_x else v).reshape(shape)[index]
        return float((h.reshape(shape)[index] * normal).mean()) * downhill * width

    crossed, edge_max, dt = 0.0, 0.0, 0.05
    for _ in range(80):
        before = edge_flux()
        flow.run_one_step(dt)
        crossed += 0.5 * dt * (before + edge_flux())
        edge_max = max(edge_max, float(h.reshape(shape)[index].max()))
    return flow.outflow_volume, crossed, edge_max


@pytest.mark.parametrize("side", ["left", "right", "bottom", "top"])
@pytest.mark.parametrize("order", [1, 2])
@pytest.mark.parametrize("earth_pressure", ["coulomb", "hydrostatic"])
def test_slab_leaves_an_open_edge_at_its_own_speed(side, order, earth_pressure):
    """Whatever the side, order and closure, the slab piles up nowhere (edge
    thickness at most 0.1 % above the slab's) and leaves with the flux of its
    own edge cell: to 1 % at order 2; at order 1 the open face is an interior
    face to the outflow ghost, whose HLL flux carries the first-order upwind
    diffusion of the bed step, so it exceeds H u by up to 20 %. Hydrostatic at
    order 2 is exact: the outflow is H V cos(theta) t times the width to 1e-6
    (the slab is exact on planes). Measured: order 2 ratio 1.000; order 1
    1.12-1.16."""
    outflow, crossed, edge_max = _slab_towards(side, order, earth_pressure)
    assert edge_max <= 1.001
    if order == 2:
        assert outflow == pytest.approx(crossed, rel=1e-2)
    else:
        assert crossed <= outflow <= 1.2 * crossed
    if order == 2 and earth_pressure == "hydrostatic":
        exact = 1.0 * 3.0 * math.cos(math.radians(20.0)) * 4.0 * 4.0
        assert outflow == pytest.approx(exact, rel=1e-6)


def test_lake_at_rest_beside_an_open_edge():
    """A frictionless lake (lambda = 1) on a rough bed that deepens towards the
    open right edge, the free surface flat: nothing moves, nothing leaves."""
    rng = np.random.default_rng(3)
    grid = RasterModelGrid((10, 14), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(False, True, True, True)
    bed = -0.2 * grid.x_of_node + 0.3 * rng.random(grid.number_of_nodes)
    grid.add_field("topographic__elevation", bed, at="node")
    h = grid.add_field("mass_flow__thickness", np.maximum(1.0 - bed, 0.0), at="node")
    flow = CoulombMixtureFlow(
        grid, pore_pressure_ratio=1.0, earth_pressure="hydrostatic"
    )
    before = h.copy()
    flow.run_one_step(5.0)
    core = grid.core_nodes
    assert np.abs(grid.at_node["mass_flow__x_velocity"][core]).max() < 1e-12
    assert np.abs(h[core] - before[core]).max() < 1e-12
    assert flow.outflow_volume < 1e-12 * flow.volume
