"""Mass conservation and positivity with every boundary type; frame invariance.

DESIGN sections 3, 5 and 7. Numbers quoted in docstrings were measured on the
development machine and set the bounds.
"""

import math

import numba
import numpy as np
import pytest
from conftest import smooth_noise
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow


def _rough_scene(
    kind, order, seed, shape=(18, 20), dx=1.0, earth_pressure="hydrostatic"
):
    """Random rough terrain and random wet patches (0-3 m) for one boundary kind.

    closed: all edges walls; open: landlab's default; looped: periodic in x and
    y over a periodic bed (period n - 2 cells); mixed: closed left/right, open
    top/bottom, plus interior closed nodes (a block, a wall segment and a
    column) whose elevation is the NODATA value -9999 and whose thickness is
    NaN. Thickness on every non-core node is NaN, which must never be read.
    """
    rng = np.random.default_rng(seed)
    nr, nc = shape
    grid = RasterModelGrid(shape, xy_spacing=dx)
    x = grid.x_of_node
    y = grid.y_of_node
    if kind == "looped":
        grid.set_looped_boundaries(True, True)
        Lx, Ly = (nc - 2) * dx, (nr - 2) * dx
        z = 1.5 * np.sin(2 * np.pi * x / Lx + rng.uniform(0, 6)) * np.cos(
            2 * np.pi * y / Ly
        ) + 0.5 * np.cos(4 * np.pi * y / Ly + rng.uniform(0, 6))
    else:
        z = (
            smooth_noise(rng, shape, 2.0).reshape(-1)
            + 0.3 * rng.standard_normal(nr * nc)
            - 0.15 * x
        )
    patches = smooth_noise(rng, shape, 1.0).reshape(-1) > 0.0
    H = np.where(rng.random(nr * nc) < 0.5, rng.uniform(0.0, 3.0, nr * nc), 0.0)
    H *= patches
    if kind == "closed":
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    elif kind == "mixed":
        grid.set_closed_boundaries_at_grid_edges(True, False, True, False)
        rr, cc = np.divmod(np.arange(nr * nc), nc)
        mask = (rr >= 5) & (rr < 9) & (cc >= 6) & (cc < 9)
        mask |= (rr == 12) & (cc >= 10) & (cc < 16)
        mask |= (rr >= 3) & (rr < 15) & (cc == 16)
        mask &= grid.status_at_node == grid.BC_NODE_IS_CORE
        grid.status_at_node[mask] = grid.BC_NODE_IS_CLOSED
        z[mask] = -9999.0
    if kind == "looped":
        # Ghost nodes mirror their twins: give them the twin values.
        H2 = H.reshape(shape)
        H2[0, :], H2[-1, :] = H2[-2, :], H2[1, :]
        H2[:, 0], H2[:, -1] = H2[:, -2], H2[:, 1]
    else:
        H[grid.status_at_node != grid.BC_NODE_IS_CORE] = np.nan
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("mass_flow__thickness", H, at="node")
    flow = CoulombMixtureFlow(
        grid,
        bed_friction_angle=rng.uniform(5.0, 20.0),
        earth_pressure=earth_pressure,
        order=order,
    )
    return grid, flow


@pytest.mark.parametrize("earth_pressure", ["hydrostatic", "coulomb"])
@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("order", [1, 2])
@pytest.mark.parametrize("kind", ["closed", "open", "looped", "mixed"])
def test_volume_conserved_and_positive(kind, order, seed, earth_pressure):
    """volume + outflow_volume stays at its initial value to 1e-12 (relative),
    thickness >= 0 and no NaN on core nodes, over 1.5 s in three calls, with
    either lateral stress closure.

    Measured worst relative error over the 16 hydrostatic cases: 1.2e-15;
    outflow 1-5 % of the volume through open edges, exactly 0 with walls or
    loops.
    """
    grid, flow = _rough_scene(kind, order, seed, earth_pressure=earth_pressure)
    core = grid.core_nodes
    volume = flow.volume
    assert volume > 10.0
    for _ in range(3):
        flow.run_one_step(0.5)
        h = grid.at_node["mass_flow__thickness"][core]
        u = grid.at_node["mass_flow__x_velocity"][core]
        v = grid.at_node["mass_flow__y_velocity"][core]
        assert np.all(np.isfinite(h)) and h.min() >= 0.0
        assert np.all(np.isfinite(u)) and np.all(np.isfinite(v))
        error = abs(flow.volume + flow.outflow_volume - volume)
        assert error <= 1e-12 * volume, error / volume
    if kind in ("closed", "looped"):
        assert flow.outflow_volume == 0.0
    else:
        assert flow.outflow_volume > 0.0
    if kind == "mixed":
        closed = grid.status_at_node == grid.BC_NODE_IS_CLOSED
        assert np.isnan(grid.at_node["mass_flow__thickness"][closed]).all()
        interior = closed & (grid.at_node["topographic__elevation"] == -9999.0)
        assert interior.sum() > 20


@pytest.mark.parametrize("earth_pressure", ["hydrostatic", "coulomb"])
def test_numba_thread_count_does_not_change_results(earth_pressure):
    """The same scene (the rough square scene with walls and NODATA nodes used
    for the transposition tests) on 1 and on 2 numba threads gives
    bit-identical fields after 1 s."""
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba was started with a single thread")
    results = []
    for threads in (1, 2):
        numba.set_num_threads(threads)
        (grid, flow), _ = _transposed_pair(
            "mixed", 2, curvature=True, earth_pressure=earth_pressure
        )
        flow.run_one_step(1.0)
        results.append(
            {
                name: grid.at_node[name].copy()
                for name in (
                    "mass_flow__thickness",
                    "mass_flow__x_velocity",
                    "mass_flow__y_velocity",
                )
            }
        )
    for name, values in results[0].items():
        np.testing.assert_array_equal(values, results[1][name], err_msg=name)


# -- frame invariance -------------------------------------------------------------


def _square_scene(
    z2, H2, u2, v2, bc, order, curvature, closed_mask=None, earth_pressure="hydrostatic"
):
    n = z2.shape[0]
    grid = RasterModelGrid((n, n), xy_spacing=1.0)
    if bc == "closed":
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    elif bc == "mixed-x":  # closed right and left
        grid.set_closed_boundaries_at_grid_edges(True, False, True, False)
    elif bc == "mixed-y":  # closed top and bottom: the transpose of mixed-x
        grid.set_closed_boundaries_at_grid_edges(False, True, False, True)
    if closed_mask is not None:
        grid.status_at_node[closed_mask.reshape(-1)] = grid.BC_NODE_IS_CLOSED
    grid.add_field("topographic__elevation", z2.reshape(-1).copy(), at="node")
    grid.add_field("mass_flow__thickness", H2.reshape(-1).copy(), at="node")
    grid.add_field("mass_flow__x_velocity", u2.reshape(-1).copy(), at="node")
    grid.add_field("mass_flow__y_velocity", v2.reshape(-1).copy(), at="node")
    flow = CoulombMixtureFlow(
        grid,
        bed_friction_angle=15.0,
        earth_pressure=earth_pressure,
        order=order,
        curvature=curvature,
    )
    return grid, flow


def _transposed_pair(bc, order, curvature, seed=3, n=24, earth_pressure="hydrostatic"):
    rng = np.random.default_rng(seed)
    i = np.arange(n)
    z = (
        smooth_noise(rng, (n, n), 2.0)
        + 0.2 * rng.standard_normal((n, n))
        - 0.1 * i[None, :]
        - 0.05 * i[:, None]
    )
    H = np.maximum(0.0, 2.0 - 0.3 * np.hypot(i[None, :] - 8, i[:, None] - 13))
    H *= 1.0 + 0.3 * rng.random((n, n))
    u = 0.5 * rng.standard_normal((n, n)) * (H > 0)
    v = 0.5 * rng.standard_normal((n, n)) * (H > 0)
    mask = None
    if bc.startswith("mixed"):
        mask = np.zeros((n, n), dtype=bool)
        mask[15:18, 4:6] = True
        z = np.where(mask, -9999.0, z)
    bc1, bc2 = ("mixed-x", "mixed-y") if mask is not None else (bc, bc)
    mask_t = None if mask is None else mask.T
    g1, f1 = _square_scene(z, H, u, v, bc1, order, curvature, mask, earth_pressure)
    g2, f2 = _square_scene(
        z.T, H.T, v.T, u.T, bc2, order, curvature, mask_t, earth_pressure
    )
    return (g1, f1), (g2, f2)


def _fields(grid):
    shape = grid.shape
    inner = (slice(1, -1), slice(1, -1))
    return [
        grid.at_node[name].reshape(shape)[inner]
        for name in (
            "mass_flow__thickness",
            "mass_flow__x_velocity",
            "mass_flow__y_velocity",
        )
    ]


@pytest.mark.parametrize("earth_pressure", ["hydrostatic", "coulomb"])
@pytest.mark.parametrize("bc", ["open", "closed", "mixed"])
@pytest.mark.parametrize("order", [1, 2])
def test_transposed_scene_is_exactly_transposed_without_curvature(
    bc, order, earth_pressure
):
    """curvature=False: swapping x and y (z.T, H.T, u <-> v, boundaries
    transposed) gives the transposed answer bit for bit after 3 s (measured:
    max difference 0.0 at both orders and with both closures; order 2 still
    flowing at ~3 m/s). The outflow volume is a sum over rows in one scene and
    over columns in the other, so it agrees to round-off, not bit for bit."""
    (g1, f1), (g2, f2) = _transposed_pair(
        bc, order, curvature=False, earth_pressure=earth_pressure
    )
    f1.run_one_step(3.0)
    f2.run_one_step(3.0)
    h1, u1, v1 = _fields(g1)
    h2, u2, v2 = _fields(g2)
    assert f1.substep_count == f2.substep_count
    np.testing.assert_array_equal(h1, h2.T)
    np.testing.assert_array_equal(u1, v2.T)
    np.testing.assert_array_equal(v1, u2.T)
    assert f1.outflow_volume == pytest.approx(f2.outflow_volume, rel=1e-14, abs=0.0)
    assert h1.max() > 1.0


@pytest.mark.parametrize("bc", ["open", "closed", "mixed"])
@pytest.mark.parametrize("order", [1, 2])
def test_transposed_scene_round_off_with_curvature(bc, order):
    """curvature=True (default): the transposed answer to round-off.

    Measured after 3 s: order 1 bit-exact; order 2 max |dH| 9e-16 m (H ~ 2 m)
    and max |du| 9e-15 m/s (|u| ~ 3 m/s). The round-off comes from the
    curvature term b_xx u^2 + 2 b_xy u v + b_yy v^2 in stage_update, summed
    x-first, so its transpose is summed in another order (DESIGN 7 asks for x
    and y contributions added as pairs). Asserted: < 1e-12 x scale.
    """
    (g1, f1), (g2, f2) = _transposed_pair(bc, order, curvature=True)
    f1.run_one_step(3.0)
    f2.run_one_step(3.0)
    h1, u1, v1 = _fields(g1)
    h2, u2, v2 = _fields(g2)
    h_scale = float(np.abs(h1).max())
    u_scale = max(float(np.abs(u1).max()), float(np.abs(v1).max()), 1.0)
    assert np.abs(h1 - h2.T).max() <= 1e-12 * h_scale
    assert np.abs(u1 - v2.T).max() <= 1e-12 * u_scale
    assert np.abs(v1 - u2.T).max() <= 1e-12 * u_scale
    assert f1.outflow_volume == pytest.approx(f2.outflow_volume, rel=1e-12, abs=1e-12)


def _runout_on_plane(theta, phi, azimuth, T=None, n=81, dx=0.5, R0=4.0, frac=2.5):
    """Runout of a cone on a plane whose fall line has the given azimuth.

    Runout = distance along the fall line, from the release centroid, that
    encloses 99 % of the volume. Each cell's volume is spread over 8 x 8
    sub-points so that the quantile is not quantised by the cell size.
    """
    grid = RasterModelGrid((n, n), xy_spacing=dx)
    d = np.array([math.cos(math.radians(azimuth)), math.sin(math.radians(azimuth))])
    if azimuth == 45.0:
        x0 = np.array([0.3, 0.3]) * (n - 1) * dx
    else:
        x0 = np.array([0.2, 0.5]) * (n - 1) * dx
    X = grid.x_of_node - x0[0]
    Y = grid.y_of_node - x0[1]
    s = X * d[0] + Y * d[1]
    z = -math.tan(math.radians(theta)) * s
    H = np.maximum(0.0, frac * math.tan(math.radians(phi)) * (R0 - np.hypot(X, Y)))
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("mass_flow__thickness", H, at="node")
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=phi, earth_pressure="hydrostatic"
    )
    centroid = float((H * s).sum() / H.sum())
    if T is None:
        flow.run_until_rest(60.0)
        assert flow.is_at_rest
    else:
        flow.run_one_step(T)
    assert flow.outflow_volume == 0.0
    h = grid.at_node["mass_flow__thickness"]
    m = 8
    offsets = ((np.arange(m) + 0.5) / m - 0.5) * dx
    ox, oy = np.meshgrid(offsets, offsets)
    wet = h > 0.0
    sub = (s[wet][:, None] + (ox.ravel() * d[0] + oy.ravel() * d[1])[None, :]).ravel()
    weight = np.repeat(h[wet], m * m)
    order = np.argsort(sub)
    cumulative = np.cumsum(weight[order]) / weight.sum()
    return float(np.interp(0.99, cumulative, sub[order])) - centroid


@pytest.mark.parametrize(
    "theta, phi, T",
    [
        pytest.param(15.0, 25.0, None, id="stops-15deg-phi25"),
        pytest.param(30.0, 20.0, 3.0, id="slides-30deg-phi20-at-3s"),
    ],
)
def test_runout_independent_of_slope_azimuth(theta, phi, T):
    """A cone (slope 2.5 tan phi, R0 = 4 m, 0.5 m cells) on a plane falling
    along x and the same on a plane falling at 45 degrees: 99 % runouts agree
    within 3 %. Measured: 14.66 vs 14.76 m (0.7 %) for the deposit on 15
    degrees; 18.47 vs 18.30 m (0.9 %) for the slide on 30 degrees at 3 s."""
    axis = _runout_on_plane(theta, phi, 0.0, T=T)
    diagonal = _runout_on_plane(theta, phi, 45.0, T=T)
    assert axis > 8.0
    assert abs(diagonal - axis) <= 0.03 * axis, (axis, diagonal)
