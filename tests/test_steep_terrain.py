"""Steep terrain (the steep-terrain issue): free-slip closed walls.

The cap (L0 = 50 m, H0 = 5 m bed-normal, released from rest) is measured by
its mass moments: L from the second moment (L^2 = 5 x variance), the centroid
from the first, at 8 s.
"""

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb import analytic as an
from landlab_coulomb.scenes import savage_hutter_band, savage_hutter_strip

L0, H0, T_END = 50.0, 5.0, 8.0


def _moments(thickness, xi):
    centroid = (thickness * xi).sum() / thickness.sum()
    variance = (thickness * (xi - centroid) ** 2).sum() / thickness.sum()
    return float(np.sqrt(5.0 * variance)), float(centroid)


def _run_cap(grid, delta, phi_int, closure, **kw):
    """Run the cap on ``grid`` for 8 s; every projection must settle."""
    flow = CoulombMixtureFlow(
        grid,
        bed_friction_angle=delta,
        internal_friction_angle=phi_int,
        earth_pressure=closure,
        **kw,
    )
    flow.run_one_step(T_END)
    assert flow.unsettled_projection_count == 0


def cap_on_strip(zeta, delta, phi_int, closure, edges="looped", spacing=1.0, **kw):
    """The cap on a one-row strip along the fall line (azimuth 0), uniform
    across: looped across (``edges="looped"``) or between closed edges
    (``"closed"``). Returns ``(L, centroid)`` at 8 s, slope-parallel (m)."""
    grid, xi = savage_hutter_strip(zeta, spacing, L0, H0, T_END, edges=edges)
    _run_cap(grid, delta, phi_int, closure, **kw)
    core = grid.core_nodes
    return _moments(grid.at_node["mass_flow__thickness"][core], xi[core])


def cap_on_band(zeta, delta, phi_int, closure, azimuth, spacing=2.0, strip=4.0, **kw):
    """The cap on a band 90 m wide on a plane whose fall line is at
    ``azimuth`` to the grid (:func:`landlab_coulomb.scenes.savage_hutter_band`):
    ``(L, centroid)`` at 8 s, slope-parallel (m), of the cells within
    ``strip`` of the band's centre line."""
    grid, along, across = savage_hutter_band(
        zeta, azimuth, spacing=spacing, length=L0, thickness=H0, duration=T_END
    )
    _run_cap(grid, delta, phi_int, closure, **kw)
    thickness = grid.at_node["mass_flow__thickness"]
    middle = (np.abs(across) <= strip) & (thickness > 0.0)
    return _moments(thickness[middle], along[middle])


def _relative_to_cap(length, centroid, zeta, delta, phi_int, closure):
    """``(L, centroid)`` relative to the Savage-Hutter closed form with K =
    k_act (Coulomb) or 1 (hydrostatic), minus 1."""
    k = 1.0
    if closure == "coulomb":
        k = an.earth_pressure_coefficients(phi_int, delta)[0]
    args = (T_END, L0, H0, zeta, delta, k)
    return (
        length / float(an.savage_hutter_cap_half_length(*args)) - 1.0,
        centroid / float(an.savage_hutter_cap_centroid(*args)) - 1.0,
    )


def _cap_errors(zeta, delta, phi_int, closure, spacing=1.0):
    """(L, centroid) of the cap at 8 s relative to the Savage-Hutter closed
    form with K = k_act (Coulomb) or 1 (hydrostatic), minus 1."""
    length, centroid = cap_on_strip(zeta, delta, phi_int, closure, spacing=spacing)
    return _relative_to_cap(length, centroid, zeta, delta, phi_int, closure)


@pytest.mark.parametrize(("zeta", "spacing"), [(35.0, 1.0), (45.0, 0.5)])
def test_frictionless_cap_on_a_steep_slope(zeta, spacing):
    """Item 1: the frictionless cap (phi_int = 30, k_act = 1/3) on 35 and 45
    degree slopes, Coulomb closure. The deviatoric force now moves the velocity
    through the inverse bed metric (docs/decisions/earth-pressure-metric.md);
    before, it was 1/cos^2 too strong along the fall line: L -21.8 % (35) and
    -20.6 % (45) at 8 s with 1 m cells. Measured now: +2.88 % at 35 (1 m
    cells), +2.52 % at 45 (0.5 m; +3.60 % at 1 m, falling at first order);
    centroid -0.21 % and +0.05 %. Bounds: 3 % and 1 %."""
    length, centroid = _cap_errors(zeta, 0.0, 30.0, "coulomb", spacing)
    assert abs(length) < 0.03
    assert abs(centroid) < 0.01


@pytest.mark.parametrize(
    ("zeta", "bound"), [(35.0, 0.045), (45.0, 0.06)], ids=["35deg", "45deg"]
)
def test_frictionless_cap_at_30_degrees_to_the_grid(zeta, bound):
    """The transverse shear (30) resists only the fall-line frame's shear: the
    frictionless cap band (phi_int = 30, Coulomb) whose fall line is at 30
    degrees to the grid spreads as one along it. Before, the shear resisted
    the grid shear rate du/dy = dv/dx = (eps_ss - eps_nn) sin(a) cos(a) of
    the along-slope extension (docs/decisions/earth-pressure-metric.md).

    Measured at 2 m cells (90 m band, L of the +-4 m middle strip at 8 s),
    azimuth 30 against 0: 35 deg, +0.36 % against +3.66 % (grid-frame shear:
    -3.64 %); 45 deg, +4.14 % against +6.23 % (grid frame: -0.04 %). The
    target never lies beyond the trial strain (so that the shear stays
    dissipative), which keeps about half of the grid frame's difference: the
    azimuths are 3.3 and 2.1 % apart, against 7.3 and 6.3 %. At 2 m the
    along-grid cap itself is +4.27 % (35) and +5.47 % (45) long on the
    looped strip, falling at first order to the 3 % of
    test_frictionless_cap_on_a_steep_slope at 1 and 0.5 m cells; the bounds
    are 4.5 % and 6 %, and the azimuths within 3.5 %."""
    case = (zeta, 0.0, 30.0, "coulomb")
    errors = {
        azimuth: _relative_to_cap(*cap_on_band(*case, azimuth), *case)
        for azimuth in (0.0, 30.0)
    }
    length, centroid = errors[30.0]
    assert abs(length) < bound
    assert abs(centroid) < 0.005
    assert abs(length - errors[0.0][0]) < 0.035


@pytest.mark.parametrize("closure", ["coulomb", "hydrostatic"])
def test_cap_with_friction_at_35_degrees(closure):
    """Item 2: the 35/20 deg cap (phi_int = 35; k_act = 0.520) with both
    closures. Friction sees g cos^2(theta), not g_0, whose grad(H) loaded the
    bed with the lateral pressure (docs/decisions/friction-normal-stress.md):
    the hydrostatic cap spread as if K = 1.30, L +9.11 % at 8 s. Measured now
    (1 m cells): L +1.38 % (Coulomb), +1.05 % (hydrostatic); centroid -0.32 %
    and -0.36 %. Bounds: 2 % and 1 %."""
    length, centroid = _cap_errors(35.0, 20.0, 35.0, closure)
    assert abs(length) < 0.02
    assert abs(centroid) < 0.01


def test_closed_strip_moves_like_a_looped_strip():
    """Item 4: closed nodes are free-slip walls for the transverse shear by
    default, so the 20/12 deg cap (phi_int = 30) in a one-row strip between
    closed edges moves as in the looped strip; ``closed_boundaries="rough"``
    keeps the rough walls, which hold it (before: the closed strip was
    frozen by wall shear)."""
    looped = cap_on_strip(20.0, 12.0, 30.0, "coulomb")
    closed = cap_on_strip(20.0, 12.0, 30.0, "coulomb", edges="closed")
    np.testing.assert_allclose(closed, looped, rtol=1e-3)
    _, rough = cap_on_strip(
        20.0, 12.0, 30.0, "coulomb", edges="closed", closed_boundaries="rough"
    )
    assert rough < 0.1 * looped[1]


def test_closed_boundaries_is_validated():
    grid = RasterModelGrid((3, 4))
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("mass_flow__thickness", at="node")
    with pytest.raises(ValueError, match="closed_boundaries"):
        CoulombMixtureFlow(grid, closed_boundaries="sticky")


@pytest.mark.parametrize("film", [0.0, 1e-6, 1e-5, 1e-3])
def test_cliff_beside_a_film_stands_as_on_dry_ground(film):
    """Item 4 (a cliff depends on dry_thickness): a 0.5 m cliff with phi_bed =
    45 (H / dx = 0.5 <= 2 tan(phi)) stands on dry ground and beside a film of
    any thickness. The issue measured a slump to 0.457 m beside a 10 um film
    on the landed solver; on this code it no longer reproduces (tried films of
    1e-6 to 1e-4 m, cells of 1 and 0.3 m, both closures and orders), so this
    guards it."""
    grid = RasterModelGrid((3, 12), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    core = grid.core_nodes
    h[core] = np.where(grid.x_of_node[core] < 5.5, 0.5, film)
    before = h.copy()
    CoulombMixtureFlow(
        grid, bed_friction_angle=45.0, earth_pressure="hydrostatic"
    ).run_one_step(2.0)
    cliff = core[grid.x_of_node[core] < 5.5]
    assert np.array_equal(h[cliff], before[cliff])
