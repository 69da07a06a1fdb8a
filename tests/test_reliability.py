"""The reliability issue: memory read before it is set, rest, the state kept
between calls, and the checks of every call. Each test failed before its fix
(the figure before is in its docstring)."""

import math

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb.raster.wet_region import all_columns


def _slope_grid(shape=(20, 20), angle=30.0, looped=False, spacing=1.0):
    grid = RasterModelGrid(shape, xy_spacing=spacing)
    if looped:
        grid.set_looped_boundaries(True, False)
    grid.add_field(
        "topographic__elevation",
        math.tan(math.radians(angle)) * grid.x_of_node,
        at="node",
    )
    return grid


def test_looped_grid_reads_the_bed_before_the_pore_pressure():
    """Item 1: on a grid looped top-bottom, a 30 degree slope and kappa = 0.5,
    lambda starts at kappa (before: 0.667, the bed read as flat from memory
    that was never set)."""
    grid = _slope_grid(looped=True)
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[grid.core_nodes] = 1.0
    CoulombMixtureFlow(grid, pore_pressure_ratio=0.5)
    core = grid.core_nodes
    cos2 = math.cos(math.radians(30.0)) ** 2
    sigma0 = 2000.0 * 9.80665 * cos2 * h[core]
    ratio = grid.at_node["mass_flow__basal_pore_pressure"][core] / sigma0
    # Interior columns (the two next to the closed ends see one-sided slopes).
    interior = (grid.x_of_node[core] > 1.5) & (grid.x_of_node[core] < 16.5)
    assert np.allclose(ratio[interior], 0.5, rtol=1e-12)
    assert np.all(np.isfinite(grid.at_node["mass_flow__basal_pore_pressure"]))


@pytest.mark.parametrize(
    "earth_pressure",
    ["coulomb", "hydrostatic"],
)
def test_slab_at_its_arrest_angle_is_at_rest(earth_pressure):
    """Item 2: a slab released on a plane at exactly its arrest angle (tan(theta)
    = (1 - kappa) tan(phi_bed)) is at rest after its first step, with both
    closures, and stays bit for bit where it is; before, round-off left it
    creeping. phi_int = 40 and phi_bed = 35 give k_act = 1.20 > 1: the open
    faces carry the explicit extra pressure as the interior faces do (before,
    with the Coulomb closure, the downhill end was pushed out at 2 m/s after
    10 s)."""
    kappa, phi = 0.3, 35.0
    theta = math.degrees(math.atan((1.0 - kappa) * math.tan(math.radians(phi))))
    # Looped across, open ends: the open faces of a slab at rest are walls
    # with the slab's own pressure, so it is an infinite slab.
    grid = _slope_grid((8, 12), theta, looped=True)
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[grid.core_nodes] = 1.0
    before = h.copy()
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=phi, internal_friction_angle=40.0,
        pore_pressure_ratio=kappa, pore_pressure_transport="ratio",
        earth_pressure=earth_pressure,
    )  # fmt: skip
    elapsed = flow.run_until_rest(10.0)
    assert flow.is_at_rest and elapsed < 1.0
    core = grid.core_nodes
    assert np.array_equal(h[core], before[core])


def test_second_release_takes_kappa():
    """Item 3: a release on a grid whose first flow was deposited gets kappa,
    as the first one did (before: lambda = 0, the zeroed pore-pressure field
    overriding kappa), in the same component and in a new one."""
    grid = RasterModelGrid((10, 10), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    core = grid.core_nodes
    h[core[:20]] = 0.5
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=40.0, pore_pressure_ratio=0.5,
        pore_pressure_transport="ratio",
    )  # fmt: skip
    flow.run_until_rest(5.0)
    flow.deposit()
    p = grid.at_node["mass_flow__basal_pore_pressure"]
    for component in ("same", "new"):
        h[core[40:60]] = 0.25
        if component == "new":
            flow = CoulombMixtureFlow(
                grid, bed_friction_angle=40.0, pore_pressure_ratio=0.5,
                pore_pressure_transport="ratio",
            )  # fmt: skip
        flow.run_one_step(0.01)
        wet = core[h[core] > 0.0]
        sigma0 = 2000.0 * 9.80665 * h[wet]
        assert np.allclose(p[wet] / sigma0, 0.5, rtol=1e-9), component
        flow.deposit()


def test_local_pore_pressure_edit_stays_local():
    """Item 6: a 0.1 % edit of p_bed at one node changes the drainage state
    there only (before: every cell's drainage age was reset)."""
    grid = RasterModelGrid((8, 10), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[grid.core_nodes] = 0.2
    kwargs = dict(
        bed_friction_angle=40.0, pore_pressure_ratio=0.6, hydraulic_diffusivity=1e-3
    )
    flow = CoulombMixtureFlow(grid, **kwargs)
    flow.run_one_step(2.0)
    twin = RasterModelGrid((8, 10), xy_spacing=1.0)
    twin.status_at_node[:] = grid.status_at_node
    for name in grid.at_node:
        twin.add_field(name, grid.at_node[name].copy(), at="node")
    edited = grid.core_nodes[7]
    grid.at_node["mass_flow__basal_pore_pressure"][edited] *= 1.001
    flow.run_one_step(2.0)
    reference = CoulombMixtureFlow(twin, **kwargs)
    reference.run_one_step(2.0)
    p, q = (g.at_node["mass_flow__basal_pore_pressure"] for g in (grid, twin))
    others = np.setdiff1d(grid.core_nodes, [edited])
    assert np.allclose(p[others], q[others], rtol=1e-12)
    assert p[edited] != pytest.approx(q[edited], rel=1e-6)


@pytest.mark.parametrize("earth_pressure", ["coulomb", "hydrostatic"])
def test_restart_from_fields_continues_to_round_off(earth_pressure):
    """Item 6: a component rebuilt from all saved fields, every term on (pore
    pressure that drains, drag and lateral viscosity, curvature), continues
    as the same component does with the same call boundaries. Before: H
    differed by 4.7 cm and p_bed was 1.03 kPa where the uninterrupted run had
    about 4 Pa; after keeping the drainage age in a field, still 8e-7 m. Now
    each call takes its pore-pressure state back from the fields it wrote, so
    the two runs are the same to the last bit (measured: 0 difference)."""

    def scene():
        grid = RasterModelGrid((10, 30), xy_spacing=1.0)
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
        grid.add_field("topographic__elevation", -0.5 * grid.x_of_node, at="node")
        h = grid.add_zeros("mass_flow__thickness", at="node")
        h[(grid.x_of_node < 8) & (grid.x_of_node > 0)] = 1.0
        h[~np.isin(np.arange(grid.number_of_nodes), grid.core_nodes)] = 0.0
        return grid

    kwargs = dict(
        bed_friction_angle=35.0,
        pore_pressure_ratio=0.7,
        hydraulic_diffusivity=1e-3,
        fluid_viscosity=0.05,
        earth_pressure=earth_pressure,
    )
    grid = scene()
    flow = CoulombMixtureFlow(grid, **kwargs)
    flow.run_one_step(1.0)
    saved = {name: grid.at_node[name].copy() for name in grid.at_node}
    saved_time = flow.time
    flow.run_one_step(1.0)
    restarted = RasterModelGrid((10, 30), xy_spacing=1.0)
    restarted.status_at_node[:] = grid.status_at_node
    for name, values in saved.items():
        restarted.add_field(name, values, at="node")
    again = CoulombMixtureFlow(restarted, **kwargs)
    again.time = saved_time
    again.run_one_step(1.0)
    assert again.time == flow.time
    for name in grid.at_node:
        a, b = grid.at_node[name], restarted.at_node[name]
        assert np.abs(a - b).max() <= 1e-13 * max(np.abs(a).max(), 1.0), name


def _deposit_at_rest():
    grid = RasterModelGrid((8, 8), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[grid.core_nodes] = 0.3
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=30.0, pore_pressure_ratio=0.5,
        hydraulic_diffusivity=1e-4,
    )  # fmt: skip
    flow.run_until_rest(10.0)
    assert flow.is_at_rest
    return grid, flow


def test_rest_costs_nothing():
    """Items 11/12: on a deposit at rest, run_one_step(3600) and even
    run_one_step(1e308) take no sub-step (before: 88,567 sub-steps in 148 s,
    and no return); 3600 s in one call drains as 36 calls of 100 s do, to
    round-off, and 1e308 s drains the deposit completely."""
    grid, flow = _deposit_at_rest()
    twin, split = _deposit_at_rest()
    steps = flow.substep_count
    flow.run_one_step(3600.0)
    for _ in range(36):
        split.run_one_step(100.0)
    assert flow.substep_count == split.substep_count == steps and flow.is_at_rest
    assert flow.run_until_rest(100.0) == 0.0
    p = grid.at_node["mass_flow__basal_pore_pressure"]
    q = twin.at_node["mass_flow__basal_pore_pressure"]
    core = grid.core_nodes
    assert np.all(p[core] > 0.0)
    assert np.allclose(p[core], q[core], rtol=1e-12)
    flow.run_one_step(1e308)
    assert flow.substep_count == steps
    assert np.all(p[core] < 1e-6 * 2000.0 * 9.80665 * 0.3)


@pytest.mark.parametrize(
    "name, value, match",
    [
        ("mass_flow__thickness", np.nan, "mass_flow__thickness"),
        ("mass_flow__thickness", -1.0, "mass_flow__thickness"),
        ("topographic__elevation", np.nan, "topographic__elevation"),
        ("mass_flow__x_velocity", np.nan, "mass_flow__x_velocity"),
        ("mass_flow__x_velocity", 1e6, "mass_flow__x_velocity"),
        ("mass_flow__basal_pore_pressure", -1e4, "mass_flow__basal_pore_pressure"),
        ("mass_flow__basal_pore_pressure", 1e9, "mass_flow__basal_pore_pressure"),
    ],
)
def test_fields_are_checked_at_every_call(name, value, match):
    """Item 4: bad values written between calls raise a ValueError naming the
    field, and leave every field as it was (before: NaN spread to about 40
    cells; 1e6 m/s made run_one_step(1) not return)."""
    grid = RasterModelGrid((8, 8), xy_spacing=1.0)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[grid.core_nodes[:10]] = 1.0
    flow = CoulombMixtureFlow(grid)
    flow.run_one_step(0.1)
    grid.at_node[name][grid.core_nodes[3]] = value
    before = {k: v.copy() for k, v in grid.at_node.items()}
    with pytest.raises(ValueError, match=match):
        flow.run_one_step(0.1)
    for k, v in grid.at_node.items():
        assert np.array_equal(v, before[k], equal_nan=True), k


def test_replaced_fields_are_read_or_refused():
    """Item 4/10: a thickness field replaced by an int64 array raises (before:
    all 188 m3 were lost); a replaced topography is used (before: the old bed);
    a read-only thickness raises a ValueError naming it (before: a numba
    TypingError)."""
    grid = RasterModelGrid((8, 8), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[grid.core_nodes[:10]] = 1.0
    flow = CoulombMixtureFlow(grid, bed_friction_angle=10.0)
    grid.add_field(
        "mass_flow__thickness", np.ones(grid.number_of_nodes, dtype=np.int64),
        at="node", clobber=True,
    )  # fmt: skip
    with pytest.raises(ValueError, match="mass_flow__thickness.*float64"):
        flow.run_one_step(0.1)
    grid.add_field("mass_flow__thickness", h, at="node", clobber=True)
    steep = 0.5 * grid.x_of_node
    grid.add_field("topographic__elevation", steep, at="node", clobber=True)
    flow.run_one_step(0.5)
    assert grid.at_node["mass_flow__x_velocity"].min() < -0.1  # it slides down
    h.flags.writeable = False
    with pytest.raises(ValueError, match="mass_flow__thickness.*writeable"):
        flow.run_one_step(0.1)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"order": True}, "order"),
        ({"curvature": "no"}, "curvature"),
        ({"lateral_viscous_stress": "False"}, "lateral_viscous_stress"),
        ({"cfl": "0.4"}, "cfl"),
        ({"cfl": 1e-12}, "cfl"),
        ({"internal_friction_angle": 89.99999}, "internal_friction_angle"),
        ({"bed_friction_angle": 75.0}, "bed_friction_angle"),
        ({"fluid_viscosity": 1e12}, "fluid_viscosity"),
        ({"g": 1e200}, "g"),
    ],
)
def test_parameters_outside_what_the_solver_handles_are_refused(kwargs, match):
    """Item 9: before, each of these was accepted; several made a 0.2 s step
    take over 60 s (phi_int 89.99999, mu 1e12, cfl 1e-12) or gave NaN (g
    1e200). The documented ranges are now what the solver handles."""
    grid = RasterModelGrid((6, 6))
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("mass_flow__thickness", at="node")
    names = set(grid.at_node)
    with pytest.raises(ValueError, match=match):
        CoulombMixtureFlow(grid, **kwargs)
    assert set(grid.at_node) == names


def test_restart_with_only_some_outputs_names_nothing_missing():
    """Item 10: a grid that has mass_flow__max_thickness but not
    mass_flow__max_speed builds a component (before: a bare FieldError)."""
    grid = RasterModelGrid((6, 6))
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("mass_flow__thickness", at="node")
    grid.add_ones("mass_flow__max_thickness", at="node")
    CoulombMixtureFlow(grid)
    assert "mass_flow__max_speed" in grid.at_node
    assert np.all(grid.at_node["mass_flow__max_thickness"] == 1.0)


def test_reset_maxima_starts_a_new_event():
    """Item 11: a new component keeps the maxima in the fields (a run can be
    resumed); reset_maxima() starts a new event from the current state."""
    grid = RasterModelGrid((8, 8))
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[grid.core_nodes[:5]] = 2.0
    flow = CoulombMixtureFlow(grid, bed_friction_angle=10.0)
    flow.run_one_step(1.0)
    assert np.all(grid.at_node["mass_flow__max_thickness"] >= h)
    assert grid.at_node["mass_flow__max_thickness"].max() > 1.0
    flow.deposit()
    flow.reset_maxima()
    assert grid.at_node["mass_flow__max_thickness"].max() == 0.0
    assert grid.at_node["mass_flow__max_speed"].max() == 0.0


def test_outflow_does_not_depend_on_the_thread_count():
    """Item 12: outflow_volume is bit for bit the same with 1 and 2 threads
    (before: it differed in the last bit, a thread-ordered reduction)."""
    import numba

    results = []
    for threads in (1, 2):
        numba.set_num_threads(threads)
        grid = RasterModelGrid((30, 30), xy_spacing=1.0)
        grid.add_field("topographic__elevation", -0.3 * grid.x_of_node, at="node")
        h = grid.add_zeros("mass_flow__thickness", at="node")
        h[grid.core_nodes] = 1.0
        flow = CoulombMixtureFlow(grid, bed_friction_angle=5.0)
        flow.run_one_step(2.0)
        results.append(flow.outflow_volume)
    numba.set_num_threads(1)
    assert results[0] > 0.0 and results[0] == results[1]


def test_max_speed_on_a_cliff_stays_under_the_speed_bound():
    """Item 7: a 30 m cliff on 0.25 m cells, 10 m of material on its top.
    mass_flow__max_speed uses the limited bed slope: before, the centred
    difference across the cliff read 78.5 m/s where free fall from the top of
    the mass gives 28 m/s. Checked against the bound sqrt(2 g d_eta) +
    2 sqrt(g H_max), d_eta from the highest initial free surface."""
    grid = RasterModelGrid((5, 60), xy_spacing=0.25)
    grid.set_closed_boundaries_at_grid_edges(False, True, False, True)
    z = grid.add_field(
        "topographic__elevation", np.where(grid.x_of_node < 5.0, 30.0, 0.0),
        at="node",
    )  # fmt: skip
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[grid.core_nodes[grid.x_of_node[grid.core_nodes] < 4.0]] = 10.0
    top = (z + h).max()
    h_max = h.max()
    flow = CoulombMixtureFlow(grid, bed_friction_angle=30.0)
    flow.run_one_step(1.0)
    g = 9.80665
    bound = np.sqrt(2.0 * g * np.maximum(top - z, 0.0)) + 2.0 * np.sqrt(g * h_max)
    speed = grid.at_node["mass_flow__max_speed"]
    core = grid.core_nodes
    assert speed[core].max() > 5.0  # it moved
    assert np.all(speed[core] <= bound[core])


def test_recorded_speed_is_the_along_bed_speed_on_a_plane():
    """Item 7: on a plane (any azimuth) the limited slope is the plane's, so
    the recorded speed is |V| = sqrt(|u|^2 + (u . grad b)^2) exactly."""
    from landlab_coulomb.physics.kinematics import record_maxima
    from landlab_coulomb.raster.neighbours import CORE
    from landlab_coulomb.state import FlowState, RunningMaxima

    shape = (5, 6)
    rows, cols = np.mgrid[0:5, 0:6].astype(float)
    gx, gy = 0.4, -0.3
    bed = gx * 2.0 * cols + gy * 2.0 * rows
    kinds = np.full(shape, CORE, dtype=np.int8)
    u = np.full(shape, 1.5)
    v = np.full(shape, -2.0)
    maxima = RunningMaxima(np.zeros(shape), np.zeros(shape))
    state = FlowState(np.ones(shape), u, v, np.zeros((0, *shape)))
    record_maxima(
        state, bed, kinds, 2.0, 2.0, (0, 5, 0, 6), all_columns((5, 6)), maxima
    )
    expected = math.sqrt(1.5**2 + 2.0**2 + (1.5 * gx - 2.0 * gy) ** 2)
    assert np.allclose(maxima.speed, expected, rtol=1e-14, atol=0)
    assert np.array_equal(maxima.thickness, np.ones(shape))


def _pile_kwargs(earth_pressure, order):
    return dict(
        bed_friction_angle=35.0, internal_friction_angle=40.0,
        earth_pressure=earth_pressure, order=order,
    )  # fmt: skip


@pytest.mark.parametrize("order", [1, 2])
@pytest.mark.parametrize("earth_pressure", ["coulomb", "hydrostatic"])
def test_plateau_with_a_thin_rim_stays_bit_for_bit_static(earth_pressure, order):
    """Item 5, minimal case: a 0.3 m plateau with a 1 cm rim cell, surface slope
    0.29 against tan 35 = 0.70. Before: at order 2 six cells changed and the
    rim grew from 1.0 to 2.4 cm (the rim's capacity could not absorb the
    Riemann-pressure excess, so the face carried HLL mass diffusion)."""
    grid = RasterModelGrid((7, 12), xy_spacing=1.0)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    x = grid.x_of_node
    h[(x >= 2) & (x <= 6)] = 0.3
    h[x == 7] = 0.01
    h[grid.boundary_nodes] = 0.0
    before = h.copy()
    flow = CoulombMixtureFlow(grid, **_pile_kwargs(earth_pressure, order))
    flow.run_one_step(2.0)
    assert np.array_equal(h, before)
    assert flow.is_at_rest
    assert not np.any(grid.at_node["mass_flow__x_velocity"])


@pytest.mark.parametrize("order", [1, 2])
@pytest.mark.parametrize("earth_pressure", ["coulomb", "hydrostatic"])
def test_cone_below_repose_on_a_tilted_plane_stays_static(earth_pressure, order):
    """Item 5, second case: a cone H = 4 - 0.35 r (0.5 m cells) on a 5 degree
    plane, phi_bed = 35. Before (hydrostatic, order 2): 16 margin cells changed
    by up to 2.7 mm in the first 0.1 s while every speed stayed 0 (order 1:
    mass reached 4 dry cells)."""
    grid = RasterModelGrid((51, 51), xy_spacing=0.5)
    z = grid.add_field(
        "topographic__elevation", math.tan(math.radians(5.0)) * grid.x_of_node,
        at="node",
    )  # fmt: skip
    r = np.hypot(grid.x_of_node - 12.5, grid.y_of_node - 12.5)
    h = grid.add_field("mass_flow__thickness", np.maximum(4.0 - 0.35 * r, 0.0))
    h[grid.boundary_nodes] = 0.0
    before = h.copy()
    flow = CoulombMixtureFlow(grid, **_pile_kwargs(earth_pressure, order))
    flow.run_one_step(1.0)
    assert np.array_equal(h, before), np.abs(h - before).max()
    assert flow.is_at_rest
    assert np.array_equal(z, grid.at_node["topographic__elevation"])


def test_closed_node_copied_by_a_looped_boundary_is_refused():
    """Found by the property tests: on a looped grid, a closed node on a row
    that the looped ghost row copies lost 0.57 % of the volume in 1 s at order
    1. Such a grid is now refused, fields untouched."""
    grid = RasterModelGrid((8, 8))
    grid.set_looped_boundaries(True, False)  # top and bottom
    grid.status_at_node[grid.grid_coords_to_node_id(1, 3)] = grid.BC_NODE_IS_CLOSED
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[grid.core_nodes] = 1.0
    before = h.copy()
    with pytest.raises(ValueError, match="looped boundary copies"):
        CoulombMixtureFlow(grid)
    assert np.array_equal(h, before)
    assert "mass_flow__x_velocity" not in grid.at_node


def test_a_liquefied_cell_that_thins_gets_its_pore_pressure_rewritten():
    """A 1 m reservoir at lambda = 0.6 (p_bed transported, no drainage) breaks
    onto a 0.1 m layer: cells at the dam thin while their p_bed is clipped to
    sigma_0 (lambda = 1). The field of such a cell must be rewritten at the end
    of a call. Before: the write kept the old p_bed (11.8 kPa over a 0.51 m
    cell, sigma_0 = 10.1 kPa), because the check that the field already stands
    for the state clips the ratio at 1, and the next call refused the field
    (ValueError: above sigma_0) on its own output."""
    grid = RasterModelGrid((3, 322), xy_spacing=1.0 / 32)
    grid.set_looped_boundaries(True, False)
    grid.status_at_node[grid.nodes_at_left_edge] = grid.BC_NODE_IS_CLOSED
    grid.status_at_node[grid.nodes_at_right_edge] = grid.BC_NODE_IS_FIXED_VALUE
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    core = grid.core_nodes
    h[core] = np.where(grid.x_of_node[core] < 2.0, 1.0, 0.1)
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=30.0, pore_pressure_ratio=0.6, fluid_viscosity=0.0
    )
    for _ in range(4):
        flow.run_one_step(0.05)
        p = grid.at_node["mass_flow__basal_pore_pressure"][core]
        sigma0 = 2000.0 * 9.80665 * h[core]
        assert np.all(p <= sigma0 * (1.0 + 1e-12))
    assert flow.pore_pressure_clip_count > 0


@pytest.mark.parametrize("transport", ["pressure", "ratio"])
@pytest.mark.parametrize("earth_pressure", ["coulomb", "hydrostatic"])
def test_pile_at_rest_keeps_its_pore_pressure_bit_for_bit(earth_pressure, transport):
    """A cone below repose (surface slope 0.2 against (1 - kappa) tan 35 =
    0.42) on flat ground, kappa = 0.4: after one CFL step and after 5 s more,
    p_bed is bit for bit what the component wrote at construction (before, it
    moved in the last bit at every call: lambda sigma_0 is not the identity
    after p_bed / sigma_0; docs/decisions/restart.md). With drainage it only
    falls."""
    for diffusivity in (0.0, 1e-4):
        grid = RasterModelGrid((12, 12), xy_spacing=1.0)
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
        grid.add_zeros("topographic__elevation", at="node")
        r = np.hypot(grid.x_of_node - 5.5, grid.y_of_node - 5.5)
        h = grid.add_field("mass_flow__thickness", np.maximum(1.0 - 0.2 * r, 0.0))
        h[grid.boundary_nodes] = 0.0
        flow = CoulombMixtureFlow(
            grid, bed_friction_angle=35.0, pore_pressure_ratio=0.4,
            pore_pressure_transport=transport, earth_pressure=earth_pressure,
            hydraulic_diffusivity=diffusivity,
        )  # fmt: skip
        p = grid.at_node["mass_flow__basal_pore_pressure"]
        start = p.copy()
        assert start.max() > 0.0
        flow.run_one_step(flow.calc_time_step())
        flow.run_one_step(5.0)
        assert flow.is_at_rest
        if diffusivity == 0.0:
            np.testing.assert_array_equal(p, start)
        else:
            assert np.all(p <= start) and np.any(p < start)


def test_film_just_above_dry_thickness_carries_its_mass():
    """A film cell 1.2 um thick (``dry_thickness`` 1 um) sliding down a 20
    degree plane between a held 30 um film upslope and a 9 nm one downslope:
    its reconstructed face depth (0.6 um) is below ``dry_thickness``. That
    face's velocity was set to 0, so no mass left the cell while its velocity
    grew. On msh2021 (kappa 0.65, D = 0) such a cell, its neighbours all at
    rest or dry, reached 478 m/s, over four times the speed bound. Now a face
    moves whatever it holds: measured, 24 % of the film's volume is downslope
    after 2 s (before: 0.008 %;
    ``docs/decisions/face-velocity-of-thin-cells.md``)."""
    grid = RasterModelGrid((5, 12), xy_spacing=10.0)
    grid.add_field(
        "topographic__elevation",
        math.tan(math.radians(20.0)) * grid.x_of_node,
        at="node",
    )
    h = grid.add_zeros("mass_flow__thickness", at="node")
    film, upslope, downslope = 2 * 12 + 6, 2 * 12 + 7, 2 * 12 + 5
    h[[film, upslope, downslope]] = 1.2e-6, 3.0e-5, 9.0e-9
    friction = np.full(grid.number_of_nodes, 5.0)
    friction[upslope] = 40.0
    flow = CoulombMixtureFlow(grid, bed_friction_angle=friction)
    below = grid.x_of_node < grid.x_of_node[film]
    before = h[below].sum()
    flow.run_one_step(2.0)
    moved = (h[below].sum() - before) / 1.2e-6
    assert moved > 0.1


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_nearly_drained_films_raise_no_overflow_warning():
    """Films drained to a tiny fraction made the written-field check multiply
    a huge undrained ratio by sigma_0: a RuntimeWarning for the user, about a
    value that is then rewritten anyway."""
    grid = RasterModelGrid((36, 40), xy_spacing=2.0)
    x, y = grid.x_of_node, grid.y_of_node
    along, across = (x + y) / np.sqrt(2.0), (y - x) / np.sqrt(2.0)
    grid.add_field(
        "topographic__elevation",
        -0.5 * along + 0.4 * np.abs(across) + 0.05 * np.sin(x / 3.0),
        at="node",
    )
    r = np.hypot(x - 14.0, y - 14.0)
    grid.add_field(
        "mass_flow__thickness", np.where(r < 8.0, 2.0 - r / 4.0, 0.0), at="node"
    )
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=15.0, earth_pressure="hydrostatic",
        pore_pressure_ratio=0.4, hydraulic_diffusivity=1e-3,
    )  # fmt: skip
    for _ in range(3):
        flow.run_one_step(1.0)
    assert np.all(np.isfinite(grid.at_node["mass_flow__basal_pore_pressure"]))
