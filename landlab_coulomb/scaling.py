"""Dimensionless numbers of Iverson & Denlinger (2001) and a scene advisor.

The paper (JGR 106(B1), Part 1) characterises grain-fluid flows with six
dimensionless numbers (equation numbers are the paper's):

* Savage number ``N_S = rho_s gammadot^2 delta^2 / ((rho_s - rho_f) g H)``  (1)
* Bagnold number
  ``N_B = [v_s^(1/3) / (v_*^(1/3) - v_s^(1/3))]^(1/2) rho_s gammadot delta^2 / mu``
  (3)
* fluidization number
  ``N_f = (k / mu) (v_s / v_f) (rho_s - rho_f) sqrt(g / L)``  (11)
* aspect ratio ``epsilon = H / L`` and quasi-Reynolds number
  ``N_R = rho H sqrt(g L) / (v_f mu)``  (58)
* pore-pressure number ``N_p = D sqrt(L / g) / H^2``  (61)

:data:`TABLE_1` holds the paper's Table 1 (physical rows and the printed
dimensionless rows), :func:`recompute_table_1` recomputes the dimensionless
rows, and :data:`TABLE_1_DISCREPANCIES` records the printed values that the
printed inputs do not reproduce. :func:`advise` turns the numbers for a scene
into plain-English advice and keyword settings for ``CoulombMixtureFlow``.

The paper gives no formula for the hydraulic diffusivity D in terms of the
permeability k: it states only that D depends on the pore-fluid viscosity,
the permeability *and* the mixture stiffness (section 7). So no
``hydraulic_diffusivity(permeability, ...)`` function is provided, and
:func:`advise` requires D to be given where pore pressure matters.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from types import MappingProxyType

import numpy as np

from landlab_coulomb.analytic import basal_pore_pressure_ratio

__all__ = [
    "ASPECT_RATIO_THRESHOLD",
    "BAGNOLD_COLLISIONAL",
    "BAGNOLD_MACROVISCOUS",
    "FLUIDIZATION_NUMBER_THRESHOLD",
    "MARGIN_THICKNESS",
    "PORE_PRESSURE_NUMBER_THRESHOLD",
    "RUNOUT_DURATION",
    "SAVAGE_NUMBER_THRESHOLD",
    "TABLE_1",
    "TABLE_1_DISCREPANCIES",
    "TABLE_1_MAX_SOLID_VOLUME_FRACTION",
    "TABLE_1_NOTES",
    "VISCOUS_TERM_THRESHOLD",
    "Advice",
    "Table1Flow",
    "advise",
    "aspect_ratio",
    "bagnold_number",
    "fluidization_number",
    "half_life_of_basal_pore_pressure",
    "pore_pressure_number",
    "quasi_reynolds_number",
    "recompute_table_1",
    "round_significant",
    "savage_number",
    "viscous_term_scale",
]

G = 9.80665
"""Standard gravity, m/s2."""


def _positive(name, value, allow_zero=False):
    a = np.asarray(value, dtype=float)
    bad = ~np.isfinite(a) | ((a < 0) if allow_zero else (a <= 0))
    if np.any(bad):
        rng = "[0, inf)" if allow_zero else "(0, inf)"
        raise ValueError(f"{name} must be finite and in {rng}; got {value!r}")
    return a


def _fraction(name, value, lo_open=True, hi_open=False):
    a = np.asarray(value, dtype=float)
    bad = ~np.isfinite(a) | ((a <= 0) if lo_open else (a < 0))
    bad |= (a >= 1) if hi_open else (a > 1)
    if np.any(bad):
        rng = ("(" if lo_open else "[") + "0, 1" + (")" if hi_open else "]")
        raise ValueError(f"{name} must lie in {rng}; got {value!r}")
    return a


def _out(a):
    a = np.asarray(a)
    return a[()] if a.ndim == 0 else a


# ---------------------------------------------------------------------------
# The dimensionless numbers
# ---------------------------------------------------------------------------


def savage_number(
    shear_rate, grain_diameter, solid_density, fluid_density, thickness, g=G
):
    """Savage number, (1).

    ``N_S = rho_s gammadot^2 delta^2 / ((rho_s - rho_f) g H)``: roughly the
    ratio of grain-collision stresses to the gravitational grain-contact
    stresses that produce Coulomb friction. Savage & Hutter (1989) inferred
    that collisional stresses may matter where ``N_S > 0.1``.

    Parameters
    ----------
    shear_rate : float or array_like
        gammadot, bulk shear strain rate, 1/s.
    grain_diameter : float or array_like
        delta, m.
    solid_density, fluid_density : float or array_like
        rho_s > rho_f >= 0, kg/m3.
    thickness : float or array_like
        H, depth below the flow surface (flow thickness), m.
    g : float, optional
        m/s2.

    Returns
    -------
    numpy scalar or ndarray
        N_S, dimensionless.

    Examples
    --------
    USGS flume (Table 1): ``2700 * 50^2 * 0.01^2 / (1500 * 9.80665 * 0.2)``

    >>> round(float(savage_number(50.0, 0.01, 2700.0, 1200.0, 0.2)), 4)
    0.2294
    """
    gd = _positive("shear_rate", shear_rate, allow_zero=True)
    d = _positive("grain_diameter", grain_diameter)
    rs = _positive("solid_density", solid_density)
    rf = _positive("fluid_density", fluid_density, allow_zero=True)
    if np.any(rs <= rf):
        raise ValueError("solid_density must exceed fluid_density")
    h = _positive("thickness", thickness)
    return _out(rs * gd**2 * d**2 / ((rs - rf) * g * h))


def bagnold_number(
    shear_rate,
    grain_diameter,
    solid_density,
    fluid_viscosity,
    solid_volume_fraction,
    max_solid_volume_fraction,
):
    """Bagnold number, (3).

    ``N_B = [v_s^(1/3) / (v_*^(1/3) - v_s^(1/3))]^(1/2) rho_s gammadot
    delta^2 / mu``: collisional versus viscous grain stresses. Bagnold's
    "macroviscous" regime is ``N_B < ~40``, his collision-dominated regime
    ``N_B > ~450``.

    Parameters
    ----------
    shear_rate : float or array_like
        gammadot, 1/s.
    grain_diameter : float or array_like
        delta, m.
    solid_density : float or array_like
        rho_s, kg/m3.
    fluid_viscosity : float or array_like
        mu, Pa s, > 0.
    solid_volume_fraction : float or array_like
        v_s, in (0, v_*).
    max_solid_volume_fraction : float or array_like
        v_*, close-packed solid fraction, in (v_s, 1] (Table 1 assumes 0.7).

    Returns
    -------
    numpy scalar or ndarray
        N_B, dimensionless.

    Examples
    --------
    >>> round(float(bagnold_number(50.0, 0.01, 2700.0, 0.1, 0.6, 0.7)), 1)
    587.9
    """
    gd = _positive("shear_rate", shear_rate, allow_zero=True)
    d = _positive("grain_diameter", grain_diameter)
    rs = _positive("solid_density", solid_density)
    mu = _positive("fluid_viscosity", fluid_viscosity)
    vs = _fraction("solid_volume_fraction", solid_volume_fraction)
    vmax = _fraction("max_solid_volume_fraction", max_solid_volume_fraction)
    if np.any(vs >= vmax):
        raise ValueError(
            "solid_volume_fraction must be smaller than max_solid_volume_fraction"
        )
    c = np.cbrt(vs)
    return _out(np.sqrt(c / (np.cbrt(vmax) - c)) * rs * gd * d**2 / mu)


def fluidization_number(
    permeability,
    fluid_viscosity,
    solid_volume_fraction,
    fluid_volume_fraction,
    solid_density,
    fluid_density,
    length,
    g=G,
):
    """Fluidization number, (11).

    ``N_f = (k / mu) (v_s / v_f) (rho_s - rho_f) sqrt(g / L)``: the Darcy
    specific discharge that would fluidize the mass, relative to the grain
    velocity scale ``sqrt(g L)`` (with ``g_z ~ g``). ``N_f << 1`` supports
    the simplified mixture equations (9) and (10).

    Parameters
    ----------
    permeability : float or array_like
        k, intrinsic permeability, m2.
    fluid_viscosity : float or array_like
        mu, Pa s, > 0.
    solid_volume_fraction, fluid_volume_fraction : float or array_like
        v_s, v_f, in (0, 1].
    solid_density, fluid_density : float or array_like
        kg/m3.
    length : float or array_like
        L, flow length, m.
    g : float, optional
        m/s2.

    Returns
    -------
    numpy scalar or ndarray
        N_f, dimensionless.

    Examples
    --------
    >>> f"{float(fluidization_number(1e-11, 0.1, 0.6, 0.4, 2700, 1200, 100)):.3g}"
    '7.05e-08'
    """
    k = _positive("permeability", permeability)
    mu = _positive("fluid_viscosity", fluid_viscosity)
    vs = _fraction("solid_volume_fraction", solid_volume_fraction)
    vf = _fraction("fluid_volume_fraction", fluid_volume_fraction)
    rs = _positive("solid_density", solid_density)
    rf = _positive("fluid_density", fluid_density, allow_zero=True)
    L = _positive("length", length)
    return _out(k / mu * (vs / vf) * (rs - rf) * np.sqrt(g / L))


def aspect_ratio(thickness, length):
    """Flow aspect ratio ``epsilon = H / L``, (58).

    Parameters
    ----------
    thickness : float or array_like
        H, typical (maximum) thickness, m.
    length : float or array_like
        L, typical (maximum) length, m.

    Returns
    -------
    numpy scalar or ndarray
        epsilon, dimensionless.

    Examples
    --------
    >>> float(aspect_ratio(0.2, 100.0))
    0.002
    """
    return _out(_positive("thickness", thickness) / _positive("length", length))


def quasi_reynolds_number(
    mixture_density, thickness, length, fluid_volume_fraction, fluid_viscosity, g=G
):
    """Quasi-Reynolds number ``N_R = rho H sqrt(g L) / (v_f mu)``, (58).

    Parameters
    ----------
    mixture_density : float or array_like
        rho, kg/m3.
    thickness : float or array_like
        H, m.
    length : float or array_like
        L, m.
    fluid_volume_fraction : float or array_like
        v_f, in (0, 1].
    fluid_viscosity : float or array_like
        mu, Pa s, > 0.
    g : float, optional
        m/s2.

    Returns
    -------
    numpy scalar or ndarray
        N_R, dimensionless.

    Examples
    --------
    USGS flume: ``2000 * 0.2 * sqrt(9.80665 * 100) / (0.4 * 0.1)``

    >>> round(float(quasi_reynolds_number(2000.0, 0.2, 100.0, 0.4, 0.1)))
    313156
    """
    rho = _positive("mixture_density", mixture_density)
    h = _positive("thickness", thickness)
    L = _positive("length", length)
    vf = _fraction("fluid_volume_fraction", fluid_volume_fraction)
    mu = _positive("fluid_viscosity", fluid_viscosity)
    return _out(rho * h * np.sqrt(g * L) / (vf * mu))


def viscous_term_scale(
    mixture_density, thickness, length, fluid_volume_fraction, fluid_viscosity, g=G
):
    """Size of the basal viscous term of (57) relative to the Coulomb term.

    In the normalised momentum equation (57) the basal viscous drag is
    ``(1/epsilon)(3/N_R) v*/h*`` while the basal Coulomb term is
    ``(h* cos(theta) - p*) tan(phi_bed) = O(1)`` (for lambda not close to 1).
    The lateral viscous terms are smaller still, ``epsilon h*/N_R``. So the
    number that decides whether viscosity matters is ``3 / (epsilon N_R)
    = 3 v_f mu L / (rho H^2 sqrt(g L))``, not N_R alone.

    Parameters
    ----------
    mixture_density, thickness, length, fluid_volume_fraction, fluid_viscosity, g
        As in :func:`quasi_reynolds_number`.

    Returns
    -------
    numpy scalar or ndarray
        ``3 / (epsilon N_R)``, dimensionless.

    Examples
    --------
    >>> round(float(viscous_term_scale(2000.0, 0.2, 100.0, 0.4, 0.1)), 5)
    0.00479
    """
    eps = aspect_ratio(thickness, length)
    n_r = quasi_reynolds_number(
        mixture_density, thickness, length, fluid_volume_fraction, fluid_viscosity, g
    )
    return _out(3.0 / (eps * n_r))


def pore_pressure_number(hydraulic_diffusivity, thickness, length, g=G):
    """Pore-pressure number ``N_p = D sqrt(L / g) / H^2``, (61).

    The time scale of downslope motion ``sqrt(L/g)`` divided by the time
    scale of bed-normal pore-pressure diffusion ``H^2 / D``. ``N_p << 1``:
    high pore pressures outlast the motion. N_p grows as ``1/H^2``, so thin
    parts of a flow drain much faster than its body.

    Parameters
    ----------
    hydraulic_diffusivity : float or array_like
        D, m2/s, >= 0.
    thickness : float or array_like
        H, m.
    length : float or array_like
        L, m.
    g : float, optional
        m/s2.

    Returns
    -------
    numpy scalar or ndarray
        N_p, dimensionless.

    Examples
    --------
    >>> round(float(pore_pressure_number(1e-4, 0.2, 100.0)), 5)
    0.00798
    """
    D = _positive("hydraulic_diffusivity", hydraulic_diffusivity, allow_zero=True)
    h = _positive("thickness", thickness)
    L = _positive("length", length)
    return _out(D * np.sqrt(L / g) / h**2)


@lru_cache(maxsize=1)
def _half_life_argument():
    """The a = h/sqrt(4Dt) at which (63) gives lambda = kappa/2 (bisection)."""
    lo, hi = 0.5, 1.5
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        # lambda/kappa as a function of a, with h = 1 and 4 D t = 1/mid^2
        r = float(basal_pore_pressure_ratio(1.0, 1.0 / (4.0 * mid**2), 1.0))
        if r > 0.5:
            hi = mid
        else:
            lo = mid
        if hi - lo < 1e-15:
            break
    return 0.5 * (lo + hi)


def half_life_of_basal_pore_pressure(thickness, hydraulic_diffusivity):
    """Time for the basal pore pressure of (63) to fall to half its initial value.

    (63) depends on ``a = h / sqrt(4 D t)`` only; ``lambda = kappa/2`` at
    ``a_1/2 = 0.81245`` (root of the full series, found by bisection; the
    first term alone, ``erfc(a) = 1/4``, would give 0.81337). Hence
    ``t_1/2 = h^2 / (4 D a_1/2^2) = 0.37875 h^2 / D``.

    For ``D = 1e-4 m2/s`` and ``h = 1 m`` this is 3787 s, about an hour,
    not the "~1 min" stated in the paper's text below (63). One minute
    would need ``h = 0.126 m`` at that D, or ``D = 6.3e-3 m2/s`` at
    ``h = 1 m``.

    Parameters
    ----------
    thickness : float or array_like
        h, m, > 0.
    hydraulic_diffusivity : float or array_like
        D, m2/s, > 0.

    Returns
    -------
    numpy scalar or ndarray
        t_1/2, s.

    Examples
    --------
    >>> round(float(half_life_of_basal_pore_pressure(1.0, 1e-4)) / 60, 1)  # minutes
    63.1
    """
    h = _positive("thickness", thickness)
    D = _positive("hydraulic_diffusivity", hydraulic_diffusivity)
    a = _half_life_argument()
    return _out(h**2 / (4.0 * D * a * a))


def round_significant(x, figures=1):
    """Round to a number of significant figures (as Table 1 is printed).

    Examples
    --------
    >>> round_significant(0.002524, 1), round_significant(313155.0, 1)
    (0.003, 300000.0)
    """
    x = float(x)
    if x == 0.0 or not math.isfinite(x):
        return x
    digits = figures - 1 - math.floor(math.log10(abs(x)))
    return float(round(x, digits))


# ---------------------------------------------------------------------------
# Table 1
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Table1Flow:
    """One column of the paper's Table 1 (SI units).

    ``printed`` holds the dimensionless rows exactly as printed (all to one
    significant figure), keyed by the names used in
    :func:`recompute_table_1`.
    """

    name: str
    source: str
    friction_angles: tuple[float, float]  # range of phi_int, phi_bed, degrees
    solid_volume_fraction: float
    fluid_volume_fraction: float
    solid_density: float
    fluid_density: float
    fluid_viscosity: float
    grain_diameter: float
    mixture_density: float
    permeability: float
    hydraulic_diffusivity: float
    shear_rate: float
    thickness: float
    length: float
    printed: Mapping[str, float] = field(default_factory=dict)


TABLE_1_MAX_SOLID_VOLUME_FRACTION = 0.7
"""v_* assumed for every Bagnold number of Table 1 (its footnote a)."""

TABLE_1_SIGNIFICANT_FIGURES = 1
"""Every dimensionless entry of Table 1 is printed to one significant figure."""

TABLE_1: Mapping[str, Table1Flow] = MappingProxyType(
    {
        "usgs_flume": Table1Flow(
            name="USGS flume debris flows",
            source="Iverson [1997a]; fluid: muddy water",
            friction_angles=(28.0, 42.0),
            solid_volume_fraction=0.6,
            fluid_volume_fraction=0.4,
            solid_density=2700.0,
            fluid_density=1200.0,
            fluid_viscosity=0.1,
            grain_diameter=0.01,
            mixture_density=2000.0,
            permeability=1e-11,
            hydraulic_diffusivity=1e-4,
            shear_rate=50.0,
            thickness=0.2,
            length=100.0,
            printed=MappingProxyType(
                {
                    "aspect_ratio": 0.002,
                    "savage_number": 0.2,
                    "bagnold_number": 600.0,
                    "quasi_reynolds_number": 3e5,
                    "fluidization_number": 7e-8,
                    "pore_pressure_number": 0.008,
                }
            ),
        ),
        "yake_dake": Table1Flow(
            name="Yake Dake debris flows",
            source="Takahashi [1991]; fluid: muddy water",
            friction_angles=(25.0, 50.0),
            solid_volume_fraction=0.6,
            fluid_volume_fraction=0.4,
            solid_density=2600.0,
            fluid_density=1200.0,
            fluid_viscosity=0.1,
            grain_diameter=0.2,
            mixture_density=2000.0,
            permeability=1e-8,
            hydraulic_diffusivity=0.001,
            shear_rate=3.0,
            thickness=2.0,
            length=1000.0,
            printed=MappingProxyType(
                {
                    "aspect_ratio": 0.002,
                    "savage_number": 0.03,
                    "bagnold_number": 1e4,
                    "quasi_reynolds_number": 1e7,
                    "fluidization_number": 2e-5,
                    "pore_pressure_number": 0.002,
                }
            ),
        ),
        "mount_st_helens": Table1Flow(
            name="Mount St. Helens pyroclastic flows",
            source="Rowley et al. [1981], Wilson and Head [1981], Hoblitt [1986]; "
            "fluid: dusty air",
            friction_angles=(25.0, 50.0),
            solid_volume_fraction=0.4,
            fluid_volume_fraction=0.6,
            solid_density=2600.0,
            fluid_density=2.0,
            fluid_viscosity=2e-5,
            grain_diameter=0.01,
            mixture_density=1000.0,
            permeability=1e-11,
            hydraulic_diffusivity=0.01,
            shear_rate=10.0,
            thickness=1.0,
            length=2000.0,
            printed=MappingProxyType(
                {
                    "aspect_ratio": 0.0005,
                    "savage_number": 0.001,
                    "bagnold_number": 3e5,
                    "quasi_reynolds_number": 1e10,
                    "fluidization_number": 6e-5,
                    "pore_pressure_number": 0.1,
                }
            ),
        ),
        "elm": Table1Flow(
            name="Elm rock avalanche",
            source="Hsu [1975, 1978]; fluid: dusty air",
            friction_angles=(25.0, 50.0),
            solid_volume_fraction=0.5,
            fluid_volume_fraction=0.5,
            solid_density=2400.0,
            fluid_density=2.0,
            fluid_viscosity=2e-5,
            grain_diameter=0.5,
            mixture_density=1200.0,
            permeability=1e-8,
            hydraulic_diffusivity=0.1,
            shear_rate=5.0,
            thickness=10.0,
            length=2000.0,
            printed=MappingProxyType(
                {
                    "aspect_ratio": 0.005,
                    "savage_number": 0.06,
                    "bagnold_number": 4e8,
                    "quasi_reynolds_number": 8e10,
                    "fluidization_number": 0.08,
                    "pore_pressure_number": 0.06,
                }
            ),
        ),
    }
)
"""Table 1 of the paper: four well-documented flows, physical rows and the
printed dimensionless rows."""


def recompute_table_1(g=G):
    """Recompute the dimensionless rows of Table 1 from its physical rows.

    Uses the printed mixture density (not (6)) for N_R, as the table does,
    and ``v_* = 0.7`` (footnote a) for N_B.

    Parameters
    ----------
    g : float, optional
        m/s2. (The paper does not say which value it used; 9.81 and
        9.80665 give the same rounded rows.)

    Returns
    -------
    dict
        ``{flow key: {number name: value}}`` with the keys of
        :data:`TABLE_1` and of each flow's ``printed`` mapping.

    Examples
    --------
    >>> rows = recompute_table_1()
    >>> round_significant(rows["usgs_flume"]["savage_number"])
    0.2
    """
    rows = {}
    for key, f in TABLE_1.items():
        rows[key] = {
            "aspect_ratio": float(aspect_ratio(f.thickness, f.length)),
            "savage_number": float(
                savage_number(
                    f.shear_rate,
                    f.grain_diameter,
                    f.solid_density,
                    f.fluid_density,
                    f.thickness,
                    g,
                )
            ),
            "bagnold_number": float(
                bagnold_number(
                    f.shear_rate,
                    f.grain_diameter,
                    f.solid_density,
                    f.fluid_viscosity,
                    f.solid_volume_fraction,
                    TABLE_1_MAX_SOLID_VOLUME_FRACTION,
                )
            ),
            "quasi_reynolds_number": float(
                quasi_reynolds_number(
                    f.mixture_density,
                    f.thickness,
                    f.length,
                    f.fluid_volume_fraction,
                    f.fluid_viscosity,
                    g,
                )
            ),
            "fluidization_number": float(
                fluidization_number(
                    f.permeability,
                    f.fluid_viscosity,
                    f.solid_volume_fraction,
                    f.fluid_volume_fraction,
                    f.solid_density,
                    f.fluid_density,
                    f.length,
                    g,
                )
            ),
            "pore_pressure_number": float(
                pore_pressure_number(f.hydraulic_diffusivity, f.thickness, f.length, g)
            ),
        }
    return rows


TABLE_1_DISCREPANCIES: Mapping[tuple[str, str], str] = MappingProxyType(
    {
        ("yake_dake", "pore_pressure_number"): (
            "Printed 0.002; the printed inputs give N_p = D sqrt(L/g)/H^2 = "
            "1e-3 * sqrt(1000/9.81) / 2^2 = 1e-3 * 10.10 / 4 = 2.52e-3, which "
            "rounds to 0.003 at the table's one significant figure. The printed "
            "value looks truncated rather than rounded (it would need "
            "g >= 10.0 m/s2: D sqrt(L/g)/H^2 <= 0.0025 for g >= 1000/10^2). "
            "Minor: the two differ by 26 %."
        ),
        ("elm", "quasi_reynolds_number"): (
            "Printed 8e10; (58) with the printed inputs gives N_R = rho H "
            "sqrt(g L)/(v_f mu) = 1200 * 10 * sqrt(9.81 * 2000) / (0.5 * 2e-5) "
            "= 1.68e11 (2e11 at one figure). One thickness explains this and "
            "the N_p entry: with H = 5 m and the other printed inputs (v_f "
            "included, as in the other three columns) N_R = 8.4e10, the "
            "printed 8e10. Leaving v_f out at H = 10 m gives the same 8.4e10, "
            "but it would not explain N_p."
        ),
        ("elm", "pore_pressure_number"): (
            "Printed 0.06; (61) with the printed inputs gives N_p = D sqrt(L/g)"
            "/H^2 = 0.1 * sqrt(2000/9.81) / 10^2 = 0.1 * 14.28 / 100 = 0.0143 "
            "(0.01 at one figure), four times smaller. H = 5 m, the thickness "
            "that reproduces the printed N_R, gives 0.1 * 14.28 / 25 = 0.057, "
            "the printed 0.06: both Elm entries were computed with H = 5 m, "
            "while the aspect ratio and the Savage number of the column use "
            "the tabulated 10 m. The recomputed value (H = 10 m) is used here."
        ),
    }
)
"""Printed Table 1 values that the printed physical inputs do not reproduce
at the printed precision, with an explanation each. Keys: (flow, number)."""

TABLE_1_NOTES: Mapping[str, str] = MappingProxyType(
    {
        "mixture_density": (
            "The printed mixture densities are round values, not exactly (6) "
            "rho = rho_s v_s + rho_f v_f: (6) gives 2100 (USGS flume, printed "
            "2000), 2040 (Yake Dake, 2000), 1041 (Mount St. Helens, 1000) and "
            "1201 (Elm, 1200). N_R is recomputed with the printed densities; "
            "using (6) instead changes no rounded N_R."
        ),
        "hydraulic_diffusivity": (
            "Table 1 lists both permeability k and diffusivity D, but the paper "
            "gives no relation between them (D also depends on the mixture "
            "stiffness, section 7), so D is taken as printed."
        ),
    }
)
"""Remarks on Table 1 that are not discrepancies of its dimensionless rows."""


# ---------------------------------------------------------------------------
# Scene advisor
# ---------------------------------------------------------------------------

SAVAGE_NUMBER_THRESHOLD = 0.1
"""N_S above which grain-collision stresses may matter (Savage & Hutter 1989,
quoted below (1)). The Coulomb model assumes friction-dominated stresses."""

VISCOUS_TERM_THRESHOLD = 0.01
"""Viscous terms are dropped (``fluid_viscosity=0``) where the basal viscous
term of (57), of size ``3/(epsilon N_R)``, is below this fraction of the O(1)
basal Coulomb term ``(1 - lambda) tan(phi_bed)``: a 1 % change in resistance,
well inside the uncertainty of phi_bed. If a pore-pressure ratio kappa is
given, the Coulomb term is scaled by ``1 - kappa``, so a nearly liquefied flow
keeps its viscosity (it is then the main resistance). N_R alone does not
decide this: (57) divides the viscous drag by epsilon as well."""

PORE_PRESSURE_NUMBER_THRESHOLD = 0.01
"""N_p below which pore pressure may be treated as non-diffusing
(``hydraulic_diffusivity=0``). Justification from (63): its bed value depends
on ``a = h/sqrt(4 D t) = 1/sqrt(4 N_p t*)`` for thickness H and
``t* = t / sqrt(L/g)``. For a runout lasting up to :data:`RUNOUT_DURATION`
= 6 units of ``sqrt(L/g)``, ``N_p < 0.01`` gives ``a > 2.04`` and
``lambda > 0.99 kappa`` throughout: less than 1 % of the pore pressure lost.
(The "N_p << 1" of the paper is not enough: at N_p = 0.1 the bed keeps only
about 60 % after 3 units of time.)"""

RUNOUT_DURATION = 6.0
"""Nominal runout duration in units of sqrt(L/g), used to quote the fraction
of basal pore pressure retained in :func:`advise`. A mass released from rest
that accelerates at ``g Theta`` covers L in ``sqrt(2/Theta)`` such units:
about 4.5 for Theta = 0.1."""

FLUIDIZATION_NUMBER_THRESHOLD = 0.1
"""N_f above which (11) no longer clearly satisfies ``N_f << 1``, so the
simplified mixture equations (9)-(10) that assume slow relative fluid motion
become questionable."""

ASPECT_RATIO_THRESHOLD = 0.1
"""epsilon = H/L above which the shallow (depth-averaged) approximation is
questionable; the paper notes epsilon < 0.01 for almost all geophysical
flows."""

MARGIN_THICKNESS = 0.01
"""Thickness (m) at which :func:`advise` judges a flow's margins by default:
a 1 cm film. The basal viscous term grows as ``1/h^2`` and N_p as ``1/h^2``,
so a term negligible at the bulk thickness can dominate such a film, and the
margins are where a flow comes to rest (``docs/scaling.md``)."""

BAGNOLD_MACROVISCOUS = 40.0
"""N_B below which Bagnold's stresses are macroviscous (informational only)."""

BAGNOLD_COLLISIONAL = 450.0
"""N_B above which Bagnold's stresses are collisional (informational only)."""


@dataclass
class Advice:
    """Result of :func:`advise`.

    Attributes
    ----------
    numbers : dict
        The dimensionless numbers that could be evaluated, keyed by
        ``aspect_ratio``, ``quasi_reynolds_number``, ``viscous_term_scale``
        (``3/(epsilon N_R)``), ``lateral_viscous_term_scale`` (``epsilon /
        N_R``, the lateral viscous terms of (57)), ``savage_number``,
        ``bagnold_number``, ``fluidization_number``, ``pore_pressure_number``
        and ``basal_pore_pressure_retained`` (lambda/kappa from (63) after
        :data:`RUNOUT_DURATION` for the full thickness); when the margins are
        judged, ``margin_viscous_term_scale`` (``3/(epsilon N_R) (H/h_m)^2``),
        ``viscous_dominance_thickness`` (m, below which the viscous term
        exceeds the Coulomb term), ``margin_pore_pressure_number`` and
        ``margin_basal_pore_pressure_retained``.
    messages : list of str
        Plain-English explanation of each number.
    warnings : list of str
        Conditions under which the model or the suggested settings may be
        inadequate.
    settings : dict
        Keyword arguments for ``CoulombMixtureFlow``; ``basal_rheology`` only
        where N_S > :data:`SAVAGE_NUMBER_THRESHOLD` (``"voellmy"``), and
        ``lateral_viscous_stress=False`` where ``fluid_viscosity`` is kept but
        the lateral viscous terms are negligible.
    verdicts : dict
        Booleans behind the advice: ``collisional_stresses_may_matter``,
        ``viscous_terms_negligible``, ``lateral_viscous_stress_negligible``,
        ``pore_pressure_persists`` (absent if
        D is unknown), ``shallow``, ``slow_relative_fluid_flow`` (absent if k
        is unknown), and at the margins ``viscous_terms_negligible_at_margins``
        and ``pore_pressure_persists_at_margins`` (absent if D is unknown).
    """

    numbers: dict = field(default_factory=dict)
    messages: list = field(default_factory=list)
    warnings: list = field(default_factory=list)
    settings: dict = field(default_factory=dict)
    verdicts: dict = field(default_factory=dict)


def advise(
    thickness,
    length,
    solid_density,
    fluid_density,
    solid_volume_fraction,
    fluid_viscosity,
    hydraulic_diffusivity=None,
    permeability=None,
    grain_diameter=None,
    shear_rate=None,
    max_solid_volume_fraction=None,
    *,
    fluid_volume_fraction=None,
    mixture_density=None,
    pore_pressure_ratio=None,
    margin_thickness=MARGIN_THICKNESS,
    g=G,
):
    """Evaluate the paper's dimensionless numbers for a scene and advise settings.

    Parameters
    ----------
    thickness : float
        H, typical (maximum) flow thickness, m.
    length : float
        L, typical (maximum) flow length, m.
    solid_density, fluid_density : float
        rho_s, rho_f, kg/m3.
    solid_volume_fraction : float
        v_s, in (0, 1).
    fluid_viscosity : float
        mu, Pa s, > 0 (water ~1e-3, muddy water ~0.1, air ~2e-5).
    hydraulic_diffusivity : float, optional
        D, m2/s. Needed for N_p. The paper gives no relation between D and
        the permeability, so D cannot be derived from ``permeability``:
        giving ``permeability`` without D raises ValueError.
    permeability : float, optional
        k, m2, for N_f (11).
    grain_diameter, shear_rate : float, optional
        delta (m) and gammadot (1/s), for N_S (1) and N_B (3).
    max_solid_volume_fraction : float, optional
        v_*, for N_B (Table 1 uses 0.7).
    fluid_volume_fraction : float, optional
        v_f; default ``1 - v_s`` (saturated).
    mixture_density : float, optional
        rho, kg/m3; default (6), ``rho_s v_s + rho_f v_f``.
    pore_pressure_ratio : float, optional
        kappa, the typical basal pore-pressure ratio, in [0, 1]. If given,
        the viscous criterion compares ``3/(epsilon N_R)`` with the reduced
        Coulomb term ``(1 - kappa)``.
    margin_thickness : float or None, optional
        h_m (m, > 0), the thickness at which the margins are judged as well
        as the bulk (default :data:`MARGIN_THICKNESS`, 1 cm); None, or a value
        not below ``thickness``, judges the bulk only. A term is suggested
        off (``fluid_viscosity=0``, ``hydraulic_diffusivity=0``) only if it
        is negligible at both thicknesses: margins are where a flow stops.
    g : float, optional
        m/s2.

    Returns
    -------
    Advice

    Raises
    ------
    ValueError
        For invalid values, or ``permeability`` without
        ``hydraulic_diffusivity``.

    Examples
    --------
    >>> a = advise(10.0, 2000.0, 2400.0, 2.0, 0.5, 2e-5,
    ...            hydraulic_diffusivity=0.1, grain_diameter=0.5, shear_rate=5.0)
    >>> a.settings["fluid_viscosity"], a.verdicts["collisional_stresses_may_matter"]
    (0.0, False)

    The settings are keywords of the component, so it is built from the advice
    in one line, with the terms the advice drops switched off:

    >>> from landlab import RasterModelGrid
    >>> from landlab_coulomb import CoulombMixtureFlow
    >>> grid = RasterModelGrid((5, 5), xy_spacing=10.0)
    >>> _ = grid.add_zeros("topographic__elevation", at="node")
    >>> _ = grid.add_zeros("mass_flow__thickness", at="node")
    >>> flow = CoulombMixtureFlow(grid, **a.settings)
    """
    H = float(_positive("thickness", thickness))
    L = float(_positive("length", length))
    rs = float(_positive("solid_density", solid_density))
    rf = float(_positive("fluid_density", fluid_density, allow_zero=True))
    if rs <= rf:
        raise ValueError("solid_density must exceed fluid_density")
    vs = float(_fraction("solid_volume_fraction", solid_volume_fraction, True, True))
    mu = float(_positive("fluid_viscosity", fluid_viscosity))
    vf = 1.0 - vs if fluid_volume_fraction is None else fluid_volume_fraction
    vf = float(_fraction("fluid_volume_fraction", vf))
    rho = rs * vs + rf * vf if mixture_density is None else mixture_density
    rho = float(_positive("mixture_density", rho))
    if pore_pressure_ratio is not None:
        kappa = float(
            _fraction("pore_pressure_ratio", pore_pressure_ratio, lo_open=False)
        )
    else:
        kappa = None
    if margin_thickness is not None:
        margin_thickness = float(_positive("margin_thickness", margin_thickness))
    margins = margin_thickness is not None and margin_thickness < H
    if permeability is not None and hydraulic_diffusivity is None:
        raise ValueError(
            "hydraulic_diffusivity is required when permeability is given: the "
            "paper gives no relation D(k); D also depends on the mixture "
            "stiffness (compressibility), so it cannot be derived from k alone"
        )

    adv = Advice()
    num, msg, warn, verdict = adv.numbers, adv.messages, adv.warnings, adv.verdicts

    eps = float(aspect_ratio(H, L))
    n_r = float(quasi_reynolds_number(rho, H, L, vf, mu, g))
    visc = 3.0 / (eps * n_r)
    num.update(aspect_ratio=eps, quasi_reynolds_number=n_r, viscous_term_scale=visc)

    verdict["shallow"] = eps <= ASPECT_RATIO_THRESHOLD
    msg.append(
        f"Aspect ratio epsilon = H/L = {eps:.3g} (58)"
        + (
            "; the flow is shallow, as depth averaging assumes."
            if verdict["shallow"]
            else "."
        )
    )
    if not verdict["shallow"]:
        warn.append(
            f"epsilon = {eps:.3g} exceeds {ASPECT_RATIO_THRESHOLD}: the "
            "depth-averaged (shallow-flow) approximation is questionable."
        )

    coulomb = 1.0 if kappa is None else 1.0 - kappa
    negligible = visc < VISCOUS_TERM_THRESHOLD * coulomb
    verdict["viscous_terms_negligible"] = negligible
    keep_viscosity = not negligible
    reduced = "" if kappa is None else f" x (1 - kappa) = {coulomb:.3g}"
    msg.append(
        f"Quasi-Reynolds number N_R = {n_r:.3g} (58). In (57) the basal viscous "
        f"drag scales as 3/(epsilon N_R) = {visc:.3g}, compared with an O(1) "
        f"basal Coulomb term{reduced}: viscous terms are "
        + (
            f"negligible (below {VISCOUS_TERM_THRESHOLD:g} of it) at this thickness."
            if negligible
            else "not negligible; keep fluid_viscosity."
        )
    )
    if margins:
        # The drag's deceleration 3 v_f mu V / (rho h^2) against a Coulomb
        # term that does not depend on h (the same velocity scale sqrt(gL)).
        margin_visc = visc * (H / margin_thickness) ** 2
        dominance = H * math.sqrt(visc / coulomb) if coulomb > 0.0 else math.inf
        num.update(
            margin_viscous_term_scale=margin_visc,
            viscous_dominance_thickness=dominance,
        )
        negligible_at_margins = margin_visc < VISCOUS_TERM_THRESHOLD * coulomb
        verdict["viscous_terms_negligible_at_margins"] = negligible_at_margins
        msg.append(
            f"At a {margin_thickness:g} m margin the viscous term is "
            f"3/(epsilon N_R) (H/h)^2 = {margin_visc:.3g}; it exceeds the "
            f"Coulomb term where the flow is thinner than {dominance:.3g} m."
        )
        if negligible and not negligible_at_margins:
            keep_viscosity = True
            msg.append(
                "Viscous terms are negligible for the bulk but not at the "
                "margins, where they limit the speed of thin films (to a "
                "terminal speed that falls as h^2): keep fluid_viscosity."
            )
            warn.append(
                "With fluid_viscosity > 0, films on beds steeper than their "
                "friction angle slide at a terminal speed that falls as h^2 "
                "but is never 0, so run_until_rest may run to its max_time "
                "with films of micrometres still creeping, long after the "
                "deposit is final (docs/sensitivity.md)."
            )
    # (57)'s lateral viscous terms, eps h/N_R d2v/dx2, against its basal drag
    # (3 / eps N_R) v/h: eps^2 / 3 of it, and thinner still at a margin.
    lateral = eps / n_r
    num["lateral_viscous_term_scale"] = lateral
    verdict["lateral_viscous_stress_negligible"] = (
        lateral < VISCOUS_TERM_THRESHOLD * coulomb
    )
    if keep_viscosity:
        adv.settings["fluid_viscosity"] = mu
        if verdict["lateral_viscous_stress_negligible"]:
            adv.settings["lateral_viscous_stress"] = False
            msg.append(
                f"The lateral viscous terms of (57) scale as epsilon/N_R = "
                f"{lateral:.3g}, eps^2/3 of the basal drag: "
                "lateral_viscous_stress=False is suggested (the basal drag "
                "stays)."
            )
    else:
        adv.settings["fluid_viscosity"] = 0.0
        msg.append(
            "fluid_viscosity=0 is suggested. This assumes the basal Coulomb "
            "friction is not nearly cancelled by pore pressure (lambda well "
            "below 1)"
            + (
                "."
                if margins
                else " and ignores thin margins, where the viscous drag grows as 1/h^2."
            )
        )
    adv.settings["fluid_volume_fraction"] = vf
    adv.settings["mixture_density"] = rho

    if grain_diameter is not None and shear_rate is not None:
        n_s = float(savage_number(shear_rate, grain_diameter, rs, rf, H, g))
        num["savage_number"] = n_s
        collisional = n_s > SAVAGE_NUMBER_THRESHOLD
        verdict["collisional_stresses_may_matter"] = collisional
        msg.append(
            f"Savage number N_S = {n_s:.3g} (1): "
            + (
                "grain collisions may carry a significant part of the stress."
                if collisional
                else "friction-dominated, as the Coulomb model assumes."
            )
        )
        if collisional:
            warn.append(
                f"Savage number N_S = {n_s:.3g} > {SAVAGE_NUMBER_THRESHOLD}: "
                "collisional grain stresses may affect the dynamics; the "
                "Coulomb mixture model neglects them. basal_rheology="
                "'voellmy' is suggested: its rho g |V|^2 / xi grows with the "
                "square of the speed, as collisional grain stresses grow "
                "with the square of the shear rate; xi is not given by the "
                "paper's numbers and must come from other evidence."
            )
            adv.settings["basal_rheology"] = "voellmy"
        if max_solid_volume_fraction is not None:
            n_b = float(
                bagnold_number(
                    shear_rate, grain_diameter, rs, mu, vs, max_solid_volume_fraction
                )
            )
            num["bagnold_number"] = n_b
            regime = (
                "macroviscous"
                if n_b < BAGNOLD_MACROVISCOUS
                else "collisional"
                if n_b > BAGNOLD_COLLISIONAL
                else "transitional"
            )
            msg.append(
                f"Bagnold number N_B = {n_b:.3g} (3): Bagnold's {regime} regime "
                "for the grain-fluid stresses (informational only: it compares "
                "collisional with viscous grain stresses, not with Coulomb "
                "friction, which N_S does)."
            )
        else:
            msg.append("Bagnold number not evaluated: give max_solid_volume_fraction.")
    else:
        msg.append(
            "Savage and Bagnold numbers not evaluated: give grain_diameter and "
            "shear_rate."
        )

    if permeability is not None:
        n_f = float(fluidization_number(permeability, mu, vs, vf, rs, rf, L, g))
        num["fluidization_number"] = n_f
        slow = n_f < FLUIDIZATION_NUMBER_THRESHOLD
        verdict["slow_relative_fluid_flow"] = slow
        msg.append(
            f"Fluidization number N_f = {n_f:.3g} (11): "
            + (
                "pore fluid moves slowly relative to the grains, supporting the "
                "mixture equations (9)-(10)."
                if slow
                else "not << 1."
            )
        )
        if not slow:
            warn.append(
                f"N_f = {n_f:.3g} >= {FLUIDIZATION_NUMBER_THRESHOLD}: relative "
                "fluid motion may be fast enough to fluidize the mass; the "
                "simplified equations (9)-(10) are questionable."
            )

    if hydraulic_diffusivity is not None:
        D = float(_positive("hydraulic_diffusivity", hydraulic_diffusivity, True))
        n_p = float(pore_pressure_number(D, H, L, g))
        num["pore_pressure_number"] = n_p
        t_run = RUNOUT_DURATION * math.sqrt(L / g)
        retained = float(basal_pore_pressure_ratio(H, t_run, D))
        num["basal_pore_pressure_retained"] = retained
        persists = n_p < PORE_PRESSURE_NUMBER_THRESHOLD
        verdict["pore_pressure_persists"] = persists
        keep_diffusivity = not persists
        msg.append(
            f"Pore-pressure number N_p = {n_p:.3g} (61). By (63) a layer of the "
            f"full thickness keeps {100 * retained:.3g} % of its basal pore "
            f"pressure after {RUNOUT_DURATION:g} sqrt(L/g) = {t_run:.3g} s. "
            + (
                "Pore pressure persists through the runout at this thickness."
                if persists
                else "Pore pressure diffuses during the runout; keep "
                "hydraulic_diffusivity."
            )
        )
        h_drain = H * math.sqrt(n_p / PORE_PRESSURE_NUMBER_THRESHOLD)
        if margins:
            margin_n_p = n_p * (H / margin_thickness) ** 2
            margin_retained = float(
                basal_pore_pressure_ratio(margin_thickness, t_run, D)
            )
            num.update(
                margin_pore_pressure_number=margin_n_p,
                margin_basal_pore_pressure_retained=margin_retained,
            )
            persists_at_margins = margin_n_p < PORE_PRESSURE_NUMBER_THRESHOLD
            verdict["pore_pressure_persists_at_margins"] = persists_at_margins
            msg.append(
                f"At a {margin_thickness:g} m margin N_p = {margin_n_p:.3g} and "
                f"the bed keeps {100 * margin_retained:.3g} % of its pore "
                f"pressure after {t_run:.3g} s; pore pressure persists only "
                f"where the flow is thicker than {h_drain:.3g} m."
            )
            if persists and not persists_at_margins:
                keep_diffusivity = True
                msg.append(
                    "Pore pressure persists in the bulk but drains at the "
                    "margins, which then regain their friction and stop: "
                    "keep hydraulic_diffusivity."
                )
        if not keep_diffusivity:
            adv.settings["hydraulic_diffusivity"] = 0.0
            msg.append("hydraulic_diffusivity=0 is suggested.")
            warn.append(
                "Thin margins drain faster: N_p scales as 1/H^2, so where the "
                f"flow is thinner than about {h_drain:.3g} m N_p exceeds "
                f"{PORE_PRESSURE_NUMBER_THRESHOLD:g} and pore pressure there "
                "dissipates during the runout. With hydraulic_diffusivity=0 "
                "the margins keep too much pore pressure and too little "
                "friction; give D if the margins matter."
            )
        else:
            adv.settings["hydraulic_diffusivity"] = D
    else:
        warn.append(
            "hydraulic_diffusivity not given: N_p (61) was not evaluated and no "
            "hydraulic_diffusivity setting is suggested."
        )
    return adv
