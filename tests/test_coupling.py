"""Coupling a flow into a landscape loop: releases that carry their own pore
pressure, topography that changes between calls, and the soil budget."""

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow

RHO, G = 2000.0, 9.80665


def _grid(shape=(12, 12), slope=0.0):
    grid = RasterModelGrid(shape, xy_spacing=2.0)
    grid.add_field("topographic__elevation", slope * grid.x_of_node, at="node")
    grid.add_zeros("mass_flow__thickness", at="node")
    return grid


def _ratio(grid, nodes, thickness):
    p = grid.at_node["mass_flow__basal_pore_pressure"][nodes]
    return p / (RHO * G * thickness)


def _release(grid, value, centre=(10.0, 10.0), radius=4.5):
    out = np.zeros(grid.number_of_nodes)
    near = np.hypot(grid.x_of_node - centre[0], grid.y_of_node - centre[1]) < radius
    out[near & np.isin(np.arange(grid.number_of_nodes), grid.core_nodes)] = value
    return out


def test_a_release_carries_its_own_pore_pressure():
    """On a new component and after deposit() on a reused one, the released mass
    gets the lambda asked for (before: a second release silently got 0)."""
    grid = _grid()
    flow = CoulombMixtureFlow(grid, pore_pressure_ratio=0.2)
    release = _release(grid, 1.5)
    nodes = np.flatnonzero(release)
    assert flow.add_release(release, pore_pressure_ratio=0.6) == pytest.approx(
        1.5 * 4.0 * nodes.size, rel=1e-14
    )
    assert np.allclose(_ratio(grid, nodes, 1.5), 0.6, rtol=1e-13)
    flow.run_one_step(0.5)
    flow.deposit()
    # Erosion removes the deposit (so that g_0 = g under the next release).
    grid.at_node["topographic__elevation"][:] = 0.0
    flow.add_release(release, pore_pressure_ratio=0.45)
    h = grid.at_node["mass_flow__thickness"][nodes]
    assert np.allclose(_ratio(grid, nodes, h), 0.45, rtol=1e-13)
    # And it survives the next call's re-reading of the fields (a lambda of 0
    # is kept too, not replaced by kappa).
    flow.add_release(release, pore_pressure_ratio=0.0)
    h = grid.at_node["mass_flow__thickness"][nodes]
    assert np.allclose(_ratio(grid, nodes, h), 0.45 * (h - 1.5) / h, rtol=1e-12)


def test_releases_mix_like_pressures():
    """Adding to mass already there: lambda = (H_old l_old + H_add l_add) / H."""
    grid = _grid()
    flow = CoulombMixtureFlow(grid, pore_pressure_ratio=0.3)
    release = _release(grid, 1.0)
    nodes = np.flatnonzero(release)
    flow.add_release(release)
    flow.add_release(3.0 * release, pore_pressure_ratio=0.7)
    expected = (1.0 * 0.3 + 3.0 * 0.7) / 4.0
    assert np.allclose(_ratio(grid, nodes, 4.0), expected, rtol=1e-13)


def test_a_node_array_of_kappa():
    """pore_pressure_ratio may be one value per node."""
    grid = _grid()
    kappa = np.linspace(0.0, 0.9, grid.number_of_nodes)
    release = _release(grid, 1.0)
    grid.at_node["mass_flow__thickness"][:] = release
    CoulombMixtureFlow(grid, pore_pressure_ratio=kappa)
    nodes = np.flatnonzero(release)
    assert np.allclose(_ratio(grid, nodes, 1.0), kappa[nodes], rtol=1e-13)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(thickness=-1.0), "thickness: must be in"),
        (dict(thickness=np.full(144, 1.0)), "0 on boundary nodes"),
        (dict(thickness=1.0, pore_pressure_ratio=1.5), "pore_pressure_ratio"),
        (dict(thickness=np.zeros(5)), "one value per node"),
        (dict(thickness=np.nan), "thickness: must be in"),
    ],
)
def test_bad_releases_are_refused_with_fields_untouched(kwargs, match):
    grid = _grid()
    flow = CoulombMixtureFlow(grid)
    before = {name: grid.at_node[name].copy() for name in grid.at_node}
    with pytest.raises(ValueError, match=match):
        flow.add_release(**kwargs)
    for name, values in before.items():
        assert np.array_equal(grid.at_node[name], values), name


@pytest.mark.parametrize("earth_pressure", ["hydrostatic", "coulomb"])
def test_topography_changed_between_calls_is_read(earth_pressure):
    """Erosion and uplift between calls: the running component steps on the new
    bed, exactly as a fresh component built on the same fields does."""

    def build():
        grid = _grid((14, 14), slope=0.3)
        grid.at_node["mass_flow__thickness"][:] = _release(grid, 1.0, (16.0, 14.0))
        return grid

    kwargs = dict(bed_friction_angle=12.0, earth_pressure=earth_pressure)
    grid = build()
    flow = CoulombMixtureFlow(grid, **kwargs)
    flow.run_one_step(0.5)
    grid.at_node["topographic__elevation"] += 0.02 * np.sin(grid.y_of_node)
    fresh_grid = RasterModelGrid((14, 14), xy_spacing=2.0)
    for name in grid.at_node:
        fresh_grid.add_field(name, grid.at_node[name].copy(), at="node")
    flow.run_one_step(0.5)
    CoulombMixtureFlow(fresh_grid, **kwargs).run_one_step(0.5)
    for name in ("mass_flow__thickness", "mass_flow__x_velocity"):
        difference = np.abs(grid.at_node[name] - fresh_grid.at_node[name]).max()
        assert difference <= 1e-12 * np.abs(grid.at_node[name]).max(), name
