"""Earth pressure k_act/pass (24)/(25) and transverse Coulomb shear (30) in the
component: the Savage-Hutter cap, conservation, the hydrostatic shortcut.

Kernel-level checks (hand-computed exchanges, the Coulomb rules) are in
``tests/numerics/test_internal_stress.py``; the channel with Coulomb wall shear
in ``test_pore_pressure_and_viscosity.py``.
"""

import numpy as np
from conftest import smooth_noise
from explicit_switch import ExplicitSwitch
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb import analytic as an
from landlab_coulomb.scenes import column_collapse, savage_hutter_strip

ZETA, DELTA, PHI_INT = 20.0, 12.0, 30.0
L0, H0 = 50.0, 5.0  # half-length and centre bed-normal thickness (m)
CAP_TIMES = (2.0, 4.0, 6.0, 8.0)

# The closures of the stability study; the explicit switch is the study-only
# kernel set of benchmarks/explicit_switch.py.
CLOSURES = {
    "coulomb": {"earth_pressure": "coulomb"},
    "hydrostatic": {"earth_pressure": "hydrostatic"},
    "coulomb_explicit_switch": {"backend": ExplicitSwitch()},
}


def _cap_run(earth_pressure, spacing=1.0):
    """A parabolic cap on a 20 degree plane, uniform across a looped strip (no
    side walls), measured along the slope by its mass moments.

    Returns ``[(t, L, centroid)]``: L from the second moment (L^2 = 5 x
    variance), slope-parallel positions from the cap's initial centre.
    """
    grid, xi = savage_hutter_strip(ZETA, spacing, L0, H0, ahead=400.0)
    flow = CoulombMixtureFlow(
        grid,
        bed_friction_angle=DELTA,
        internal_friction_angle=PHI_INT,
        earth_pressure=earth_pressure,
    )
    thickness = grid.at_node["mass_flow__thickness"]
    core = grid.core_nodes
    moments = []
    for t in CAP_TIMES:
        flow.run_one_step(t - flow.time)
        w, x = thickness[core], xi[core]
        centroid = (w * x).sum() / w.sum()
        variance = (w * (x - centroid) ** 2).sum() / w.sum()
        moments.append((t, float(np.sqrt(5.0 * variance)), float(centroid)))
    assert flow.unsettled_projection_count == 0
    return moments


def test_savage_hutter_cap_spreads_under_k_act():
    """Dry Coulomb cap (kappa = mu = 0): zeta = 20, delta = 12, phi_int = 30
    deg, so k_act = 0.427 from (24); L0 = 50 m, H0 = 5 m, which satisfies
    tan(zeta) - tan(delta) = 0.151 > 2 K H0 / L0 = 0.085. Order 2, 1 m cells
    along the slope, L(t) and the centroid against the closed form at 2-8 s.

    Measured (1 m cells): L within +0.17, +0.52, +0.89, +1.10 % at 2, 4, 6,
    8 s (0.5 m cells: +0.15 ... +0.93 %; 2 m: +0.22 ... +1.27 %); centroid
    -0.62 to -0.75 % (0.5 m: -0.33 to -0.87 %; 2 m: -0.33 to -0.55 %). Before
    the steep-terrain changes (friction from g cos^2, g_0 at fronts, the bed
    metric; docs/theory.md) the centroid was -1.5 to -2.0 % at every
    resolution, the closure's difference from Savage-Hutter. Bounds: 2 % and
    1 %. Hydrostatic earth pressure (k = 1) spreads like the k = 1 cap
    instead: L 33 % beyond the k_act solution at 8 s, which this test would
    reject.
    """
    k_act, _ = an.earth_pressure_coefficients(PHI_INT, DELTA)
    assert an.savage_hutter_cap_validity(L0, H0, ZETA, DELTA, k_act)
    args = (L0, H0, ZETA, DELTA, k_act)
    for t, half_length, centroid in _cap_run("coulomb"):
        exact_length = float(an.savage_hutter_cap_half_length(t, *args))
        exact_centroid = float(an.savage_hutter_cap_centroid(t, *args))
        assert abs(half_length / exact_length - 1.0) < 0.02, (t, half_length)
        assert abs(centroid / exact_centroid - 1.0) < 0.01, (t, centroid)
    t, half_length, _ = _cap_run("hydrostatic")[-1]
    assert half_length / float(an.savage_hutter_cap_half_length(t, *args)) > 1.2


def _mound(earth_pressure, internal_friction_angle, boundaries, seed=5, n=26):
    """A random mound with random velocities on a smooth random bed, with a
    pore-pressure field, viscosity and drainage: every term switched on."""
    rng = np.random.default_rng(seed)
    grid = RasterModelGrid((n, n), xy_spacing=1.0)
    if boundaries == "looped":
        grid.set_looped_boundaries(True, True)
        z = np.zeros(n * n)
    else:
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
        z = smooth_noise(rng, (n, n), 1.5).reshape(-1) - 0.2 * grid.x_of_node
    r = np.hypot(grid.x_of_node - 11.0, grid.y_of_node - 12.5)
    H = np.maximum(0.0, 3.0 - 0.05 * r**2) * (1.0 + 0.2 * rng.random(n * n))
    if boundaries == "looped":
        H2 = H.reshape(n, n)
        H2[0, :], H2[-1, :] = H2[-2, :], H2[1, :]
        H2[:, 0], H2[:, -1] = H2[:, -2], H2[:, 1]
    wet = H > 0
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field("mass_flow__thickness", H, at="node")
    for name in ("mass_flow__x_velocity", "mass_flow__y_velocity"):
        speed = np.where(wet, rng.normal(0.0, 1.0, n * n), 0.0)
        grid.add_field(name, speed, at="node")
    flow = CoulombMixtureFlow(
        grid,
        bed_friction_angle=0.0 if boundaries == "looped" else 15.0,
        internal_friction_angle=internal_friction_angle,
        earth_pressure=earth_pressure,
        pore_pressure_ratio=0.3,
        fluid_viscosity=0.0 if boundaries == "looped" else 5.0,
        hydraulic_diffusivity=0.0 if boundaries == "looped" else 0.01,
        closed_boundaries="rough",
    )
    return grid, flow


def test_phi_int_zero_is_the_hydrostatic_shortcut():
    """The hydrostatic option skips the internal-stress projection. With
    phi_int = 0, (25) gives k_act = k_pass = 1 and
    sin(phi_int) = 0, so the full Coulomb path must give the same answer bit
    for bit (walls, pore pressure, drainage, viscosity, curvature on)."""
    fields = []
    for earth_pressure in ("hydrostatic", "coulomb"):
        grid, flow = _mound(earth_pressure, 0.0, "closed")
        flow.run_one_step(2.0)
        fields.append({name: grid.at_node[name].copy() for name in grid.at_node})
    assert fields[0].keys() == fields[1].keys()
    for name, values in fields[0].items():
        np.testing.assert_array_equal(values, fields[1][name], err_msg=name)
    # The comparison means something: phi_int = 35 deg changes the answer.
    grid, flow = _mound("coulomb", 35.0, "closed")
    flow.run_one_step(2.0)
    thickness = fields[1]["mass_flow__thickness"]
    assert np.abs(grid.at_node["mass_flow__thickness"] - thickness).max() > 1e-3


def test_internal_stresses_do_not_add_energy():
    """Frictionless bed, flat looped domain: without basal friction, the
    energy sum(H |u|^2 / 2 + g H^2 / 2) never rises from one call to the next
    with earth pressure and transverse shear on (phi_int = 35 deg), and it
    falls faster than with k = 1. Measured over 2 s: -36 % (coulomb) vs
    -26 % (hydrostatic, numerical dissipation only). Momentum conservation is
    checked where no cell is dry, below, and on the kernel."""
    losses = {}
    for earth_pressure in ("hydrostatic", "coulomb"):
        grid, flow = _mound(earth_pressure, 35.0, "looped")
        core = grid.core_nodes
        H = grid.at_node["mass_flow__thickness"]
        u = grid.at_node["mass_flow__x_velocity"]
        v = grid.at_node["mass_flow__y_velocity"]

        def energy(H=H, u=u, v=v, core=core):
            kinetic = 0.5 * H * (u**2 + v**2)
            return float((kinetic + 0.5 * 9.80665 * H**2)[core].sum())

        energies = [energy()]
        for _ in range(8):
            flow.run_one_step(0.25)
            energies.append(energy())
        assert np.all(np.diff(energies) <= 1e-12 * energies[0]), earth_pressure
        losses[earth_pressure] = 1.0 - energies[-1] / energies[0]
    assert losses["coulomb"] > losses["hydrostatic"] > 0.0


def _column_collapse(cells_per_width, closure, max_time):
    """A 1 m x 1 m dry column (phi_int = 40, phi_bed = 30 deg) against a closed
    wall on flat ground, uniform across a looped strip, 4 m of run. Returns
    ``(at_rest, max_thickness, runout_99, far_end)`` of the core row: the
    runout is the distance from the wall face below which 99 % of the volume
    lies, ``far_end`` the thickness beside the far wall."""
    dx = 1.0 / cells_per_width
    grid = column_collapse(cells_per_width)
    thickness = grid.at_node["mass_flow__thickness"]
    flow = CoulombMixtureFlow(
        grid,
        internal_friction_angle=40.0,
        bed_friction_angle=30.0,
        closed_boundaries="rough",
        **CLOSURES[closure],
    )
    flow.run_until_rest(max_time)
    assert flow.unsettled_projection_count == 0
    h = thickness.reshape(grid.shape)[1, 1:-1]
    cumulative = np.cumsum(h)
    target = 0.99 * cumulative[-1]
    j = int(np.searchsorted(cumulative, target))
    before = cumulative[j - 1] if j > 0 else 0.0
    runout = (j + (target - before) / h[j]) * dx
    return flow.is_at_rest, float(h.max()), float(runout), float(h[-1])


def test_column_collapse_converges_under_refinement():
    """Issue item 5: a column of aspect ratio 1 (phi_int = 40, phi_bed = 30
    deg, k_act = 0.82, k_pass = 4.0) at L0/8, L0/16, L0/32, L0/64 comes to
    rest each time, and the deposit's maximum thickness and 99 % runout
    converge: each change between successive resolutions is smaller than the
    one before. Measured: rest at 0.85-0.95 s; max H 0.9778, 0.9734, 0.9771,
    0.9800 m (changes 4.5, 3.7, 2.9 mm); runout 2.281, 2.477, 2.603,
    2.677 m (changes 0.196, 0.126, 0.074 m). The study with the explicit switch
    and k = 1 is docs/earth_pressure_stability.md.
    """
    results = [_column_collapse(n, "coulomb", 5.0) for n in (8, 16, 32, 64)]
    assert all(at_rest and far_end == 0.0 for at_rest, _, _, far_end in results)
    for column in (1, 2):
        values = np.array([r[column] for r in results])
        changes = np.abs(np.diff(values))
        assert np.all(np.diff(changes) < 0.0), (column, values)
    assert 0.95 < results[-1][1] <= 1.0  # the top of the column stays


def test_explicit_switch_does_not_stop():
    """The explicit sign switch on the same column (L0/16) is still moving
    after 5 s, has reached the far wall 4 m away and is thinner than 0.5 m
    everywhere: it chatters and spreads like a fluid (measured: max H 0.24 m;
    docs/earth_pressure_stability.md), where the projection stops in 0.9 s."""
    at_rest, max_thickness, _, far_end = _column_collapse(
        16, "coulomb_explicit_switch", 5.0
    )
    assert not at_rest
    assert max_thickness < 0.5 and far_end > 0.0


def test_internal_friction_angle_as_a_node_array():
    """phi_int as a node array: a uniform array gives the float's answer bit
    for bit, and a field that varies in space (30 deg on one half, 40 deg on
    the other) changes it."""
    results = []
    for angle in ("float", "uniform", "varying"):
        grid, _ = _mound("hydrostatic", 0.0, "closed")
        if angle == "float":
            phi = 35.0
        elif angle == "uniform":
            phi = np.full(grid.number_of_nodes, 35.0)
        else:
            phi = np.where(grid.x_of_node < 13.0, 30.0, 40.0)
        flow = CoulombMixtureFlow(
            grid, bed_friction_angle=15.0, internal_friction_angle=phi
        )
        flow.run_one_step(1.0)
        results.append(grid.at_node["mass_flow__thickness"].copy())
    np.testing.assert_array_equal(results[0], results[1])
    assert np.abs(results[2] - results[0]).max() > 1e-4


def test_internal_stresses_conserve_momentum_in_the_component():
    """Frictionless bed, flat looped domain, a mound on a 0.5 m layer so that
    no cell is dry (the thin-layer rules at wet-dry margins are not momentum
    conservative): with earth pressure and transverse shear (phi_int = 35 deg)
    the total momentum sum(H u) is conserved to round-off over 1 s. Measured:
    |change| = 2e-17 of sum(H |u|) = 700 m2/s (bound 1e-12)."""
    n = 26
    rng = np.random.default_rng(5)
    grid = RasterModelGrid((n, n), xy_spacing=1.0)
    grid.set_looped_boundaries(True, True)
    grid.add_zeros("topographic__elevation", at="node")
    r = np.hypot(grid.x_of_node - 11.0, grid.y_of_node - 12.5)
    fields = {
        "mass_flow__thickness": 0.5 + np.maximum(0.0, 3.0 - 0.05 * r**2),
        "mass_flow__x_velocity": rng.normal(0.0, 1.0, n * n),
        "mass_flow__y_velocity": rng.normal(0.0, 1.0, n * n),
    }
    for name, values in fields.items():
        a = values.reshape(n, n)  # looped nodes copy their twins
        a[0, :], a[-1, :] = a[-2, :], a[1, :]
        a[:, 0], a[:, -1] = a[:, -2], a[:, 1]
        grid.add_field(name, values, at="node")
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=0.0, internal_friction_angle=35.0
    )
    core = grid.core_nodes
    H, u, v = (grid.at_node[name] for name in fields)

    def momentum():
        return np.array([(H * u)[core].sum(), (H * v)[core].sum()])

    start = momentum()
    scale = float((H * np.hypot(u, v))[core].sum())
    flow.run_one_step(1.0)
    assert np.abs(momentum() - start).max() < 1e-12 * scale
    assert flow.grid.at_node["mass_flow__max_speed"].max() > 1.0
