"""Each derived quantity that has a single definition in the package, against an
independent hand computation (mostly on a 30 degree plane: tan^2 = 1/3,
cos^2 = 3/4, sin = 1/2)."""

import math

import numpy as np
import pytest

from landlab_coulomb.analytic import basal_pore_pressure_ratio
from landlab_coulomb.fv.riemann import cfl_rate
from landlab_coulomb.physics.coulomb_friction import effective_friction_coefficient
from landlab_coulomb.physics.earth_pressure import (
    face_solid_pressure,
    mixture_lateral_stress_coefficient,
    normal_force_bounds,
    solid_pressure,
)
from landlab_coulomb.physics.gravity import (
    hydrostatic_pressure,
    normal_gravity,
    reconstruction_correction,
    static_normal_stress,
)
from landlab_coulomb.physics.kinematics import along_bed_speed
from landlab_coulomb.physics.pore_pressure import (
    age_at_deficit,
    aged,
    clipped_pore_pressure,
    deficit_at_age,
    mixed_age,
    pore_pressure_ratio,
    ratio_at_age,
    settle_drainage,
)
from landlab_coulomb.physics.transverse_shear import shear_force_bound
from landlab_coulomb.raster.bed_geometry import cos_slope
from landlab_coulomb.raster.neighbours import (
    CLOSED,
    CORE,
    GHOST,
    OPEN,
    carries_flow,
    flow_neighbour,
    has_bed,
    is_wet,
)

G = 9.80665
TAN30 = 1.0 / math.sqrt(3.0)
COS30 = math.sqrt(3.0) / 2.0
# A 30 degree slope split between x and y (azimuth 40 degrees).
SLOPE_X = TAN30 * math.cos(math.radians(40.0))
SLOPE_Y = TAN30 * math.sin(math.radians(40.0))


# -- physics.gravity ---------------------------------------------------------------


def test_normal_gravity():
    """A layer parallel to a 30 degree bed: grad(b) . grad(eta) = tan^2 = 1/3, so
    g_0 = g / (4/3) = g cos^2(30) = 0.75 g, whatever the azimuth. A free surface
    tilted against the bed (-0.8) floors the denominator 0.2 at 0.5: g_0 = 2 g."""
    slope2 = 1.0 / 3.0
    assert normal_gravity(G, slope2, 0.0, slope2, 0.5) == pytest.approx(
        0.75 * G, rel=1e-15
    )
    assert normal_gravity(G, SLOPE_X**2, SLOPE_Y**2, slope2, 0.5) == pytest.approx(
        0.75 * G, rel=1e-14
    )
    assert normal_gravity(G, 0.0, 0.0, 0.0, 0.5) == G
    assert normal_gravity(G, -0.5, -0.3, 0.0, 0.5) == pytest.approx(2.0 * G, rel=1e-15)


@pytest.mark.parametrize("thinning", [0.0, 0.01, 0.1, 1.0, 10.0, 1e3])
@pytest.mark.parametrize("azimuth", [0.0, 40.0])
def test_normal_gravity_gives_savage_hutter_down_the_fall_line(thinning, azimuth):
    """A layer on a 30 degree plane that thins down the fall line, dH/ds = -q
    along the downhill direction s: -g_0 H grad(eta) . s is Savage and Hutter's
    g c^2 (tan + c^2 q) per unit H at any q (it is g c^2 tan - g c^4 dH/ds),
    and g_0 lies in [g c^4, g c^2]; 1 / (1 + grad(b) . grad(eta)) alone would
    give 14.6 instead of 59.4 m/s2 at q = 10."""
    c2 = 0.75
    cos_a, sin_a = math.cos(math.radians(azimuth)), math.sin(math.radians(azimuth))
    bed = np.array([-TAN30 * cos_a, -TAN30 * sin_a])
    eta = bed + thinning * np.array([-cos_a, -sin_a])
    tilt = bed * eta
    g0 = normal_gravity(G, tilt[0], tilt[1], TAN30**2, 0.5)
    downhill = np.array([cos_a, sin_a])
    force = -g0 * eta @ downhill
    assert force == pytest.approx(G * c2 * (TAN30 + c2 * thinning), rel=1e-13)
    assert c2 * c2 * G * (1 - 1e-15) <= g0 <= c2 * G * (1 + 1e-15)


def test_static_normal_stress():
    """sigma_0 = rho g_0 H: 2 m on the 30 degree plane, rho = 2000:
    2000 * 0.75 * 9.80665 * 2 = 29419.95 Pa; element by element on arrays."""
    g0 = 0.75 * G
    assert static_normal_stress(2000.0, g0, 2.0) == pytest.approx(29419.95, rel=1e-15)
    np.testing.assert_allclose(
        static_normal_stress(2000.0, g0, np.array([0.0, 1.0, 2.0])),
        [0.0, 14709.975, 29419.95],
        rtol=1e-15,
    )


def test_hydrostatic_pressure():
    """g_0 H^2 / 2: 2 m on the 30 degree plane, 0.75 g * 4 / 2 = 1.5 g; 0 when dry."""
    assert hydrostatic_pressure(0.75 * G, 2.0) == pytest.approx(1.5 * G, rel=1e-15)
    assert hydrostatic_pressure(10.0, 3.0) == 45.0
    assert hydrostatic_pressure(G, 0.0) == 0.0


def test_reconstruction_correction():
    """(g_cell H^2 - g_face H*^2) / 2. A still 2 m cell facing a bed step of
    0.5 m (H* = 1.5), one g: g (4 - 2.25) / 2 = 0.875 g. With g_cell = 10 and
    g_face = 9: (40 - 20.25) / 2 = 9.875. No step and one g: 0."""
    assert reconstruction_correction(G, 2.0, G, 1.5) == pytest.approx(
        0.875 * G, rel=1e-15
    )
    assert reconstruction_correction(10.0, 2.0, 9.0, 1.5) == pytest.approx(
        9.875, rel=1e-15
    )
    assert reconstruction_correction(G, 1.3, G, 1.3) == 0.0


# -- physics.earth_pressure --------------------------------------------------------


def test_solid_pressure():
    """P = (1 - lambda) g_0 H^2 / 2: 2 m on the 30 degree plane with lambda =
    0.25: 0.75 * 0.75 g * 4 / 2 = 1.125 g; liquefied (lambda = 1): 0."""
    assert solid_pressure(2.0, 0.25, 0.75 * G) == pytest.approx(1.125 * G, rel=1e-15)
    assert solid_pressure(2.0, 0.0, 10.0) == 20.0
    assert solid_pressure(2.0, 1.0, 10.0) == 0.0


def test_face_solid_pressure():
    """Harmonic mean 2 a b / (a + b): (20, 5) -> 200 / 25 = 8, below twice the
    thinner side (10); (4, 4) -> 4; a dry side gives 0, and so do two."""
    assert face_solid_pressure(20.0, 5.0) == pytest.approx(8.0, rel=1e-15)
    assert face_solid_pressure(5.0, 20.0) == pytest.approx(8.0, rel=1e-15)
    assert face_solid_pressure(4.0, 4.0) == pytest.approx(4.0, rel=1e-15)
    assert face_solid_pressure(0.0, 7.0) == 0.0
    assert face_solid_pressure(0.0, 0.0) == 0.0


def test_normal_force_bounds():
    """(explicit, lower, upper) of the deviatoric force, P = 20.
    k_act = 0.5, k_pass = 3: nothing explicit, [(0.5 - 1) 20, (3 - 1) 20] =
    [-10, 40]. k_act = 1.2 > 1: (1.2 - 1) 20 = 4 applied explicitly and the rest
    [0, (3 - 1.2) 20] = [0, 36] projected. Hydrostatic (k = 1): all zero."""
    explicit, lower, upper = normal_force_bounds(20.0, 0.5, 3.0)
    assert explicit == 0.0
    assert lower == pytest.approx(-10.0, rel=1e-15)
    assert upper == pytest.approx(40.0, rel=1e-15)
    explicit, lower, upper = normal_force_bounds(20.0, 1.2, 3.0)
    assert explicit == pytest.approx(4.0, rel=1e-14)
    assert lower == 0.0
    assert upper == pytest.approx(36.0, rel=1e-14)
    assert normal_force_bounds(20.0, 1.0, 1.0) == (0.0, 0.0, 0.0)


def test_mixture_lateral_stress_coefficient():
    """k_eff = 1 + (k - 1)(1 - lambda): k = 2.5, lambda = 0.2: 1 + 1.5 * 0.8 =
    2.2; dry solid (lambda = 0): k; liquefied (lambda = 1): 1, the fluid's."""
    assert mixture_lateral_stress_coefficient(2.5, 0.2) == pytest.approx(2.2, rel=1e-15)
    assert mixture_lateral_stress_coefficient(0.4, 0.0) == pytest.approx(0.4, rel=1e-15)
    assert mixture_lateral_stress_coefficient(3.0, 1.0) == 1.0


# -- physics.transverse_shear ------------------------------------------------------


def test_shear_force_bound():
    """|T| <= sin(phi_int) cos(theta) (P + F): phi_int = theta = 30 degrees,
    P = 20, F = -4: 0.5 * (sqrt(3)/2) * 16 = 4 sqrt(3); a face pulled below
    zero total pressure (F = -30) carries no shear."""
    assert shear_force_bound(0.5, COS30, 20.0, -4.0) == pytest.approx(
        4.0 * math.sqrt(3.0), rel=1e-15
    )
    assert shear_force_bound(0.5, COS30, 20.0, -30.0) == 0.0
    assert shear_force_bound(0.0, 1.0, 20.0, 0.0) == 0.0


# -- physics.pore_pressure ---------------------------------------------------------


def test_pore_pressure_ratio():
    """lambda = p_bed / sigma_0 in [0, 1] from the transported scalars.

    Pressure mode, 2 m on the 30 degree plane (sigma_0 = 29419.95 Pa):
    14709.975 Pa is lambda = 0.5. Ratio mode: the scalar itself, clipped to
    [0, 1]. With a drainage age s = 1/16 (xi = 1/(2 sqrt(s)) = 2) the ratio is
    scaled by 1 - 2 (erfc(2) - erfc(6)) (the later terms are below 1e-40), by
    the first term too; at s = 4 (xi = 1/4) the first term is fully drained and
    the series is its first eigenfunction, 4/pi exp(-pi^2) (the next is
    exp(-9 pi^2) smaller). No scalar: 0."""
    thickness = np.full((1, 2), 2.0)
    g0 = 0.75 * G
    pressure = np.array([[[14709.975, 0.0]]])
    assert pore_pressure_ratio(
        pressure, 0, 0, thickness, g0, True, 2000.0, False
    ) == pytest.approx(0.5, rel=1e-15)
    ratio = np.array([[[0.3, 1.4]]])
    assert pore_pressure_ratio(ratio, 0, 0, thickness, g0, False, 2000.0, False) == 0.3
    assert pore_pressure_ratio(ratio, 0, 1, thickness, g0, False, 2000.0, False) == 1.0
    negative = np.array([[[-0.2]]])
    assert (
        pore_pressure_ratio(negative, 0, 0, thickness, g0, False, 2000.0, False) == 0.0
    )
    young = np.array([[[0.3]], [[1.0 / 16.0]]])
    drained = 1.0 - 2.0 * (math.erfc(2.0) - math.erfc(6.0))
    for first_term in (False, True):
        assert pore_pressure_ratio(
            young, 0, 0, thickness, g0, False, 2000.0, first_term
        ) == pytest.approx(0.3 * drained, rel=1e-14)
    old = np.array([[[0.3]], [[4.0]]])
    assert pore_pressure_ratio(
        old, 0, 0, thickness, g0, False, 2000.0, False
    ) == pytest.approx(0.3 * 4.0 / math.pi * math.exp(-(math.pi**2)), rel=1e-12)
    assert pore_pressure_ratio(old, 0, 0, thickness, g0, False, 2000.0, True) == 0.0
    none = np.zeros((0, 1, 2))
    assert pore_pressure_ratio(none, 0, 0, thickness, g0, True, 2000.0, False) == 0.0


def test_clipped_pore_pressure():
    """Between atmospheric (0) and liquefaction: sigma_0 = rho g_0 H =
    29419.95 Pa for 2 m on the 30 degree plane (pressure mode), 1 for the ratio;
    returns (value, 1 if clipped else 0)."""
    g0 = 0.75 * G
    limit, clipped = clipped_pore_pressure(3.0e4, g0, 2.0, True, 2000.0)
    assert limit == pytest.approx(29419.95, rel=1e-15) and clipped == 1
    assert clipped_pore_pressure(1.0e4, g0, 2.0, True, 2000.0) == (1.0e4, 0)
    assert clipped_pore_pressure(-5.0, g0, 2.0, True, 2000.0) == (0.0, 1)
    assert clipped_pore_pressure(1.2, g0, 2.0, False, 2000.0) == (1.0, 1)
    assert clipped_pore_pressure(0.7, g0, 2.0, False, 2000.0) == (0.7, 0)


def test_aged():
    """s + D dt / h^2 with h the bed-normal thickness: 0.4 m of vertical
    thickness on the 30 degree plane is h = 0.2 sqrt(3), h^2 = 0.12; D = 1e-3,
    dt = 6: 0.1 + 0.006 / 0.12 = 0.15."""
    h = 0.4 * COS30
    assert aged(0.1, 1e-3, 6.0, h) == pytest.approx(0.15, rel=1e-14)
    assert aged(0.1, 0.0, 6.0, h) == 0.1


@pytest.mark.parametrize("first_term", [False, True])
def test_deficit_at_age(first_term):
    """1 - r of (63) without cancellation: 2 (erfc(xi) - erfc(3 xi)) by hand
    where r rounds to 1 (xi = 8, 20: 1 - ratio_at_age is 0), 1 - r where it
    does not; 0 at age 0, 1 (first term) below xi = 0.5."""
    for xi in (8.0, 20.0):
        age = 0.25 / xi**2
        by_hand = 2.0 * (math.erfc(xi) - (0.0 if first_term else math.erfc(3 * xi)))
        assert deficit_at_age(age, first_term) == pytest.approx(by_hand, rel=1e-14)
        assert 1.0 - ratio_at_age(age, first_term) == 0.0
    for age in (0.05, 0.5):
        assert deficit_at_age(age, first_term) == pytest.approx(
            1.0 - ratio_at_age(age, first_term), rel=1e-14
        )
    assert deficit_at_age(0.0, first_term) == 0.0
    assert deficit_at_age(4.0, True) == 1.0


@pytest.mark.parametrize("first_term", [False, True])
def test_age_at_deficit_inverts_63(first_term):
    """The age back from the deficit of (63), from analytic (the erfc series,
    independent of the kernels) where 1 - r is well above round-off, and round
    trips through deficit_at_age down to xi = 21 (deficit 1e-193); with or
    without a guess. Measured: <= 2.2e-16 relative from the kernels' deficit,
    <= 6e-14 from the analytic one (its own round-off)."""
    h, d = 1.0, 1.0
    for xi in (0.6, 1.0, 2.0, 3.0):
        t = h**2 / (4.0 * d * xi**2)
        if first_term:
            deficit = 2.0 * math.erfc(xi)
        else:
            deficit = 1.0 - float(basal_pore_pressure_ratio(h, t, d))
        age = d * t / h**2
        assert age_at_deficit(deficit, first_term, 0.0) == pytest.approx(age, rel=1e-12)
    ages = np.geomspace(0.25 / 21.0**2, 0.99 if first_term else 2.0, 200)
    for age in ages:
        deficit = deficit_at_age(age, first_term)
        for guess in (0.0, 0.9 * age, 1.1 * age, 1e4):
            back = age_at_deficit(deficit, first_term, guess)
            assert back == pytest.approx(age, rel=1e-13), (age, guess)
    # First term: the gap between 1 - 2 erfc(0.5) and 0 gives xi = 0.5.
    assert age_at_deficit(0.97, True, 0.0) == 1.0


def test_mixed_age_single_parcel_keeps_its_age():
    """A single parcel's age, whose deficit is the transported one to
    round-off, is kept bit for bit, however small its deficit (xi = 500: it
    underflows, and the age is all there is)."""
    for age in (1e-6, 1e-3, 0.02, 0.3, 3.0, 40.0):
        deficit = deficit_at_age(age, False)
        for fraction in (deficit, deficit * (1.0 + 4e-16), deficit * (1.0 - 4e-16)):
            assert mixed_age(age, fraction, False) == age


def test_mixed_age_follows_the_deficit():
    """Two parcels mixed by mass: 0.999 of a young body (xi = 5, deficit
    3e-12) and 0.001 of a drained film (age 1e4, deficit 1). The mass-averaged
    age, 10, would drain the body; the age of the mixed deficit (1e-3 + 3e-12,
    xi = 2.46, age 0.041) is the one returned. Two parcels both too young for
    a representable deficit (xi = 40, 50) keep the mass-averaged age."""
    body, film = 0.25 / 25.0, 1e4
    fraction = 0.999 * deficit_at_age(body, False) + 0.001 * deficit_at_age(film, False)
    age = mixed_age(0.999 * body + 0.001 * film, fraction, False)
    assert deficit_at_age(age, False) == pytest.approx(fraction, rel=1e-12)
    assert age == pytest.approx(0.0413, rel=1e-3)
    young = 0.5 * (0.25 / 40.0**2 + 0.25 / 50.0**2)
    two = 0.5 * (deficit_at_age(0.25 / 40.0**2, False) + 0.0)
    assert mixed_age(young, two, False) == young


def test_settle_drainage():
    """In place on (reference, age, deficit): the clip of the reference keeps
    the drained fraction; an increment ages the cell and the deficit follows;
    without an increment a consistent cell is unchanged; without pressure the
    deficit is 0 and the age still advances."""
    age = 0.02
    fraction = deficit_at_age(age, False)
    cell = np.array([[[0.9]], [[age]], [[1.2 * fraction]]])  # clipped from 1.2
    settle_drainage(cell, 0, 0, 1.2, 0.0, False)
    assert cell[1, 0, 0] == age
    assert cell[2, 0, 0] == pytest.approx(0.9 * fraction, rel=1e-15)
    settle_drainage(cell, 0, 0, 0.9, 0.01, False)
    assert cell[1, 0, 0] == age + 0.01
    assert cell[2, 0, 0] == 0.9 * deficit_at_age(age + 0.01, False)
    kept = cell.copy()
    settle_drainage(cell, 0, 0, 0.9, 0.0, False)
    assert np.array_equal(cell, kept)
    empty = np.array([[[0.0]], [[age]], [[0.0]]])
    settle_drainage(empty, 0, 0, 0.0, 0.5, False)
    assert empty[1, 0, 0] == age + 0.5 and empty[2, 0, 0] == 0.0


# -- physics.kinematics ------------------------------------------------------------


def test_along_bed_speed():
    """|V| = sqrt(|u|^2 + (u . grad b)^2). Down a 30 degree plane falling in +x
    (b_x = -tan 30), u = cos 30 climbs u b_x = -sin 30: |V| = 1. Across the fall
    line nothing climbs: |V| = |v|. The same with the slope at azimuth 40."""
    assert along_bed_speed(COS30, 0.0, -TAN30, 0.0) == pytest.approx(1.0, rel=1e-15)
    assert along_bed_speed(0.0, -2.0, -TAN30, 0.0) == 2.0
    fall_x = COS30 * math.cos(math.radians(40.0))
    fall_y = COS30 * math.sin(math.radians(40.0))
    assert along_bed_speed(fall_x, fall_y, SLOPE_X, SLOPE_Y) == pytest.approx(
        1.0, rel=1e-14
    )
    assert along_bed_speed(-fall_y, fall_x, SLOPE_X, SLOPE_Y) == pytest.approx(
        COS30, rel=1e-14
    )


# -- physics.coulomb_friction ------------------------------------------------------


def test_effective_friction_coefficient():
    """(1 - lambda) tan(phi_bed): lambda = 0.25, phi_bed = 30 degrees:
    0.75 / sqrt(3) = sqrt(3) / 4; liquefied: 0."""
    assert effective_friction_coefficient(0.25, TAN30) == pytest.approx(
        math.sqrt(3.0) / 4.0, rel=1e-15
    )
    assert effective_friction_coefficient(0.0, 0.6) == 0.6
    assert effective_friction_coefficient(1.0, 0.6) == 0.0


# -- raster.bed_geometry -----------------------------------------------------------


def test_cos_slope():
    """(1 + |grad b|^2)^(-1/2): |grad b| = tan 30 at any azimuth gives
    cos 30 = sqrt(3)/2; a 45 degree bed 1/sqrt(2); a flat one 1."""
    assert cos_slope(TAN30, 0.0) == pytest.approx(COS30, rel=1e-15)
    assert cos_slope(0.0, -TAN30) == pytest.approx(COS30, rel=1e-15)
    assert cos_slope(SLOPE_X, SLOPE_Y) == pytest.approx(COS30, rel=1e-15)
    assert cos_slope(1.0, 0.0) == pytest.approx(1.0 / math.sqrt(2.0), rel=1e-15)
    assert cos_slope(0.0, 0.0) == 1.0


# -- fv.riemann --------------------------------------------------------------------


def test_cfl_rate():
    """(|u| + a)/dx + (|v| + a)/dy, a = sqrt(k_eff g_0 H): k_eff = 2, g_0 = 9,
    H = 0.5 give a = 3; u = -1, v = 0.5, dx = 2, dy = 0.5: 4/2 + 3.5/0.5 = 9.
    A still dry cell: 0."""
    assert cfl_rate(0.5, -1.0, 0.5, 2.0, 9.0, 2.0, 0.5) == pytest.approx(9.0, rel=1e-15)
    assert cfl_rate(0.0, 0.0, 0.0, 1.0, G, 1.0, 1.0) == 0.0


# -- raster.neighbours -------------------------------------------------------------


def test_carries_flow():
    """Core nodes and looped ghosts hold flow; open and closed nodes do not."""
    assert carries_flow(CORE) and carries_flow(GHOST)
    assert not carries_flow(OPEN) and not carries_flow(CLOSED)


_KINDS = np.array([[CORE, OPEN], [CLOSED, GHOST]], dtype=np.int8)


def test_flow_neighbour():
    """Inside the raster and holding flow: (0, 0) core and (1, 1) ghost only;
    any index outside the 2 x 2 raster is no neighbour."""
    nodes = [(r, c) for r in range(-1, 3) for c in range(-1, 3)]
    got = {(r, c): flow_neighbour(_KINDS, r, c) for r, c in nodes}
    expected = {node: node in ((0, 0), (1, 1)) for node in nodes}
    assert got == expected


def test_has_bed():
    """Every node inside the raster but the closed one (1, 0) has a bed."""
    nodes = [(r, c) for r in range(-1, 3) for c in range(-1, 3)]
    got = {(r, c): has_bed(_KINDS, r, c) for r, c in nodes}
    expected = {node: node in ((0, 0), (0, 1), (1, 1)) for node in nodes}
    assert got == expected


def test_is_wet():
    """Strictly thicker than the dry thickness."""
    assert is_wet(2e-6, 1e-6)
    assert not is_wet(1e-6, 1e-6)
    assert not is_wet(0.0, 1e-6)
    assert is_wet(1e-300, 0.0)


# -- the inverse bed metric in a face's directions ------------------------------


def test_face_normal_metric():
    """n^T G^-1 n with G^-1 = I - cos^2 grad(b) grad(b)^T on a 30 degree plane at
    azimuth 40: independently, G^-1 = inv(I + grad(b) grad(b)^T); along the fall
    line it is cos^2 = 3/4, across it 1."""
    from landlab_coulomb.raster.bed_geometry import (
        face_cross_metric,
        face_normal_metric,
    )

    grad = np.array([SLOPE_X, SLOPE_Y])
    inverse = np.linalg.inv(np.eye(2) + np.outer(grad, grad))
    assert face_normal_metric(SLOPE_X, COS30) == pytest.approx(inverse[0, 0], rel=1e-14)
    assert face_normal_metric(SLOPE_Y, COS30) == pytest.approx(inverse[1, 1], rel=1e-14)
    assert face_cross_metric(SLOPE_X, SLOPE_Y, COS30) == pytest.approx(
        inverse[0, 1], rel=1e-14
    )
    assert face_normal_metric(TAN30, COS30) == pytest.approx(0.75, rel=1e-15)
    assert face_normal_metric(0.0, COS30) == 1.0
