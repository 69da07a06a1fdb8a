"""The Landlab component contract (DESIGN section 7) and input validation (section 4).

Landlab's own component tests (landlab/tests/components/test_components.py) do
not reach components outside the landlab package, so they are re-created here.
"""

import copy

import numpy as np
import pytest
from explicit_switch import ExplicitSwitch
from landlab import FieldError, HexModelGrid, RasterModelGrid, registry

from landlab_coulomb import CoulombMixtureFlow

_REQUIRED_ATTRS = {"doc", "mapping", "dtype", "intent", "optional", "units"}
_VALID_LOCS = {"grid", "node", "link", "patch", "corner", "face", "cell"}
_FLOW_FIELDS = (
    "mass_flow__thickness",
    "mass_flow__x_velocity",
    "mass_flow__y_velocity",
    "mass_flow__basal_pore_pressure",
)


def _grid(shape=(10, 10), thickness=0.0, elevation=0.0):
    grid = RasterModelGrid(shape, xy_spacing=1.0)
    grid.add_field(
        "topographic__elevation", np.full(grid.number_of_nodes, elevation), at="node"
    )
    h = np.zeros(grid.number_of_nodes)
    h[grid.core_nodes] = thickness
    grid.add_field("mass_flow__thickness", h, at="node")
    return grid


def _wet_grid():
    grid = _grid()
    h = grid.at_node["mass_flow__thickness"]
    h[(np.abs(grid.x_of_node - 4.5) < 2) & (np.abs(grid.y_of_node - 4.5) < 2)] = 1.0
    return grid


def _snapshot(grid):
    return {
        at: {name: copy.deepcopy(np.asarray(grid[at][name])) for name in grid[at]}
        for at in ("node", "link", "cell", "grid")
    }


def _assert_unchanged(grid, before):
    after = _snapshot(grid)
    for at, fields in before.items():
        assert set(after[at]) == set(fields), f"fields at {at} changed"
        for name, values in fields.items():
            np.testing.assert_array_equal(after[at][name], values, err_msg=name)


# -- metadata ----------------------------------------------------------------------


def test_info_entries_have_exactly_the_landlab_keys():
    for name, meta in CoulombMixtureFlow._info.items():
        assert set(meta) == _REQUIRED_ATTRS, name
        np.dtype(meta["dtype"])
        assert meta["mapping"] in _VALID_LOCS, name
        assert meta["intent"] in ("in", "out", "inout"), name
        assert isinstance(meta["optional"], bool), name
        assert isinstance(meta["units"], str) and meta["units"], name
        assert isinstance(meta["doc"], str) and meta["doc"], name


def test_name_unit_agnostic_and_citation():
    assert CoulombMixtureFlow._name == "CoulombMixtureFlow"
    assert CoulombMixtureFlow._unit_agnostic is False
    cite = CoulombMixtureFlow._cite_as
    assert "Iverson" in cite and "Denlinger" in cite and "2001" in cite
    assert "10.1029/2000JB900329" in cite
    assert "Coulomb mixture theory" in cite


def test_public_field_names_of_the_design():
    info = CoulombMixtureFlow._info
    for name in (
        "topographic__elevation",
        "mass_flow__thickness",
        "mass_flow__x_velocity",
        "mass_flow__y_velocity",
        "mass_flow__basal_pore_pressure",
        "mass_flow__max_thickness",
        "mass_flow__max_speed",
    ):
        assert name in info
    assert info["topographic__elevation"]["intent"] == "in"
    assert info["mass_flow__thickness"]["intent"] == "inout"
    assert info["mass_flow__max_thickness"]["intent"] == "out"
    assert info["mass_flow__max_speed"]["intent"] == "out"
    for name in ("mass_flow__x_velocity", "mass_flow__y_velocity"):
        assert info[name]["optional"] is True
        assert info[name]["units"] == "m/s"


def test_landlab_field_docs_are_landlabs():
    info = CoulombMixtureFlow._info
    assert info["topographic__elevation"]["doc"] == "Land surface topographic elevation"
    assert info["soil__depth"]["doc"] == "Depth of soil or weathered bedrock"


def test_docs_consistent_with_every_landlab_component():
    """Landlab's test_consistent_doc_names, for the fields we share with it."""
    from landlab.components import COMPONENTS

    docs = {}
    for component in COMPONENTS:
        for name, meta in component._info.items():
            docs.setdefault(name, set()).add(meta["doc"])
    shared = [name for name in CoulombMixtureFlow._info if name in docs]
    assert "topographic__elevation" in shared and "soil__depth" in shared
    for name in shared:
        assert docs[name] == {CoulombMixtureFlow._info[name]["doc"]}, name


# -- instantiation, outputs, missing inputs, citation ------------------------------


def test_instantiate_on_grid_of_zeros_and_step():
    """Landlab's test_component_output_fields: 10 x 10 zeros, defaults."""
    grid = RasterModelGrid((10, 10))
    for name, meta in CoulombMixtureFlow._info.items():
        if meta["intent"].startswith("in") and not meta["optional"]:
            grid.add_zeros(name, at=meta["mapping"], dtype=meta["dtype"])
    flow = CoulombMixtureFlow(grid)
    for name, meta in CoulombMixtureFlow._info.items():
        if meta["intent"].endswith("out") and not meta["optional"]:
            assert name in grid[meta["mapping"]], name
            assert grid[meta["mapping"]][name].dtype == meta["dtype"], name
    for name in _FLOW_FIELDS:
        assert name in grid.at_node
    assert flow.is_at_rest is False
    flow.run_one_step(1.0)
    assert flow.time == 1.0
    assert flow.volume == 0.0 and flow.outflow_volume == 0.0
    assert (grid.at_node["mass_flow__thickness"] == 0.0).all()


def test_outputs_track_maxima():
    grid = _wet_grid()
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=10.0, earth_pressure="hydrostatic"
    )
    assert (grid.at_node["mass_flow__max_thickness"] == 0.0).all()
    assert (grid.at_node["mass_flow__max_speed"] == 0.0).all()
    flow.run_one_step(0.5)
    h = grid.at_node["mass_flow__thickness"]
    core = grid.core_nodes
    assert (grid.at_node["mass_flow__max_thickness"][core] >= h[core]).all()
    speed = np.hypot(
        grid.at_node["mass_flow__x_velocity"], grid.at_node["mass_flow__y_velocity"]
    )
    max_speed = grid.at_node["mass_flow__max_speed"][core]
    assert (max_speed >= speed[core] * (1.0 - 1e-12)).all()
    assert grid.at_node["mass_flow__max_speed"].max() > 0.0


@pytest.mark.parametrize("missing", ["topographic__elevation", "mass_flow__thickness"])
def test_missing_input_field_raises_field_error(missing):
    grid = _grid()
    grid.at_node.pop(missing)
    with pytest.raises(FieldError, match=missing):
        CoulombMixtureFlow(grid, earth_pressure="hydrostatic")


def test_citation_registered():
    CoulombMixtureFlow(_grid(), earth_pressure="hydrostatic")
    assert "CoulombMixtureFlow" in registry.registered
    # Our own entry: Landlab's format_citations() raises once a component
    # with an empty citation (one that the msh2021 command's MassWastingRunout
    # run registers) is in the registry.
    citations = registry.format_citation(CoulombMixtureFlow)
    assert "iverson2001flow" in citations
    assert "Coulomb mixture theory" in citations


# -- input validation --------------------------------------------------------------


BAD_PARAMETERS = [
    ("bed_friction_angle", -1.0),
    ("bed_friction_angle", 90.0),
    ("bed_friction_angle", 120.0),
    ("bed_friction_angle", float("nan")),
    ("internal_friction_angle", -0.5),
    ("internal_friction_angle", 90.0),
    ("mixture_density", 0.0),
    ("mixture_density", -2000.0),
    ("fluid_volume_fraction", -0.1),
    ("fluid_volume_fraction", 1.1),
    ("pore_pressure_ratio", -0.01),
    ("pore_pressure_ratio", 1.5),
    ("earth_pressure", "rankine"),
    ("order", 0),
    ("order", 3),
    ("cfl", 0.0),
    ("cfl", 1.0),
    ("cfl", 1.5),
    ("cfl", -0.2),
    ("fluid_viscosity", -1.0),
    ("hydraulic_diffusivity", -1e-4),
    ("pore_pressure_diffusion", "exact"),
    ("pore_pressure_transport", "teleport"),
    ("g", 0.0),
    ("dry_thickness", -1e-6),
    ("basal_rheology", "manning"),
    ("turbulence_coefficient", 0.0),
    ("turbulence_coefficient", -500.0),
    ("turbulence_coefficient", float("inf")),
    ("turbulence_coefficient", float("nan")),
    ("turbulence_coefficient", "500"),
    ("terrain_metric", "no"),
]


@pytest.mark.parametrize("name, value", BAD_PARAMETERS)
def test_bad_parameter_raises_and_leaves_grid_alone(name, value):
    grid = _wet_grid()
    before = _snapshot(grid)
    kwargs = {"earth_pressure": "hydrostatic", name: value}
    with pytest.raises(ValueError, match=name):
        CoulombMixtureFlow(grid, **kwargs)
    _assert_unchanged(grid, before)


@pytest.mark.parametrize("name", ["bed_friction_angle", "internal_friction_angle"])
@pytest.mark.parametrize("bad", [-1.0, 90.0, np.nan])
def test_bad_friction_angle_array_raises(name, bad):
    grid = _wet_grid()
    angles = np.full(grid.number_of_nodes, 30.0)
    angles[37] = bad
    before = _snapshot(grid)
    with pytest.raises(ValueError, match=name):
        CoulombMixtureFlow(grid, earth_pressure="hydrostatic", **{name: angles})
    _assert_unchanged(grid, before)


@pytest.mark.parametrize("name", ["bed_friction_angle", "internal_friction_angle"])
@pytest.mark.parametrize("size", [99, 101, 0])
def test_friction_angle_array_of_wrong_size_raises(name, size):
    grid = _wet_grid()
    before = _snapshot(grid)
    with pytest.raises(ValueError, match=name):
        CoulombMixtureFlow(
            grid, earth_pressure="hydrostatic", **{name: np.full(size, 30.0)}
        )
    _assert_unchanged(grid, before)


def test_friction_angle_arrays_accepted():
    grid = _wet_grid()
    angles = np.linspace(0.0, 70.0, grid.number_of_nodes)  # the allowed range
    CoulombMixtureFlow(
        grid,
        earth_pressure="hydrostatic",
        bed_friction_angle=angles,
        internal_friction_angle=angles[::-1].copy(),
    )


@pytest.mark.parametrize("bad", [np.nan, -0.1, -np.inf, np.inf])
def test_bad_thickness_raises_and_leaves_grid_alone(bad):
    grid = _wet_grid()
    grid.at_node["mass_flow__thickness"][grid.core_nodes[3]] = bad
    before = _snapshot(grid)
    with pytest.raises(ValueError, match="mass_flow__thickness"):
        CoulombMixtureFlow(grid, earth_pressure="hydrostatic")
    _assert_unchanged(grid, before)


def test_pore_pressure_field_negative_raises():
    grid = _wet_grid()
    p = grid.add_zeros("mass_flow__basal_pore_pressure", at="node")
    p[grid.core_nodes[20]] = -1.0
    before = _snapshot(grid)
    with pytest.raises(ValueError, match="mass_flow__basal_pore_pressure"):
        CoulombMixtureFlow(grid, earth_pressure="hydrostatic")
    _assert_unchanged(grid, before)


def test_pore_pressure_field_above_sigma0_raises():
    """On flat ground sigma_0 = rho g H; 1.01 sigma_0 in one cell is rejected,
    exactly sigma_0 (lambda = 1) everywhere is accepted."""
    rho, g = 2000.0, 9.80665
    grid = _wet_grid()
    h = grid.at_node["mass_flow__thickness"]
    p = grid.add_field("mass_flow__basal_pore_pressure", rho * g * h, at="node")
    CoulombMixtureFlow(grid, earth_pressure="hydrostatic", mixture_density=rho, g=g)

    grid = _wet_grid()
    h = grid.at_node["mass_flow__thickness"]
    p = grid.add_field("mass_flow__basal_pore_pressure", 0.5 * rho * g * h, at="node")
    wet = np.flatnonzero(h > 0)[0]
    p[wet] = 1.01 * rho * g * h[wet]
    before = _snapshot(grid)
    with pytest.raises(ValueError, match="mass_flow__basal_pore_pressure"):
        CoulombMixtureFlow(grid, earth_pressure="hydrostatic", mixture_density=rho, g=g)
    _assert_unchanged(grid, before)


def test_non_raster_grid_raises():
    grid = HexModelGrid((5, 5))
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("mass_flow__thickness", at="node")
    before = _snapshot(grid)
    with pytest.raises(ValueError, match="grid"):
        CoulombMixtureFlow(grid, earth_pressure="hydrostatic")
    _assert_unchanged(grid, before)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"earth_pressure": "coulomb"},
        {"earth_pressure": "coulomb", "backend": ExplicitSwitch()},
        {"earth_pressure": "coulomb", "hydraulic_diffusivity": 1e-4,
         "pore_pressure_ratio": 0.5},
        {"earth_pressure": "coulomb", "fluid_viscosity": 0.1},
        {"earth_pressure": "hydrostatic", "fluid_viscosity": 0.1},
        {"earth_pressure": "coulomb", "basal_rheology": "voellmy"},
        {"earth_pressure": "coulomb", "terrain_metric": False,
         "hydraulic_diffusivity": 1e-4, "fluid_viscosity": 0.1},
    ],
    ids=["coulomb", "explicit-switch", "diffusivity", "viscosity",
         "hydrostatic-viscosity", "voellmy", "classical"],
)  # fmt: skip
def test_every_option_steps_and_conserves_volume(kwargs):
    grid = _wet_grid()
    flow = CoulombMixtureFlow(grid, **kwargs)
    volume = flow.volume
    flow.run_one_step(0.2)
    for name in _FLOW_FIELDS:
        assert np.all(np.isfinite(grid.at_node[name][grid.core_nodes])), name
    assert abs(flow.volume + flow.outflow_volume - volume) <= 1e-12 * volume


def test_default_earth_pressure_is_coulomb():
    """The default is the paper's k_act/pass closure: the same answer as
    earth_pressure="coulomb" bit for bit, and not the hydrostatic one."""
    results = {}
    for key, kwargs in (
        ("default", {}),
        ("coulomb", {"earth_pressure": "coulomb"}),
        ("hydrostatic", {"earth_pressure": "hydrostatic"}),
    ):
        grid = _wet_grid()
        CoulombMixtureFlow(grid, bed_friction_angle=10.0, **kwargs).run_one_step(0.5)
        results[key] = grid.at_node["mass_flow__thickness"].copy()
    np.testing.assert_array_equal(results["default"], results["coulomb"])
    assert np.abs(results["default"] - results["hydrostatic"]).max() > 1e-3


def test_default_basal_rheology_is_coulomb():
    """The default is the paper's Coulomb friction: after four steps of a
    collapsing block, thickness and velocities are those of
    basal_rheology="coulomb" bit for bit, whatever turbulence_coefficient is
    (it is read by "voellmy" alone), and not those of "voellmy"."""
    results = {}
    for key, kwargs in (
        ("default", {}),
        ("coulomb", {"basal_rheology": "coulomb", "turbulence_coefficient": 1.0}),
        ("voellmy", {"basal_rheology": "voellmy"}),
    ):
        grid = _wet_grid()
        flow = CoulombMixtureFlow(grid, bed_friction_angle=10.0, **kwargs)
        for _ in range(4):
            flow.run_one_step(0.2)
        results[key] = [grid.at_node[name].copy() for name in _FLOW_FIELDS]
    for default, coulomb in zip(results["default"], results["coulomb"], strict=True):
        assert np.array_equal(default, coulomb)
    speed = np.hypot(results["default"][1], results["default"][2])
    assert speed.max() > 1.0
    voellmy_speed = np.hypot(results["voellmy"][1], results["voellmy"][2])
    assert np.abs(voellmy_speed - speed).max() > 1e-3


def test_viscosity_without_lateral_stress_is_accepted():
    grid = _wet_grid()
    flow = CoulombMixtureFlow(
        grid,
        earth_pressure="hydrostatic",
        fluid_viscosity=0.1,
        lateral_viscous_stress=False,
    )
    flow.run_one_step(0.1)


# -- state -------------------------------------------------------------------------


def test_is_at_rest_false_before_first_step():
    """A release starts at u = 0 but is not a deposit (DESIGN 3)."""
    grid = _wet_grid()
    flow = CoulombMixtureFlow(grid, earth_pressure="hydrostatic")
    assert flow.is_at_rest is False
    stable = _grid(thickness=0.0)
    flow = CoulombMixtureFlow(stable, earth_pressure="hydrostatic")
    assert flow.is_at_rest is False


@pytest.mark.parametrize("with_bedrock", [False, True])
def test_deposit_adds_thickness_to_topography_and_soil(with_bedrock):
    grid = _wet_grid()
    z = grid.at_node["topographic__elevation"]
    z[:] = 0.01 * grid.x_of_node
    soil = grid.add_field("soil__depth", np.full(grid.number_of_nodes, 0.5), at="node")
    if with_bedrock:
        grid.add_field("bedrock__elevation", z - soil, at="node")
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=20.0, earth_pressure="hydrostatic"
    )
    flow.run_until_rest(30.0)
    assert flow.is_at_rest
    core = grid.core_nodes
    h = grid.at_node["mass_flow__thickness"].copy()
    z_before = z.copy()
    soil_before = soil.copy()
    volume = flow.volume
    flow.deposit()
    np.testing.assert_array_equal(z[core], z_before[core] + h[core])
    np.testing.assert_array_equal(soil[core], soil_before[core] + h[core])
    perimeter = grid.boundary_nodes
    np.testing.assert_array_equal(z[perimeter], z_before[perimeter])
    if with_bedrock:
        np.testing.assert_allclose(
            grid.at_node["bedrock__elevation"] + soil, z, rtol=0, atol=1e-12
        )
    for name in _FLOW_FIELDS:
        assert (grid.at_node[name][core] == 0.0).all(), name
    assert flow.volume == 0.0
    added = (z[core] - z_before[core]).sum() * grid.dx * grid.dy
    assert added == pytest.approx(volume, rel=1e-12)
    assert flow.is_at_rest is False
    flow.run_one_step(1.0)
    assert (grid.at_node["mass_flow__thickness"][core] == 0.0).all()


def test_deposit_without_soil_field():
    grid = _wet_grid()
    flow = CoulombMixtureFlow(grid, earth_pressure="hydrostatic")
    h = grid.at_node["mass_flow__thickness"].copy()
    flow.deposit()
    assert "soil__depth" not in grid.at_node
    np.testing.assert_array_equal(grid.at_node["topographic__elevation"], h)
