"""SourceAreaScreener: the static limit of (39), (50)-(53), on a raster.

Every numerical claim is a test that can fail; the tolerances are the error
norms measured (docs/screening.md lists them). Error norms are maximum relative
errors over the core nodes and all candidate depths unless a test says
otherwise.
"""

import copy

import numpy as np
import pytest
from landlab import FieldError, HexModelGrid, RasterModelGrid, registry

from landlab_coulomb.source_area_screener import (
    SourceAreaScreener,
    pore_pressure_ratio_from_relative_wetness,
    pore_pressure_ratio_from_water_table,
)

G = 9.80665
_REQUIRED_ATTRS = {"doc", "mapping", "dtype", "intent", "optional", "units"}


def _plane(
    slope_deg, azimuth_deg, soil=1.5, shape=(9, 11), dx=2.0, thickness=None, dy=None
):
    """A planar bedrock surface descending along ``azimuth`` (degrees from +x)
    at ``slope``, mantled by ``soil`` (or ``thickness(s)``, a function of the
    horizontal downslope distance ``s``). Returns ``(grid, s)``."""
    grid = RasterModelGrid(shape, xy_spacing=(dx, dy or dx))
    a = np.radians(azimuth_deg)
    s = grid.x_of_node * np.cos(a) + grid.y_of_node * np.sin(a)
    bedrock = 100.0 - np.tan(np.radians(slope_deg)) * s
    h = (
        np.full(grid.number_of_nodes, float(soil))
        if thickness is None
        else thickness(s)
    )
    grid.add_field("bedrock__elevation", bedrock, at="node")
    grid.add_field("soil__depth", h.copy(), at="node")
    grid.add_field("topographic__elevation", bedrock + h, at="node")
    return grid, s


def _core_factors(screener):
    return screener.factors_of_safety[:, screener.grid.core_nodes]


def _snapshot(grid):
    return {
        name: copy.deepcopy(np.asarray(grid.at_node[name])) for name in grid.at_node
    }


def _assert_unchanged(grid, before):
    assert set(grid.at_node) == set(before), "fields were added or removed"
    for name, values in before.items():
        np.testing.assert_array_equal(grid.at_node[name], values, err_msg=name)


# -- the Landlab component contract (DESIGN section 7) ------------------------------


def test_info_entries_have_exactly_the_landlab_keys():
    for name, meta in SourceAreaScreener._info.items():
        assert set(meta) == _REQUIRED_ATTRS, name
        assert meta["mapping"] == "node", name
        assert meta["intent"] in ("in", "out", "inout"), name
        assert isinstance(meta["optional"], bool), name
        assert isinstance(meta["units"], str) and meta["units"], name
        assert isinstance(meta["doc"], str) and meta["doc"], name
    info = SourceAreaScreener._info
    assert info["mass_flow__factor_of_safety"]["intent"] == "out"
    assert info["mass_flow__release_thickness"]["units"] == "m"
    assert info["soil__depth"]["intent"] == "inout"
    assert info["bedrock__elevation"]["optional"] is True


def test_docs_consistent_with_every_landlab_component():
    from landlab.components import COMPONENTS

    from landlab_coulomb import CoulombMixtureFlow

    docs = {}
    for component in (*COMPONENTS, CoulombMixtureFlow):
        for name, meta in component._info.items():
            docs.setdefault(name, set()).add(meta["doc"])
    shared = [name for name in SourceAreaScreener._info if name in docs]
    for name in (
        "topographic__elevation",
        "soil__depth",
        "bedrock__elevation",
        "aquifer__thickness",
        "soil__mean_relative_wetness",
        "mass_flow__thickness",
    ):
        assert name in shared, name
    for name in shared:
        assert docs[name] == {SourceAreaScreener._info[name]["doc"]}, name


def test_name_citation_and_registry():
    assert SourceAreaScreener._name == "SourceAreaScreener"
    assert SourceAreaScreener._unit_agnostic is False
    assert "10.1029/2000JB900329" in SourceAreaScreener._cite_as
    grid = RasterModelGrid((10, 10))
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("soil__depth", at="node")
    SourceAreaScreener(grid)
    assert "SourceAreaScreener" in registry.registered
    assert "Coulomb mixture theory" in registry.format_citation(SourceAreaScreener)


def test_instantiate_on_grid_of_zeros_outputs_created():
    grid = RasterModelGrid((10, 10))
    for name, meta in SourceAreaScreener._info.items():
        if meta["intent"].startswith("in") and not meta["optional"]:
            grid.add_zeros(name, at="node")
    screener = SourceAreaScreener(grid)
    for name, meta in SourceAreaScreener._info.items():
        if meta["intent"] == "out":
            assert name in grid.at_node, name
    screener.run_one_step()
    assert np.all(np.isinf(grid.at_node["mass_flow__factor_of_safety"]))
    assert np.all(grid.at_node["mass_flow__release_thickness"] == 0.0)
    assert screener.release() == 0.0


@pytest.mark.parametrize("missing", ["topographic__elevation", "soil__depth"])
def test_missing_input_raises_field_error(missing):
    grid = RasterModelGrid((5, 5))
    for name in ("topographic__elevation", "soil__depth"):
        if name != missing:
            grid.add_zeros(name, at="node")
    with pytest.raises(FieldError, match=missing):
        SourceAreaScreener(grid)


# -- the infinite-slope limit of (52) ------------------------------------------------


@pytest.mark.parametrize("azimuth", [0.0, 30.0, 45.0])
@pytest.mark.parametrize("slope", [20.0, 30.0, 40.0])
def test_infinite_slope_factor_of_safety(slope, azimuth):
    """F = (1 - lambda) tan(phi_bed) / tan(theta) at every core node and depth.

    Measured: max relative error 1.4e-14 over the nine planes, the round-off
    of differencing elevations near 100 m (the central differences are exact
    on a plane, at any azimuth). Also with closed edges holding nodata, where
    the differences beside them are one-sided.
    """
    lam, phi = 0.25, 32.0
    expected = (1 - lam) * np.tan(np.radians(phi)) / np.tan(np.radians(slope))
    grid, _ = _plane(slope, azimuth)
    for closed in (False, True):
        if closed:
            grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
            grid.at_node["topographic__elevation"][grid.boundary_nodes] = -9999.0
        screener = SourceAreaScreener(
            grid, bed_friction_angle=phi, pore_pressure_ratio=lam
        )
        screener.run_one_step()
        error = np.abs(_core_factors(screener) / expected - 1).max()
        assert error < 1e-13, error
        fs = grid.at_node["mass_flow__factor_of_safety"]
        assert np.all(np.isinf(fs[grid.boundary_nodes]))
        release = grid.at_node["mass_flow__release_thickness"]
        core = grid.core_nodes
        np.testing.assert_array_equal(release[core], 1.5 if expected < 1 else 0.0)


@pytest.mark.parametrize("slope", [25.0, 40.0])
def test_infinite_slope_with_cohesion_and_normal_stress(slope):
    """With cohesion, F = C / (rho g h_n sin(theta)) + (1 - lambda) tan(phi) /
    tan(theta), h_n = d cos(theta) the bed-normal thickness of each candidate
    layer; the shallowest is the safest. Measured max relative error 4.7e-15."""
    theta = np.radians(slope)
    grid, _ = _plane(slope, 30.0, soil=2.0)
    screener = SourceAreaScreener(
        grid,
        bed_friction_angle=30.0,
        pore_pressure_ratio=0.1,
        cohesion=3000.0,
        mixture_density=1900.0,
        failure_depth_count=5,
    )
    screener.run_one_step()
    depth = screener.failure_depth_fractions * 2.0
    expected = 3000.0 / (1900.0 * G * depth * np.cos(theta) * np.sin(theta)) + (
        0.9 * np.tan(np.radians(30.0)) / np.tan(theta)
    )
    error = np.abs(_core_factors(screener) / expected[:, None] - 1).max()
    assert error < 1e-13, error
    assert np.all(np.diff(expected) < 0)
    fs = grid.at_node["mass_flow__factor_of_safety"][grid.core_nodes]
    np.testing.assert_allclose(fs, expected[-1], rtol=1e-14)


def test_flat_ground_is_never_unstable():
    """A horizontal surface drives nothing: F = inf even for lambda = 1, no
    friction and a rough, uneven failure surface underneath."""
    rng = np.random.default_rng(3)
    grid = RasterModelGrid((12, 12), xy_spacing=1.0)
    soil = rng.uniform(0.0, 3.0, grid.number_of_nodes)
    grid.add_field("bedrock__elevation", 10.0 - soil, at="node")
    grid.add_field("soil__depth", soil, at="node")
    grid.add_field("topographic__elevation", np.full(grid.number_of_nodes, 10.0))
    for lam in (1.0, rng.uniform(0, 1, grid.number_of_nodes)):
        screener = SourceAreaScreener(
            grid,
            bed_friction_angle=0.0,
            internal_friction_angle=0.0,
            pore_pressure_ratio=lam,
            failure_depth_count=7,
        )
        screener.run_one_step()
        assert np.all(np.isinf(screener.factors_of_safety))
        assert np.all(grid.at_node["mass_flow__release_thickness"] == 0.0)
        assert screener.release() == 0.0


# -- limiting equilibrium profiles (52)-(53): the lateral support ------------------


@pytest.mark.parametrize("azimuth", [0.0, 30.0])
@pytest.mark.parametrize(
    "slope, phi, lam", [(35.0, 38.0, 0.2), (20.0, 30.0, 0.2), (30.0, 25.0, 0.0)]
)
def test_profile_of_53_is_at_limiting_equilibrium(slope, phi, lam, azimuth):
    """(53), h = H + Theta x with Theta = tan(theta) - (1 - lambda) tan(phi_bed),
    read with h the vertical thickness and x the horizontal distance down the
    fall line, is at limiting equilibrium at every candidate depth.

    The thickness gradient Theta is 0.075, -0.098 and 0.111 here, so the bed
    slope alone would give F = 0.89, 1.27 and 0.81: the lateral support
    carries the difference. Measured max |F - 1|: 1.4e-14.
    """
    tan_t = np.tan(np.radians(slope))
    mu = (1 - lam) * np.tan(np.radians(phi))
    theta_53 = tan_t - mu
    grid, _ = _plane(slope, azimuth, thickness=lambda s: 3.0 + theta_53 * s)
    screener = SourceAreaScreener(
        grid,
        bed_friction_angle=phi,
        internal_friction_angle=40.0,
        pore_pressure_ratio=lam,
        failure_depth_count=5,
    )
    screener.run_one_step()
    assert abs(mu / tan_t - 1.0) > 0.1
    error = np.abs(_core_factors(screener) - 1.0).max()
    assert error < 1e-13, error


def test_profile_of_53_in_slope_coordinates_differs_by_the_closure():
    """Read literally in slope coordinates (h bed-normal, x along the bed),
    (53) has a horizontal thickness gradient Theta / cos^2(theta), and the
    screener's lake-balanced closure gives F = (1 - lambda) tan(phi) /
    (tan(theta) - Theta / cos^2(theta)) instead of 1: 1.086 at 30 degrees,
    phi = 25 degrees. The two readings agree to first order in
    Theta tan(theta)^2 (docs/screening.md). Measured relative error 4.9e-15."""
    slope, phi = 30.0, 25.0
    tan_t, cos_t = np.tan(np.radians(slope)), np.cos(np.radians(slope))
    mu = np.tan(np.radians(phi))
    theta_53 = tan_t - mu

    def vertical_thickness(s):
        along_bed = s / cos_t
        return (2.0 + theta_53 * along_bed) / cos_t

    grid, _ = _plane(slope, 0.0, thickness=vertical_thickness)
    screener = SourceAreaScreener(grid, bed_friction_angle=phi)
    screener.run_one_step()
    expected = mu / (tan_t - theta_53 / cos_t**2)
    assert 1.08 < expected < 1.09
    error = np.abs(_core_factors(screener) / expected - 1).max()
    assert error < 1e-13, error


def test_column_balance_agrees_with_a_direct_vector_computation():
    """On rough terrain with varying soil, lambda, cohesion and friction, F
    equals the force balance of each column computed with 3-D vectors: weight
    (0, 0, -rho g H), lateral force -sigma_b grad(H) with sigma_b from the
    bed-normal balance, Coulomb and cohesive resistance of the base, and the
    transverse shear sin(phi_int) |d((1 - lambda) c H)/dn| across the motion.
    Measured max relative error 2.9e-15."""
    rng = np.random.default_rng(11)
    shape, dx, dy = (14, 17), 2.0, 3.0
    grid = RasterModelGrid(shape, xy_spacing=(dx, dy))
    xs, ys = grid.x_of_node, grid.y_of_node
    bedrock = 40.0 - 0.55 * xs - 0.2 * ys + 1.5 * np.sin(xs / 5.0) * np.cos(ys / 7.0)
    soil = 1.0 + 0.8 * np.sin(xs / 3.0 + ys / 4.0) ** 2 + rng.uniform(0, 0.2, xs.size)
    grid.add_field("bedrock__elevation", bedrock, at="node")
    grid.add_field("soil__depth", soil, at="node")
    grid.add_field("topographic__elevation", bedrock + soil, at="node")
    lam = rng.uniform(0.0, 0.6, xs.size)
    phi_bed = rng.uniform(25.0, 40.0, xs.size)
    phi_int = rng.uniform(28.0, 42.0, xs.size)
    cohesion = rng.uniform(0.0, 2000.0, xs.size)
    rho = 1800.0
    screener = SourceAreaScreener(
        grid,
        bed_friction_angle=phi_bed,
        internal_friction_angle=phi_int,
        mixture_density=rho,
        pore_pressure_ratio=lam,
        cohesion=cohesion,
        failure_depth_count=3,
    )
    screener.run_one_step()

    def grad(f):
        gy, gx = np.gradient(f.reshape(shape), dy, dx)
        return np.stack([gx.reshape(-1), gy.reshape(-1)], axis=1)

    z = grid.at_node["topographic__elevation"]
    core = grid.core_nodes
    worst = 0.0
    for k, fraction in enumerate(screener.failure_depth_fractions):
        depth = fraction * soil
        b, e, hg = grad(z - depth), grad(z), grad(depth)
        q = grad((1 - lam) * depth)
        for i in core:
            sigma = rho * G * depth[i] / (1.0 + b[i] @ e[i])
            force = np.array([*(-sigma * hg[i]), -rho * G * depth[i]])
            normal = np.array([-b[i, 0], -b[i, 1], 1.0])
            normal /= np.linalg.norm(normal)
            pressing = -force @ normal
            tangential = force + pressing * normal
            drive = np.linalg.norm(tangential) / pressing
            motion = tangential / np.linalg.norm(tangential)
            across = np.cross(normal, motion)
            c = normal[2]
            shear = np.sin(np.radians(phi_int[i])) * abs(c * (q[i] @ across[:2]))
            resist = (
                (1 - lam[i]) * np.tan(np.radians(phi_bed[i]))
                + cohesion[i] / sigma
                + shear
            )
            error = abs(screener.factors_of_safety[k, i] / (resist / drive) - 1)
            worst = max(worst, error)
    assert worst < 1e-13, worst


def test_transverse_shear_supports_a_cross_slope_thickness_gradient():
    """Soil thickening across a plane: the sin(phi_int) term adds support
    (0 for phi_int = 0 or transverse_shear=False), more for a deeper layer."""
    grid, _ = _plane(30.0, 0.0, shape=(9, 9), dx=1.0)
    soil = 1.0 + 0.4 * grid.y_of_node
    grid.at_node["soil__depth"][:] = soil
    grid.at_node["topographic__elevation"][:] = (
        grid.at_node["bedrock__elevation"] + soil
    )
    factors = {}
    for phi_int, on in ((0.0, True), (30.0, False), (30.0, True), (40.0, True)):
        screener = SourceAreaScreener(
            grid,
            bed_friction_angle=29.5,
            internal_friction_angle=phi_int,
            transverse_shear=on,
        )
        screener.run_one_step()
        factors[phi_int, on] = _core_factors(screener)
    np.testing.assert_array_equal(factors[0.0, True], factors[30.0, False])
    assert np.all(factors[30.0, True] > factors[0.0, True] + 0.04)
    assert np.all(factors[40.0, True] > factors[30.0, True])
    gain = factors[30.0, True] - factors[0.0, True]
    assert np.all(np.diff(gain, axis=0) > 0)


def test_release_thickness_is_the_deepest_unstable_layer():
    """Where shallow layers fail and deep ones hold (cross-slope thickening with
    transverse shear), the release is the deepest unstable candidate, not the
    full column and not nothing."""
    grid, _ = _plane(30.0, 0.0, shape=(9, 9), dx=1.0)
    soil = 1.0 + 0.4 * grid.y_of_node
    grid.at_node["soil__depth"][:] = soil
    grid.at_node["topographic__elevation"][:] = (
        grid.at_node["bedrock__elevation"] + soil
    )
    screener = SourceAreaScreener(
        grid, bed_friction_angle=29.5, internal_friction_angle=30.0
    )
    screener.run_one_step()
    core = grid.core_nodes
    factors = _core_factors(screener)
    unstable = factors < 1.0
    assert np.any(unstable[0]) and not np.any(unstable[-1])
    deepest = np.where(
        unstable.any(axis=0),
        unstable.shape[0] - 1 - np.argmax(unstable[::-1], axis=0),
        -1,
    )
    fractions = np.append(screener.failure_depth_fractions, 0.0)
    expected = fractions[deepest] * soil[core]
    release = grid.at_node["mass_flow__release_thickness"][core]
    np.testing.assert_array_equal(release, expected)
    assert np.any((release > 0.0) & (release < soil[core]))
    fs = grid.at_node["mass_flow__factor_of_safety"][core]
    np.testing.assert_array_equal(fs, factors.min(axis=0))


# -- Landlab's LandslideProbability ------------------------------------------------


@pytest.mark.parametrize("slope", [25.0, 35.0])
def test_agrees_with_landslide_probability_sample_by_sample(slope):
    """LandslideProbability's Monte-Carlo samples, each screened as an infinite
    slope: mapping soil__thickness (bed-normal) -> soil__depth =
    h_s / cos(theta), its total cohesion -> cohesion, its phi -> phi_bed,
    relative wetness w -> relative_wetness (lambda = w r), and its hard-coded
    r = 0.5 -> fluid_density = 0.5 mixture_density. Cohesion makes the full
    column the critical depth, as LandslideProbability assumes.

    Measured max relative error 2.5e-8 (LandslideProbability computes its
    trigonometry of the slope in float32); the same probability of failure.
    """
    from landlab.components import LandslideProbability

    n = 40
    tan_t = float(np.float32(np.tan(np.radians(slope))))
    lp_grid = RasterModelGrid((3, 3), xy_spacing=10.0)
    for name, value in (
        ("topographic__slope", tan_t),
        ("topographic__specific_contributing_area", 40.0),
        ("soil__transmissivity", 1.0),
        ("soil__saturated_hydraulic_conductivity", 0.0),
        ("soil__mode_total_cohesion", 1500.0),
        ("soil__minimum_total_cohesion", 500.0),
        ("soil__maximum_total_cohesion", 3000.0),
        ("soil__internal_friction_angle", 34.0),
        ("soil__thickness", 1.2),
        ("soil__density", 2000.0),
    ):
        lp_grid.add_field(name, np.full(lp_grid.number_of_nodes, value), at="node")
    landslides = LandslideProbability(
        lp_grid,
        number_of_iterations=n,
        groundwater__recharge_distribution="uniform",
        groundwater__recharge_min_value=2.0,
        groundwater__recharge_max_value=30.0,
        seed=7,
    )
    landslides.calculate_factor_of_safety(4)
    samples = zip(
        landslides._hs,
        landslides._C,
        landslides._phi,
        landslides._rel_wetness,
        landslides._FS,
        strict=True,
    )
    cos_t = 1.0 / np.sqrt(1.0 + tan_t**2)
    ours = []
    grid = RasterModelGrid((3, 3), xy_spacing=10.0)
    grid.add_zeros("soil__depth", at="node")
    grid.add_zeros("topographic__elevation", at="node")
    for hs, cohesion, phi, wetness, fs in samples:
        grid.at_node["soil__depth"][:] = hs / cos_t
        grid.at_node["topographic__elevation"][:] = hs / cos_t - tan_t * grid.x_of_node
        screener = SourceAreaScreener(
            grid,
            bed_friction_angle=phi,
            mixture_density=2000.0,
            fluid_density=0.5 * 2000.0,
            relative_wetness=wetness,
            cohesion=cohesion,
        )
        screener.run_one_step()
        ours.append((grid.at_node["mass_flow__factor_of_safety"][4], fs))
    ours = np.array(ours)
    assert np.any(ours[:, 1] < 1.0) and np.any(ours[:, 1] > 1.0)
    wet = np.asarray(landslides._rel_wetness)
    assert np.any(wet == 1.0) and np.any(wet < 0.5)
    np.testing.assert_allclose(ours[:, 0], ours[:, 1], rtol=1e-6)
    assert np.mean(ours[:, 0] <= 1.0) == pytest.approx(
        landslides._landslide__probability_of_failure
    )


def test_relative_wetness_field_of_landslide_probability():
    """relative_wetness="soil__mean_relative_wetness" reads the field
    LandslideProbability writes: lambda = w rho_w / rho at the soil base."""
    grid, _ = _plane(35.0, 0.0, soil=1.0)
    w = np.linspace(0.0, 1.0, grid.number_of_nodes)
    grid.add_field("soil__mean_relative_wetness", w, at="node")
    screener = SourceAreaScreener(
        grid,
        bed_friction_angle=40.0,
        relative_wetness="soil__mean_relative_wetness",
        failure_depth_count=1,
        transverse_shear=False,
    )
    screener.run_one_step()
    lam = pore_pressure_ratio_from_relative_wetness(w)
    np.testing.assert_allclose(lam, 0.5 * w, rtol=1e-15)
    expected = (1 - lam) * np.tan(np.radians(40.0)) / np.tan(np.radians(35.0))
    core = grid.core_nodes
    fs = grid.at_node["mass_flow__factor_of_safety"][core]
    np.testing.assert_allclose(fs, expected[core], rtol=1e-14)
    # The field is re-read at every call.
    grid.at_node["soil__mean_relative_wetness"][:] = 0.0
    screener.run_one_step()
    np.testing.assert_allclose(
        grid.at_node["mass_flow__factor_of_safety"][core],
        np.tan(np.radians(40.0)) / np.tan(np.radians(35.0)),
        rtol=1e-14,
    )


# -- water tables: GroundwaterDupuitPercolator --------------------------------------


@pytest.mark.parametrize("slope", [15.0, 35.0])
def test_water_table_ratio_is_the_hydrostatic_pressure_of_slope_parallel_seepage(
    slope,
):
    """lambda = rho_w m / (rho d) from the geometry of slope-parallel seepage:
    the equipotential through a point of the failure plane is normal to the
    slope, so the pressure there is rho_w g times the rise of that normal to
    the water table; sigma_0 = rho g d cos^2(theta). Equal to round-off."""
    theta = np.radians(slope)
    rho, rho_w = 1900.0, 1000.0
    soil, table = 2.0, 1.3  # vertical
    for fraction in (0.25, 0.5, 0.9, 1.0):
        depth = fraction * soil
        above = max(table - (soil - depth), 0.0)  # vertical, above the plane
        normal = np.array([np.sin(theta), np.cos(theta)])  # bed descends in +x
        # Point on the failure plane at the origin; the water table is the line
        # parallel to it at bed-normal distance above * cos(theta).
        reach = above * np.cos(theta) * normal
        pressure = rho_w * G * reach[1]
        sigma_0 = rho * G * depth * np.cos(theta) ** 2
        lam = pore_pressure_ratio_from_water_table(
            table, soil, fraction, mixture_density=rho, fluid_density=rho_w
        )
        assert lam == pytest.approx(pressure / sigma_0, rel=1e-14, abs=1e-15)


def test_water_table_of_groundwater_dupuit_percolator():
    """water_table_height="aquifer__thickness" with the aquifer base at the base
    of the soil: on an infinite slope F = (1 - lambda(d)) tan(phi) / tan(theta)
    at each depth, lambda(d) from the field the percolator wrote (its water
    table varies by 0.9 m). Measured max relative error 3.3e-15."""
    from landlab.components import GroundwaterDupuitPercolator

    grid, _ = _plane(25.0, 0.0, soil=2.0, shape=(7, 12), dx=5.0)
    grid.set_closed_boundaries_at_grid_edges(False, True, True, True)
    z = grid.at_node["topographic__elevation"]
    grid.add_field("aquifer_base__elevation", grid.at_node["bedrock__elevation"].copy())
    grid.add_field("water_table__elevation", z - 1.5, at="node")
    percolator = GroundwaterDupuitPercolator(
        grid, hydraulic_conductivity=1e-4, recharge_rate=2e-6
    )
    for _ in range(20):
        percolator.run_one_step(3600.0)
    table = grid.at_node["aquifer__thickness"]
    core = grid.core_nodes
    assert np.ptp(table[core]) > 0.05 and table[core].max() <= 2.0 + 1e-12
    screener = SourceAreaScreener(
        grid,
        bed_friction_angle=38.0,
        water_table_height="aquifer__thickness",
        transverse_shear=False,
        failure_depth_count=4,
    )
    screener.run_one_step()
    ratio = np.tan(np.radians(38.0)) / np.tan(np.radians(25.0))
    for k, fraction in enumerate(screener.failure_depth_fractions):
        lam = pore_pressure_ratio_from_water_table(table[core], 2.0, fraction)
        np.testing.assert_allclose(
            screener.factors_of_safety[k, core], (1 - lam) * ratio, rtol=1e-13
        )
    deepest = 1000.0 * table[core] / (2000.0 * 2.0)
    np.testing.assert_allclose(
        grid.at_node["mass_flow__factor_of_safety"][core],
        (1 - deepest) * ratio,
        rtol=1e-13,
    )


def test_released_pore_pressure_ratio_is_that_of_the_released_layer():
    grid, _ = _plane(33.0, 0.0, soil=2.0)
    table = np.where(grid.x_of_node > 10.0, 1.8, 0.2)
    screener = SourceAreaScreener(
        grid, bed_friction_angle=35.0, water_table_height=table, failure_depth_count=4
    )
    screener.run_one_step()
    release = grid.at_node["mass_flow__release_thickness"].copy()
    with np.errstate(divide="ignore", invalid="ignore"):
        expected = np.where(release > 0, 0.5 * (table - 2.0 + release) / release, 0.0)
    np.testing.assert_allclose(
        screener.release_pore_pressure_ratio, expected, rtol=1e-14, atol=1e-16
    )
    assert np.any(release > 0) and np.any(release == 0.0)
    assert screener.released_mean_pore_pressure_ratio == 0.0
    screener.release()
    np.testing.assert_array_equal(screener.released_pore_pressure_ratio, expected)
    np.testing.assert_array_equal(screener.released_thickness, release)
    mean = (expected * release).sum() / release.sum()
    assert screener.released_mean_pore_pressure_ratio == pytest.approx(mean, rel=1e-14)
    assert screener.released_mean_pore_pressure_ratio == pytest.approx(0.45, rel=1e-14)


# -- release: budgets, invariants, re-screening -------------------------------------


def _rough_hillslope(seed=5):
    rng = np.random.default_rng(seed)
    grid = RasterModelGrid((16, 20), xy_spacing=2.5)
    xs, ys = grid.x_of_node, grid.y_of_node
    bedrock = 60.0 - 0.7 * xs + 3.0 * np.sin(ys / 6.0) + rng.uniform(0, 0.3, xs.size)
    soil = rng.uniform(0.2, 2.5, xs.size)
    grid.add_field("bedrock__elevation", bedrock, at="node")
    grid.add_field("soil__depth", soil, at="node")
    grid.add_field("topographic__elevation", bedrock + soil, at="node")
    return grid, rng


def test_release_volume_budget_and_bedrock_invariant():
    """Released volume = decrease of soil volume = increase of flow volume, to
    round-off (measured relative differences 1.2e-16); topography falls by
    the released thickness (to 5e-15 m); bedrock + soil == topography exactly where it
    held, and bedrock is untouched."""
    grid, rng = _rough_hillslope()
    at_node = grid.at_node
    # Where the invariant does not hold (a deeper layer under the soil), the
    # topography still falls by the released thickness.
    odd = rng.uniform(size=grid.number_of_nodes) < 0.2
    at_node["bedrock__elevation"][odd] -= 0.5
    held = (
        at_node["bedrock__elevation"] + at_node["soil__depth"]
        == at_node["topographic__elevation"]
    )
    grid.add_field("mass_flow__thickness", rng.uniform(0, 0.1, grid.number_of_nodes))
    before = _snapshot(grid)
    screener = SourceAreaScreener(
        grid,
        bed_friction_angle=33.0,
        pore_pressure_ratio=rng.uniform(0, 0.7, grid.number_of_nodes),
        cohesion=500.0,
    )
    screener.run_one_step()
    release = at_node["mass_flow__release_thickness"].copy()
    assert 0.1 < np.mean(release[grid.core_nodes] > 0) < 0.9
    volume = screener.release()
    area = grid.dx * grid.dy
    soil_loss = (before["soil__depth"] - at_node["soil__depth"]).sum() * area
    flow_gain = (
        at_node["mass_flow__thickness"] - before["mass_flow__thickness"]
    ).sum() * area
    assert volume > 0
    assert abs(soil_loss - volume) <= 1e-14 * volume
    assert abs(flow_gain - volume) <= 1e-14 * volume
    np.testing.assert_allclose(
        before["topographic__elevation"] - at_node["topographic__elevation"],
        release,
        rtol=0,
        atol=1e-13,
    )
    np.testing.assert_array_equal(
        at_node["bedrock__elevation"], before["bedrock__elevation"]
    )
    after = at_node["bedrock__elevation"] + at_node["soil__depth"]
    np.testing.assert_array_equal(after[held], at_node["topographic__elevation"][held])
    assert np.all(at_node["soil__depth"] >= 0.0)
    boundary = grid.boundary_nodes
    for name in ("soil__depth", "topographic__elevation", "mass_flow__thickness"):
        np.testing.assert_array_equal(at_node[name][boundary], before[name][boundary])


def test_release_creates_the_flow_field_and_checks_the_flow_grid():
    grid, _ = _plane(40.0, 45.0)
    screener = SourceAreaScreener(grid, bed_friction_angle=30.0)
    other = RasterModelGrid((3, 3))

    class Flow:
        pass

    flow = Flow()
    flow.grid = other
    before = _snapshot(grid)
    with pytest.raises(ValueError, match="flow"):
        screener.release(flow)
    _assert_unchanged(grid, before)
    volume = screener.release()
    core = grid.core_nodes
    assert volume == pytest.approx(1.5 * core.size * grid.dx * grid.dy, rel=1e-14)
    np.testing.assert_array_equal(grid.at_node["mass_flow__thickness"][core], 1.5)
    np.testing.assert_array_equal(grid.at_node["soil__depth"][core], 0.0)


def test_release_to_a_flow_carries_the_screened_pore_pressure():
    """release(flow) hands the material to the flow with the screener's lambda
    (through add_release), not the flow's own kappa."""
    from landlab_coulomb import CoulombMixtureFlow

    grid, _ = _plane(40.0, 0.0)
    grid.add_zeros("mass_flow__thickness", at="node")
    flow = CoulombMixtureFlow(grid, bed_friction_angle=30.0, pore_pressure_ratio=0.1)
    screener = SourceAreaScreener(
        grid, bed_friction_angle=30.0, pore_pressure_ratio=0.3
    )
    volume = screener.release(flow)
    core = grid.core_nodes
    h = grid.at_node["mass_flow__thickness"][core]
    assert volume == pytest.approx(h.sum() * grid.dx * grid.dy, rel=1e-14)
    assert h.min() > 0.0
    cos2 = np.cos(np.radians(40.0)) ** 2
    p = grid.at_node["mass_flow__basal_pore_pressure"][core]
    interior = np.isin(core, grid.core_nodes.reshape(grid.cell_grid_shape)[1:-1, 1:-1])
    ratio = p[interior] / (2000.0 * 9.80665 * cos2 * h[interior])
    np.testing.assert_allclose(ratio, 0.3, rtol=1e-12)


def test_released_area_is_stable_when_screened_again():
    """After a release the scar holds: where the whole column went there is
    nothing left to fail (F = inf), and no soil is released there again.

    Not a theorem for a partial release: the soil left under it lost the
    lateral support of the layer above and of released neighbours, and may
    fail when screened again (here 1 node of 205; docs/screening.md). The
    scar's margins may be undercut too.
    """
    grid, rng = _rough_hillslope(seed=8)
    soil = grid.at_node["soil__depth"].copy()
    screener = SourceAreaScreener(
        grid,
        bed_friction_angle=36.0,
        pore_pressure_ratio=np.where(grid.x_of_node > 25.0, 0.5, 0.0),
        transverse_shear=False,
    )
    screener.release()
    released = screener.released_thickness > 0.0
    whole = released & (screener.released_thickness == soil)
    assert whole.sum() > 100 and whole.sum() >= released.sum() - 1
    screener.run_one_step()
    fs = grid.at_node["mass_flow__factor_of_safety"]
    assert np.all(np.isinf(fs[whole]))
    screener.release()
    assert np.all(screener.released_thickness[whole] == 0.0)


# -- bad input ------------------------------------------------------------------------


def _valid_grid():
    grid, _ = _plane(30.0, 0.0, soil=1.0, shape=(6, 6))
    return grid


_BAD_PARAMETERS = [
    ({"bed_friction_angle": -1.0}, "bed_friction_angle.*0, 70"),
    ({"bed_friction_angle": 71.0}, "bed_friction_angle.*0, 70"),
    ({"bed_friction_angle": np.nan}, "bed_friction_angle"),
    ({"internal_friction_angle": 90.0}, "internal_friction_angle.*0, 70"),
    ({"bed_friction_angle": np.full(7, 30.0)}, "bed_friction_angle.*per node"),
    ({"bed_friction_angle": "30"}, "bed_friction_angle"),
    ({"pore_pressure_ratio": 1.2}, r"pore_pressure_ratio.*\[0, 1\]"),
    ({"pore_pressure_ratio": -0.1}, r"pore_pressure_ratio.*\[0, 1\]"),
    ({"pore_pressure_ratio": np.nan}, "pore_pressure_ratio"),
    ({"pore_pressure_ratio": np.full(36, 1.5)}, r"pore_pressure_ratio.*\[0, 1\]"),
    ({"pore_pressure_ratio": True}, "pore_pressure_ratio"),
    ({"relative_wetness": 1.5}, r"relative_wetness.*\[0, 1\]"),
    ({"water_table_height": 1.5}, r"water_table_height.*soil__depth"),
    ({"water_table_height": -0.5}, "water_table_height"),
    (
        {"pore_pressure_ratio": 0.1, "relative_wetness": 0.2},
        "at most one of",
    ),
    ({"mixture_density": 0.0}, "mixture_density"),
    ({"fluid_density": 2500.0}, r"fluid_density.*mixture_density"),
    ({"cohesion": -1.0}, r"cohesion.*\[0, inf\) Pa"),
    ({"failure_depth_count": 0}, "failure_depth_count"),
    ({"failure_depth_count": 2.5}, "failure_depth_count"),
    ({"failure_depth_count": True}, "failure_depth_count"),
    ({"factor_of_safety_threshold": 0.0}, "factor_of_safety_threshold"),
    ({"transverse_shear": "yes"}, "transverse_shear"),
    ({"g": 0.0}, "g: must be in"),
]


@pytest.fixture(scope="module")
def shared_valid_grid():
    """One grid for all the bad-parameter cases: each checks it is unchanged."""
    return _valid_grid()


@pytest.mark.parametrize("kwargs, message", _BAD_PARAMETERS)
def test_bad_parameters_raise_and_change_nothing(kwargs, message, shared_valid_grid):
    grid = shared_valid_grid
    before = _snapshot(grid)
    with pytest.raises(ValueError, match=message):
        SourceAreaScreener(grid, **kwargs)
    _assert_unchanged(grid, before)


def _negative_soil(grid):
    grid.at_node["soil__depth"][14] = -0.1


def _nan_soil(grid):
    grid.at_node["soil__depth"][14] = np.nan


def _nan_topography(grid):
    grid.at_node["topographic__elevation"][14] = np.nan


def _soil_below_bedrock(grid):
    grid.at_node["soil__depth"][14] += 0.01


def _water_above_soil(grid):
    grid.add_field("aquifer__thickness", np.full(36, 1.2), at="node")


_BAD_FIELDS = [
    (_negative_soil, "soil__depth.*0, inf", {}),
    (_nan_soil, "soil__depth", {}),
    (_nan_topography, "topographic__elevation.*finite", {}),
    (_soil_below_bedrock, "soil__depth.*bedrock__elevation", {}),
    (
        _water_above_soil,
        "water_table_height.*aquifer__thickness.*soil__depth",
        {"water_table_height": "aquifer__thickness"},
    ),
]


@pytest.mark.parametrize("spoil, message, kwargs", _BAD_FIELDS)
def test_bad_fields_raise_at_construction_and_at_every_call(spoil, message, kwargs):
    grid = _valid_grid()
    if spoil is _water_above_soil:
        grid.add_field("aquifer__thickness", np.full(36, 0.5), at="node")
    screener = SourceAreaScreener(grid, **kwargs)
    screener.run_one_step()
    if spoil is _water_above_soil:
        grid.at_node["aquifer__thickness"][14] = 1.2
    else:
        spoil(grid)
    before = _snapshot(grid)
    with pytest.raises(ValueError, match=message):
        screener.run_one_step()
    _assert_unchanged(grid, before)
    with pytest.raises(ValueError, match=message):
        screener.release()
    _assert_unchanged(grid, before)
    # And at construction, before the output fields exist.
    fresh = _valid_grid()
    spoil(fresh)
    before = _snapshot(fresh)
    with pytest.raises(ValueError, match=message):
        SourceAreaScreener(fresh, **kwargs)
    _assert_unchanged(fresh, before)


def test_missing_or_bad_pressure_field():
    grid = _valid_grid()
    before = _snapshot(grid)
    with pytest.raises(FieldError, match="no node field named 'aquifer__thickness'"):
        SourceAreaScreener(grid, water_table_height="aquifer__thickness")
    _assert_unchanged(grid, before)
    grid.add_field("wet", np.full(36, 0.5), at="node")
    screener = SourceAreaScreener(grid, pore_pressure_ratio="wet")
    screener.run_one_step()
    grid.at_node["wet"][20] = 1.01
    before = _snapshot(grid)
    with pytest.raises(ValueError, match=r"pore_pressure_ratio \(field 'wet'\).*0, 1"):
        screener.run_one_step()
    _assert_unchanged(grid, before)
    grid.at_node["wet"][20] = 0.5
    grid.delete_field("node", "wet")
    with pytest.raises(FieldError, match="wet"):
        screener.run_one_step()


def test_bad_flow_thickness_and_grid_type():
    grid = _valid_grid()
    grid.add_field("mass_flow__thickness", np.full(36, -1.0), at="node")
    screener = SourceAreaScreener(grid)
    before = _snapshot(grid)
    with pytest.raises(ValueError, match="mass_flow__thickness"):
        screener.release()
    _assert_unchanged(grid, before)
    hex_grid = HexModelGrid((4, 4))
    hex_grid.add_zeros("topographic__elevation", at="node")
    hex_grid.add_zeros("soil__depth", at="node")
    with pytest.raises(ValueError, match="RasterModelGrid"):
        SourceAreaScreener(hex_grid)


def test_helpers_check_their_input():
    with pytest.raises(ValueError, match="water_table_height"):
        pore_pressure_ratio_from_water_table(2.5, 2.0)
    with pytest.raises(ValueError, match="relative_wetness"):
        pore_pressure_ratio_from_relative_wetness(-0.1)
    with pytest.raises(ValueError, match="depth_fraction"):
        pore_pressure_ratio_from_relative_wetness(0.5, depth_fraction=0.0)
    with pytest.raises(ValueError, match="fluid_density"):
        pore_pressure_ratio_from_relative_wetness(0.5, fluid_density=3000.0)
    assert SourceAreaScreener.pore_pressure_ratio_from_water_table(0.0, 0.0) == 0.0
    np.testing.assert_array_equal(
        pore_pressure_ratio_from_water_table(
            np.array([0.0, 1.0]), np.array([1.0, 1.0])
        ),
        [0.0, 0.5],
    )
