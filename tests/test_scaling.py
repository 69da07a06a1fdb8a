"""Tests of landlab_coulomb.scaling: the paper's dimensionless numbers,
Table 1, the pore-pressure half-life and the scene advisor."""

import math

import numpy as np
import pytest

from landlab_coulomb import analytic as an
from landlab_coulomb import scaling as sc

G = 9.80665


# ---------------------------------------------------------------------------
# Definitions, checked by hand for the USGS flume column of Table 1
# ---------------------------------------------------------------------------


def test_savage_number_hand_value():
    # (1): 2700 * 50^2 * 0.01^2 / ((2700 - 1200) * 9.80665 * 0.2)
    #    = 675 / 2941.995 = 0.229436
    assert sc.savage_number(50.0, 0.01, 2700.0, 1200.0, 0.2) == pytest.approx(
        0.229436, abs=1e-6
    )
    # grows as gammadot^2 delta^2 / H
    assert sc.savage_number(100.0, 0.01, 2700.0, 1200.0, 0.4) == pytest.approx(
        2 * 0.229436, abs=2e-6
    )


def test_bagnold_number_hand_value():
    # (3): 0.6^(1/3) = 0.8434327, 0.7^(1/3) = 0.8879040, difference 0.0444713
    # sqrt(0.8434327 / 0.0444713) = sqrt(18.965828) = 4.354977
    # rho_s gammadot delta^2 / mu = 2700 * 50 * 1e-4 / 0.1 = 135
    # N_B = 4.354977 * 135 = 587.92
    assert sc.bagnold_number(50.0, 0.01, 2700.0, 0.1, 0.6, 0.7) == pytest.approx(
        587.92, abs=0.01
    )
    # dense limit v_s -> v_*: the bracket diverges
    assert sc.bagnold_number(50.0, 0.01, 2700.0, 0.1, 0.6999999, 0.7) > 1e5
    with pytest.raises(ValueError, match="max_solid_volume_fraction"):
        sc.bagnold_number(50.0, 0.01, 2700.0, 0.1, 0.7, 0.7)


def test_fluidization_number_hand_value():
    # (11): (1e-11 / 0.1) (0.6 / 0.4) (1500) sqrt(9.80665 / 100)
    #     = 1e-10 * 1.5 * 1500 * 0.3131557 = 7.04600e-8
    assert sc.fluidization_number(
        1e-11, 0.1, 0.6, 0.4, 2700.0, 1200.0, 100.0
    ) == pytest.approx(7.04600e-8, rel=1e-5)


def test_aspect_ratio_and_quasi_reynolds_hand_values():
    assert sc.aspect_ratio(0.2, 100.0) == pytest.approx(0.002)
    # (58): 2000 * 0.2 * sqrt(980.665) / (0.4 * 0.1) = 400 * 31.31557 / 0.04
    #     = 313155.7
    assert sc.quasi_reynolds_number(2000.0, 0.2, 100.0, 0.4, 0.1) == pytest.approx(
        313155.7, abs=0.1
    )
    # 3 / (epsilon N_R) = 3 / (0.002 * 313155.7) = 0.00478995
    assert sc.viscous_term_scale(2000.0, 0.2, 100.0, 0.4, 0.1) == pytest.approx(
        0.00478995, abs=1e-8
    )
    # N_R grows as H L^(1/2); 3/(eps N_R) as L^(1/2)/H^2
    assert sc.quasi_reynolds_number(2000, 0.4, 400, 0.4, 0.1) == pytest.approx(
        4 * 313155.7, abs=1
    )
    assert sc.viscous_term_scale(2000, 0.4, 400, 0.4, 0.1) == pytest.approx(
        0.00478995 * 2 / 4, abs=1e-8
    )


def test_pore_pressure_number_hand_value_and_scaling():
    # (61): 1e-4 * sqrt(100 / 9.80665) / 0.2^2 = 1e-4 * 3.193299 / 0.04 = 0.0079832
    assert sc.pore_pressure_number(1e-4, 0.2, 100.0) == pytest.approx(
        0.0079832, abs=1e-7
    )
    # N_p decreases quadratically with H (section 6.1)
    h = np.array([0.1, 1.0, 10.0])
    n_p = sc.pore_pressure_number(1e-3, h, 1000.0)
    assert np.allclose(n_p[:-1] / n_p[1:], 100.0)


def test_no_diffusivity_from_permeability_function():
    # The paper gives no relation D(k): no such function is invented.
    assert not hasattr(sc, "hydraulic_diffusivity")


@pytest.mark.parametrize(
    "call",
    [
        lambda: sc.savage_number(50, 0.01, 1000, 1200, 0.2),
        lambda: sc.quasi_reynolds_number(2000, -0.2, 100, 0.4, 0.1),
        lambda: sc.fluidization_number(1e-11, 0.1, 0.6, 1.4, 2700, 1200, 100),
        lambda: sc.pore_pressure_number(np.nan, 1.0, 100.0),
    ],
)
def test_invalid_inputs_raise(call):
    with pytest.raises(ValueError):
        call()


# ---------------------------------------------------------------------------
# Table 1
# ---------------------------------------------------------------------------

NUMBERS = [
    "aspect_ratio",
    "savage_number",
    "bagnold_number",
    "quasi_reynolds_number",
    "fluidization_number",
    "pore_pressure_number",
]

# Recomputed values (g = 9.80665) with the arithmetic of (1), (3), (11), (58),
# (61); checked against recompute_table_1() to 0.1 %.
DEFENDED = {
    "usgs_flume": {
        "aspect_ratio": 0.2 / 100,
        "savage_number": 2700 * 50**2 * 0.01**2 / (1500 * G * 0.2),  # 0.229
        "bagnold_number": 587.92,
        "quasi_reynolds_number": 2000 * 0.2 * math.sqrt(G * 100) / (0.4 * 0.1),
        "fluidization_number": 1e-11 / 0.1 * 1.5 * 1500 * math.sqrt(G / 100),
        "pore_pressure_number": 1e-4 * math.sqrt(100 / G) / 0.2**2,  # 0.00798
    },
    "yake_dake": {
        "aspect_ratio": 2 / 1000,
        "savage_number": 2600 * 3**2 * 0.2**2 / (1400 * G * 2),  # 0.0341
        # 4.354977 * 2600 * 3 * 0.04 / 0.1 = 4.354977 * 3120
        "bagnold_number": 4.354977 * 3120,
        "quasi_reynolds_number": 2000 * 2 * math.sqrt(G * 1000) / (0.4 * 0.1),
        "fluidization_number": 1e-8 / 0.1 * 1.5 * 1400 * math.sqrt(G / 1000),
        "pore_pressure_number": 1e-3 * math.sqrt(1000 / G) / 2**2,  # 0.00252
    },
    "mount_st_helens": {
        "aspect_ratio": 1 / 2000,
        "savage_number": 2600 * 10**2 * 0.01**2 / (2598 * G * 1),  # 0.00102
        # 0.4^(1/3) = 0.7368063; sqrt(0.7368063 / (0.8879040 - 0.7368063))
        # = sqrt(4.876368) = 2.208250; * 2600 * 10 * 1e-4 / 2e-5 = * 130000
        "bagnold_number": 2.208250 * 130000,
        "quasi_reynolds_number": 1000 * 1 * math.sqrt(G * 2000) / (0.6 * 2e-5),
        "fluidization_number": 1e-11 / 2e-5 * (0.4 / 0.6) * 2598 * math.sqrt(G / 2000),
        "pore_pressure_number": 0.01 * math.sqrt(2000 / G) / 1**2,  # 0.143
    },
    "elm": {
        "aspect_ratio": 10 / 2000,
        "savage_number": 2400 * 5**2 * 0.5**2 / (2398 * G * 10),  # 0.0638
        # 0.5^(1/3) = 0.7937005; sqrt(0.7937005 / 0.0942035) = 2.902661;
        # * 2400 * 5 * 0.25 / 2e-5 = * 1.5e8
        "bagnold_number": 2.902661 * 1.5e8,
        "quasi_reynolds_number": 1200 * 10 * math.sqrt(G * 2000) / (0.5 * 2e-5),
        "fluidization_number": 1e-8 / 2e-5 * 1.0 * 2398 * math.sqrt(G / 2000),
        "pore_pressure_number": 0.1 * math.sqrt(2000 / G) / 10**2,  # 0.0143
    },
}


def test_table_1_has_the_four_flows_as_printed():
    assert set(sc.TABLE_1) == {"usgs_flume", "yake_dake", "mount_st_helens", "elm"}
    f = sc.TABLE_1["elm"]
    assert (f.solid_density, f.fluid_viscosity, f.thickness, f.length) == (
        2400.0,
        2e-5,
        10.0,
        2000.0,
    )
    assert sc.TABLE_1["usgs_flume"].friction_angles == (28.0, 42.0)
    for flow in sc.TABLE_1.values():
        assert set(flow.printed) == set(NUMBERS)
        assert flow.solid_volume_fraction + flow.fluid_volume_fraction == 1.0


@pytest.mark.parametrize("flow", list(DEFENDED))
@pytest.mark.parametrize("number", NUMBERS)
def test_recomputed_table_1_against_printed(flow, number):
    value = sc.recompute_table_1()[flow][number]
    assert value == pytest.approx(DEFENDED[flow][number], rel=1e-3)
    printed = sc.TABLE_1[flow].printed[number]
    rounded = sc.round_significant(value, sc.TABLE_1_SIGNIFICANT_FIGURES)
    if (flow, number) in sc.TABLE_1_DISCREPANCIES:
        assert rounded != pytest.approx(printed, rel=1e-9)
    else:
        assert rounded == pytest.approx(printed, rel=1e-9)


def test_table_1_discrepancies_are_the_three_found():
    assert set(sc.TABLE_1_DISCREPANCIES) == {
        ("yake_dake", "pore_pressure_number"),
        ("elm", "quasi_reynolds_number"),
        ("elm", "pore_pressure_number"),
    }
    for text in sc.TABLE_1_DISCREPANCIES.values():
        assert "Printed" in text and len(text) > 100


def test_table_1_discrepancy_explanations():
    elm = sc.TABLE_1["elm"]
    # Elm N_R: leaving out v_f reproduces the printed 8e10
    no_vf = sc.quasi_reynolds_number(
        elm.mixture_density, elm.thickness, elm.length, 1.0, elm.fluid_viscosity
    )
    assert sc.round_significant(no_vf) == elm.printed["quasi_reynolds_number"]
    # ... while the other columns are reproduced only with v_f
    msh = sc.TABLE_1["mount_st_helens"]
    msh_no_vf = sc.quasi_reynolds_number(
        msh.mixture_density, msh.thickness, msh.length, 1.0, msh.fluid_viscosity
    )
    assert sc.round_significant(msh_no_vf) != msh.printed["quasi_reynolds_number"]
    # Elm N_p: H ~ 4.9 m, not 10 m, would give the printed 0.06
    h_needed = math.sqrt(elm.hydraulic_diffusivity * math.sqrt(elm.length / G) / 0.06)
    assert h_needed == pytest.approx(4.88, abs=0.01)
    assert sc.round_significant(sc.pore_pressure_number(0.1, 5.0, 2000.0)) == 0.06
    # Yake Dake N_p: 2.52e-3 lies just above the rounding boundary 2.5e-3
    yd = sc.recompute_table_1()["yake_dake"]["pore_pressure_number"]
    assert 0.0025 < yd < 0.00255
    assert (
        math.floor(yd * 1000) / 1000
        == sc.TABLE_1["yake_dake"].printed["pore_pressure_number"]
    )


def test_table_1_mixture_density_note():
    # (6): rho = rho_s v_s + rho_f v_f, vs the printed round values
    expected = {
        "usgs_flume": 2100.0,
        "yake_dake": 2040.0,
        "mount_st_helens": 1041.2,
        "elm": 1201.0,
    }
    for key, f in sc.TABLE_1.items():
        rho6 = f.solid_density * f.solid_volume_fraction + (
            f.fluid_density * f.fluid_volume_fraction
        )
        assert rho6 == pytest.approx(expected[key])
        # rounded N_R unchanged by using (6) instead of the printed density
        n_r6 = sc.quasi_reynolds_number(
            rho6, f.thickness, f.length, f.fluid_volume_fraction, f.fluid_viscosity
        )
        assert sc.round_significant(n_r6) == sc.round_significant(
            sc.recompute_table_1()[key]["quasi_reynolds_number"]
        )
    assert "2100" in sc.TABLE_1_NOTES["mixture_density"]


def test_round_significant():
    assert sc.round_significant(0.002524) == 0.003
    assert sc.round_significant(0.002499) == 0.002
    assert sc.round_significant(587.9) == 600.0
    assert sc.round_significant(1.68e11) == 2e11
    assert sc.round_significant(7.046e-8) == 7e-8
    assert sc.round_significant(0.0143, 2) == 0.014


# ---------------------------------------------------------------------------
# "decay to about half their original magnitude in ~1 min"
# ---------------------------------------------------------------------------


def test_half_life_is_about_an_hour_not_a_minute():
    t_half = sc.half_life_of_basal_pore_pressure(1.0, 1e-4)
    # (63) at lambda = kappa/2: a = 0.8124, t = 1 / (4e-4 * 0.8124^2) = 3787 s
    assert t_half == pytest.approx(3787.5, abs=1.0)
    assert 0.75 * 3600 < t_half < 1.25 * 3600  # about an hour ...
    assert t_half > 30 * 60  # ... and not within a factor 30 of one minute
    # independent checks: the series and the FD solution are at kappa/2 there
    assert an.basal_pore_pressure_ratio(1.0, t_half, 1e-4, 0.8) == pytest.approx(
        0.4, abs=1e-12
    )
    assert an.basal_pore_pressure_ratio_fd(1.0, t_half, 1e-4, 0.8) == pytest.approx(
        0.4, abs=1e-3
    )
    # after one minute the bed has lost essentially nothing:
    # a = 1 / sqrt(4e-4 * 60) = 6.45, erfc(6.45) ~ 1e-19
    assert an.basal_pore_pressure_ratio(1.0, 60.0, 1e-4) == pytest.approx(
        1.0, abs=1e-15
    )
    # half-life scales as h^2 / D
    assert sc.half_life_of_basal_pore_pressure(0.1, 1e-4) == pytest.approx(t_half / 100)
    assert sc.half_life_of_basal_pore_pressure(1.0, 1e-2) == pytest.approx(t_half / 100)


# ---------------------------------------------------------------------------
# advisor
# ---------------------------------------------------------------------------


def advise_table(key, **kw):
    f = sc.TABLE_1[key]
    return sc.advise(
        f.thickness,
        f.length,
        f.solid_density,
        f.fluid_density,
        f.solid_volume_fraction,
        f.fluid_viscosity,
        hydraulic_diffusivity=f.hydraulic_diffusivity,
        permeability=f.permeability,
        grain_diameter=f.grain_diameter,
        shear_rate=f.shear_rate,
        max_solid_volume_fraction=sc.TABLE_1_MAX_SOLID_VOLUME_FRACTION,
        fluid_volume_fraction=f.fluid_volume_fraction,
        mixture_density=f.mixture_density,
        **{"margin_thickness": None, **kw},
    )


# Expected verdicts, worked out from the recomputed Table 1 numbers:
# - N_S > 0.1 only for the USGS flume (0.229; others 0.034, 0.001, 0.064);
# - 3/(eps N_R) = 4.8e-3, 1.5e-4, 5.1e-7, 3.6e-9: all below 0.01 -> mu = 0;
# - N_p = 0.0080, 0.0025 (< 0.01: D = 0), 0.143, 0.0143 (>= 0.01: keep D);
# - N_f = 7e-8, 2e-5, 6e-5, 0.084: all < 0.1.
EXPECTED = {
    "usgs_flume": dict(collisional=True, viscous_negl=True, persists=True),
    "yake_dake": dict(collisional=False, viscous_negl=True, persists=True),
    "mount_st_helens": dict(collisional=False, viscous_negl=True, persists=False),
    "elm": dict(collisional=False, viscous_negl=True, persists=False),
}


@pytest.mark.parametrize("key", list(EXPECTED))
def test_advise_on_table_1_flows(key):
    adv = advise_table(key)
    exp = EXPECTED[key]
    f = sc.TABLE_1[key]
    v = adv.verdicts
    assert v["collisional_stresses_may_matter"] is exp["collisional"]
    assert v["viscous_terms_negligible"] is exp["viscous_negl"]
    assert v["pore_pressure_persists"] is exp["persists"]
    assert v["slow_relative_fluid_flow"] is True and v["shallow"] is True
    # numbers agree with the module functions
    rows = sc.recompute_table_1()[key]
    for name in NUMBERS:
        assert adv.numbers[name] == pytest.approx(rows[name], rel=1e-12)
    # warnings: the Savage-number warning only where N_S > 0.1; never Bagnold
    savage_warn = [w for w in adv.warnings if "Savage" in w]
    assert bool(savage_warn) is exp["collisional"]
    # Voellmy's term, as the stand-in for collisional stresses, only then.
    assert ("basal_rheology" in adv.settings) is exp["collisional"]
    if exp["collisional"]:
        assert adv.settings["basal_rheology"] == "voellmy"
    assert not any("Bagnold" in w for w in adv.warnings)
    # settings
    assert adv.settings["fluid_viscosity"] == 0.0
    assert adv.settings["mixture_density"] == f.mixture_density
    assert adv.settings["fluid_volume_fraction"] == f.fluid_volume_fraction
    if exp["persists"]:
        assert adv.settings["hydraulic_diffusivity"] == 0.0
        assert any("Thin margins drain faster" in w for w in adv.warnings)
        assert adv.numbers["basal_pore_pressure_retained"] > 0.99
    else:
        assert adv.settings["hydraulic_diffusivity"] == f.hydraulic_diffusivity
        assert adv.numbers["basal_pore_pressure_retained"] < 0.99
    assert all(isinstance(m, str) and m for m in adv.messages)


def test_pore_pressure_threshold_matches_63():
    # N_p < 0.01 <=> the full-thickness bed keeps > 99 % over 6 sqrt(L/g):
    # a = 1/sqrt(4 N_p t*) = 1/sqrt(0.24) = 2.041, 1 - 2 erfc(2.041) = 0.9922
    thr, dur = sc.PORE_PRESSURE_NUMBER_THRESHOLD, sc.RUNOUT_DURATION
    a = 1 / math.sqrt(4 * thr * dur)
    assert 1 - 2 * math.erfc(a) == pytest.approx(0.9922, abs=1e-4)
    H, L = 1.0, 1000.0
    D = thr * H**2 / math.sqrt(L / G)  # N_p exactly at the threshold
    lam = an.basal_pore_pressure_ratio(H, dur * math.sqrt(L / G), D)
    assert lam == pytest.approx(0.9922, abs=1e-4)


def test_advise_viscous_kept_near_liquefaction():
    # USGS flume: 3/(eps N_R) = 4.8e-3; with kappa = 0.9 the Coulomb term is
    # 0.1, so the threshold is 1e-3 and viscosity must be kept.
    adv = advise_table("usgs_flume", pore_pressure_ratio=0.9)
    assert adv.verdicts["viscous_terms_negligible"] is False
    assert adv.settings["fluid_viscosity"] == 0.1
    adv = advise_table("usgs_flume", pore_pressure_ratio=0.3)
    assert adv.settings["fluid_viscosity"] == 0.0


def test_advise_miniature_flow_is_viscous():
    # 1 cm thick, 1 m long clay slurry: 3 v_f mu L / (rho H^2 sqrt(g L))
    # with rho = 2650 * 0.5 + 1000 * 0.5 = 1825 from (6)
    # = 3 * 0.5 * 1 * 1 / (1825 * 1e-4 * 3.131557) = 1.5 / 0.571509 = 2.6246
    adv = sc.advise(0.01, 1.0, 2650.0, 1000.0, 0.5, 1.0, hydraulic_diffusivity=1e-6)
    assert adv.numbers["viscous_term_scale"] == pytest.approx(2.6246, abs=1e-4)
    assert adv.verdicts["viscous_terms_negligible"] is False
    assert adv.settings["fluid_viscosity"] == 1.0
    # mixture density from (6): 2650 * 0.5 + 1000 * 0.5
    assert adv.settings["mixture_density"] == pytest.approx(1825.0)


def test_advise_judges_the_margins():
    """Real-terrain issue, item 1: a term negligible for the bulk but not for
    a 1 cm film is kept. Yake Dake (H = 2 m, mu = 0.1 Pa s, D = 1e-3 m2/s):
    3/(eps N_R) = 1.5e-4 and N_p = 0.0025 in the bulk, both below 0.01, but
    (H/h)^2 = 4e4 times larger at h = 0.01 m, where the film's bed keeps none
    of its pore pressure by (63)."""
    bulk = advise_table("yake_dake")
    adv = advise_table("yake_dake", margin_thickness=0.01)
    f = sc.TABLE_1["yake_dake"]
    scale = (f.thickness / 0.01) ** 2
    assert scale == pytest.approx(4e4, rel=1e-12)
    assert adv.numbers["margin_viscous_term_scale"] == pytest.approx(
        bulk.numbers["viscous_term_scale"] * scale, rel=1e-12
    )
    assert adv.numbers["margin_pore_pressure_number"] == pytest.approx(
        bulk.numbers["pore_pressure_number"] * scale, rel=1e-12
    )
    # At the dominance thickness the viscous term equals the Coulomb term (1).
    h_v = adv.numbers["viscous_dominance_thickness"]
    assert bulk.numbers["viscous_term_scale"] * (f.thickness / h_v) ** 2 == (
        pytest.approx(1.0, rel=1e-12)
    )
    t_run = sc.RUNOUT_DURATION * math.sqrt(f.length / sc.G)
    assert adv.numbers["margin_basal_pore_pressure_retained"] == pytest.approx(
        float(an.basal_pore_pressure_ratio(0.01, t_run, f.hydraulic_diffusivity)),
        rel=1e-12,
    )
    assert adv.numbers["margin_basal_pore_pressure_retained"] < 1e-6
    v = adv.verdicts
    assert v["viscous_terms_negligible"] and v["pore_pressure_persists"]
    assert not v["viscous_terms_negligible_at_margins"]
    assert not v["pore_pressure_persists_at_margins"]
    assert adv.settings["fluid_viscosity"] == f.fluid_viscosity
    assert adv.settings["hydraulic_diffusivity"] == f.hydraulic_diffusivity
    assert not any("Thin margins drain faster" in w for w in adv.warnings)
    assert any("terminal speed" in w for w in adv.warnings)
    assert not any("terminal speed" in w for w in bulk.warnings)
    # Bulk only: the terms are dropped, with the thin-margin warning.
    assert bulk.settings["fluid_viscosity"] == 0.0
    assert bulk.settings["hydraulic_diffusivity"] == 0.0
    assert "viscous_terms_negligible_at_margins" not in bulk.verdicts
    # Elm (air, mu = 2e-5 Pa s): negligible at the margins too, so mu = 0.
    elm = advise_table("elm", margin_thickness=0.01)
    assert elm.verdicts["viscous_terms_negligible_at_margins"] is True
    assert elm.settings["fluid_viscosity"] == 0.0
    # A margin no thinner than the flow judges the bulk only.
    thick = advise_table("yake_dake", margin_thickness=f.thickness)
    assert "margin_viscous_term_scale" not in thick.numbers
    assert thick.settings == bulk.settings
    with pytest.raises(ValueError, match="margin_thickness"):
        advise_table("yake_dake", margin_thickness=-0.01)


def test_advise_requires_diffusivity_with_permeability():
    with pytest.raises(ValueError, match="hydraulic_diffusivity is required"):
        sc.advise(1.0, 100.0, 2700.0, 1000.0, 0.6, 1e-3, permeability=1e-10)
    adv = sc.advise(1.0, 100.0, 2700.0, 1000.0, 0.6, 1e-3)
    assert "pore_pressure_number" not in adv.numbers
    assert "hydraulic_diffusivity" not in adv.settings
    assert any("hydraulic_diffusivity not given" in w for w in adv.warnings)
    with pytest.raises(ValueError, match="solid_volume_fraction"):
        sc.advise(1.0, 100.0, 2700.0, 1000.0, 1.2, 1e-3)


def test_table_1_elm_one_thickness_and_yake_dake_gravity():
    """Issue 9: H = 5 m with every other printed Elm input reproduces both
    printed values (N_R 8e10 with v_f, N_p 0.06); Yake Dake's printed 0.002 is
    a truncation for g >= 10.0 m/s2 (N_p = 0.0025 exactly at g = 10.0)."""
    elm = sc.TABLE_1["elm"]
    n_r = sc.quasi_reynolds_number(
        elm.mixture_density, 5.0, elm.length, elm.fluid_volume_fraction,
        elm.fluid_viscosity,
    )  # fmt: skip
    assert sc.round_significant(n_r) == elm.printed["quasi_reynolds_number"]
    n_p = sc.pore_pressure_number(elm.hydraulic_diffusivity, 5.0, elm.length)
    assert sc.round_significant(n_p) == elm.printed["pore_pressure_number"]
    yd = sc.TABLE_1["yake_dake"]
    at_10 = sc.pore_pressure_number(
        yd.hydraulic_diffusivity, yd.thickness, yd.length, g=10.0
    )
    assert at_10 == pytest.approx(0.0025, rel=1e-12)
    assert "10.0" in sc.TABLE_1_DISCREPANCIES[("yake_dake", "pore_pressure_number")]


def test_component_from_the_advice_in_one_line():
    """Speed-against-accuracy issue: ``CoulombMixtureFlow(grid, **settings)``
    with the terms the advice drops switched off (Elm: mu = 0, so no drag and
    no lateral viscosity; the USGS flume at kappa = 0.9 with its margins:
    mu = 0.1 Pa s kept for the basal drag but not the lateral viscous stress,
    D kept, Voellmy suggested)."""
    from landlab import RasterModelGrid

    from landlab_coulomb import CoulombMixtureFlow
    from landlab_coulomb.physics.basal_rheology import VOELLMY

    def built(advice):
        grid = RasterModelGrid((5, 5), xy_spacing=10.0)
        grid.add_zeros("topographic__elevation", at="node")
        grid.add_zeros("mass_flow__thickness", at="node")
        return CoulombMixtureFlow(grid, **advice.settings)._parameters

    elm = built(advise_table("elm", margin_thickness=0.01))
    assert elm.drag_coefficient == 0.0 and elm.viscosity == 0.0
    assert elm.diffusivity == sc.TABLE_1["elm"].hydraulic_diffusivity
    flume = built(
        advise_table("usgs_flume", margin_thickness=0.01, pore_pressure_ratio=0.9)
    )
    f = sc.TABLE_1["usgs_flume"]
    assert flume.drag_coefficient == pytest.approx(
        3.0 * f.fluid_volume_fraction * f.fluid_viscosity / f.mixture_density
    )
    assert flume.diffusivity == f.hydraulic_diffusivity
    assert flume.rheology == VOELLMY
    # The lateral viscous terms of (57), eps/N_R, are eps^2/3 of the basal
    # drag: negligible, so off, while the drag stays.
    advice = advise_table("usgs_flume", margin_thickness=0.01, pore_pressure_ratio=0.9)
    n = advice.numbers
    assert n["lateral_viscous_term_scale"] == pytest.approx(
        n["aspect_ratio"] / n["quasi_reynolds_number"], rel=1e-15
    )
    assert n["lateral_viscous_term_scale"] == pytest.approx(
        n["aspect_ratio"] ** 2 / 3.0 * n["viscous_term_scale"], rel=1e-12
    )
    assert advice.settings["lateral_viscous_stress"] is False
    assert flume.viscosity == 0.0 and flume.drag_coefficient > 0.0
