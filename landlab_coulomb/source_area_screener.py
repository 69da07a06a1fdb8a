"""SourceAreaScreener: where the soil mantle can fail, from the static limit of (39).

The static limit of the momentum balance (39) of Iverson & Denlinger (2001) is
(50); with ``k = 1`` it is (51), a "method of columns" for irregular 3-D slopes,
and on a plane it is the infinite-slope balance (52). This module evaluates that
balance on a Landlab raster for candidate failure layers within
``soil__depth`` and moves the unstable layers into ``mass_flow__thickness``,
where :class:`~landlab_coulomb.CoulombMixtureFlow` can run them out.
``docs/screening.md`` derives the discretisation and the parameter mappings.
Only numpy is used: there is nothing to compile.
"""

import numpy as np
from landlab import Component, FieldError, RasterModelGrid

from .coulomb_mixture_flow import IVERSON_DENLINGER_2001
from .parameters import (
    DENOMINATOR_FLOOR,
    MAX_FRICTION_ANGLE,
    checked_flag,
    checked_number,
    node_values,
)

#: Density of water (kg/m3): the default pore-fluid density.
WATER_DENSITY = 1000.0

#: Most candidate failure depths a screening may try.
MAX_FAILURE_DEPTH_COUNT = 100

#: Factor of safety where nothing drives (a horizontal free surface) or there is
#: no soil: such a node is never unstable.
NO_DRIVING_FACTOR_OF_SAFETY = np.inf


def _is_number_like(value):
    return not isinstance(value, (str, bytes, bool, np.bool_))


def _friction_angle(value, name, number_of_nodes):
    """A friction angle (degrees) per node, in [0, MAX_FRICTION_ANGLE] as for
    the flow component."""
    return node_values(
        value,
        name,
        number_of_nodes,
        f"[0, {MAX_FRICTION_ANGLE:g}] degrees",
        lambda x: (x >= 0.0) & (x <= MAX_FRICTION_ANGLE),
    )


def _depth_fraction(depth_fraction):
    return checked_number(
        depth_fraction, "depth_fraction", "(0, 1]", lambda x: 0.0 < x <= 1.0
    )


def _fluid_to_mixture_density(mixture_density, fluid_density):
    rho = np.asarray(mixture_density, dtype=float)
    if not np.all(np.isfinite(rho)) or np.any(rho <= 0.0):
        raise ValueError("mixture_density: must be in (0, inf) kg/m3")
    rho_w = checked_number(
        fluid_density, "fluid_density", "[0, inf) kg/m3", lambda x: x >= 0
    )
    if np.any(rho_w > rho):
        raise ValueError(
            "fluid_density: must be in [0, mixture_density] kg/m3 (a pore fluid "
            "denser than the mixture would make lambda > 1)"
        )
    return rho_w / rho


def pore_pressure_ratio_from_water_table(
    water_table_height,
    soil_depth,
    depth_fraction=1.0,
    mixture_density=2000.0,
    fluid_density=WATER_DENSITY,
):
    """Basal pore-pressure ratio ``lambda`` under a slope-parallel water table.

    The water table stands ``h_w`` (vertically) above the base of a soil column
    of vertical thickness ``h``, and seepage is parallel to the slope, as in the
    Dupuit approximation of Landlab's ``GroundwaterDupuitPercolator`` (whose
    ``aquifer__thickness`` is ``h_w`` when its aquifer base is the base of the
    soil). For a failure plane at depth ``d = depth_fraction * h`` below the
    surface, parallel to the slope, the water table stands
    ``m = clip(h_w - (h - d), 0, d)`` above it, and (``docs/screening.md``)

        lambda = p_bed / sigma_0 = (rho_w / rho) m / d,

    the ratio of the hydrostatic pressure of slope-parallel seepage,
    ``rho_w g m cos^2(theta)``, to the static normal stress
    ``rho g d cos^2(theta)``. At the base of the column (``d = h``) it is
    ``rho_w h_w / (rho h)``.

    Parameters
    ----------
    water_table_height : float or array of float
        ``h_w`` (m), in [0, ``soil_depth``].
    soil_depth : float or array of float
        ``h`` (m, >= 0), vertical.
    depth_fraction : float, optional
        ``d / h`` of the failure plane, in (0, 1].
    mixture_density : float or array of float, optional
        ``rho`` (kg/m3, > 0), the bulk density of the wet soil.
    fluid_density : float, optional
        ``rho_w`` (kg/m3), in [0, ``mixture_density``].

    Returns
    -------
    float or ndarray
        ``lambda`` in [0, 1]; 0 where ``soil_depth`` is 0.

    Examples
    --------
    A water table half way up a 2 m soil: at its base ``lambda`` is
    ``(1000 / 2000) * 1 / 2``; a plane 1 m deep is at the water table.

    >>> pore_pressure_ratio_from_water_table(1.0, 2.0)
    0.25
    >>> pore_pressure_ratio_from_water_table(1.0, 2.0, depth_fraction=0.5)
    0.0
    """
    density_ratio = _fluid_to_mixture_density(mixture_density, fluid_density)
    fraction = _depth_fraction(depth_fraction)
    h = np.asarray(soil_depth, dtype=float)
    h_w = np.asarray(water_table_height, dtype=float)
    if not np.all(np.isfinite(h)) or np.any(h < 0.0):
        raise ValueError("soil_depth: must be finite and in [0, inf) m")
    if (
        not np.all(np.isfinite(h_w))
        or np.any(h_w < 0.0)
        or np.any(h_w > h + 1e-12 * (1.0 + h))
    ):
        raise ValueError("water_table_height: must be in [0, soil_depth] m")
    h_w = np.minimum(h_w, h)
    ratio = _ratio_below_water_table(h_w, h, fraction, density_ratio)
    return float(ratio) if ratio.ndim == 0 else ratio


def pore_pressure_ratio_from_relative_wetness(
    relative_wetness,
    depth_fraction=1.0,
    mixture_density=2000.0,
    fluid_density=WATER_DENSITY,
):
    """``lambda`` from the relative wetness ``w`` of Landlab's LandslideProbability.

    ``LandslideProbability`` (SINMAP, Pack et al. 1998) writes
    ``soil__mean_relative_wetness``, ``w = h_w / h`` in [0, 1]: the height of a
    slope-parallel water table as a fraction of the soil thickness. Its factor
    of safety ``FS = (C + cos(theta) (1 - w r) tan(phi)) / sin(theta)``, with
    ``r = rho_w / rho_s``, is the infinite-slope limit of the screener with

        lambda = w r = w rho_w / rho

    at the base of the soil; at a shallower plane (``depth_fraction = f``) the
    water table stands ``max(0, w - 1 + f) h`` above it, as in
    :func:`pore_pressure_ratio_from_water_table`. ``LandslideProbability``
    takes ``r = 0.5`` whatever its ``soil__density``: pass
    ``fluid_density = 0.5 * mixture_density`` to reproduce it.

    Parameters
    ----------
    relative_wetness : float or array of float
        ``w``, in [0, 1].
    depth_fraction : float, optional
        Depth of the failure plane as a fraction of the soil depth, in (0, 1].
    mixture_density : float or array of float, optional
        ``rho`` (kg/m3, > 0).
    fluid_density : float, optional
        ``rho_w`` (kg/m3), in [0, ``mixture_density``].

    Returns
    -------
    float or ndarray
        ``lambda`` in [0, 1].

    Examples
    --------
    >>> pore_pressure_ratio_from_relative_wetness(1.0)
    0.5
    >>> pore_pressure_ratio_from_relative_wetness(0.75, depth_fraction=0.5)
    0.25
    """
    density_ratio = _fluid_to_mixture_density(mixture_density, fluid_density)
    fraction = _depth_fraction(depth_fraction)
    w = np.asarray(relative_wetness, dtype=float)
    if not np.all(np.isfinite(w)) or np.any(w < 0.0) or np.any(w > 1.0):
        raise ValueError("relative_wetness: must be in [0, 1]")
    ratio = _ratio_below_water_table(w, np.ones_like(w), fraction, density_ratio)
    return float(ratio) if ratio.ndim == 0 else ratio


def _ratio_below_water_table(water_table_height, soil_depth, fraction, density_ratio):
    """``(rho_w / rho) clip(h_w - (1 - f) h, 0, f h) / (f h)``; 0 where h = 0."""
    depth = fraction * soil_depth
    above = np.clip(water_table_height - (soil_depth - depth), 0.0, depth)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(depth > 0.0, density_ratio * above / depth, 0.0)
    return np.clip(ratio, 0.0, 1.0)


class SourceAreaScreener(Component):
    """Static stability of the soil mantle: where a mass flow can start.

    Evaluates, node by node, the static limit of the momentum balance (39) of
    Iverson & Denlinger (2001), that is (50) with the lateral stress coefficient
    ``k = 1`` of (51) (the paper's choice for static states), for candidate
    failure layers within ``soil__depth``. A candidate layer is the top
    ``d = f h`` of the soil (``h`` its vertical depth, ``f`` in
    ``1/n, 2/n, ..., 1`` for ``n = failure_depth_count``); its base, at
    ``b = z - d``, is the failure surface. Each column of the layer feels

    - its weight, whose component along the failure surface drives it down the
      steepest descent of ``b``;
    - the lateral (hydrostatic, ``k = 1``) pressure of its neighbours,
      ``-sigma_b grad(d)`` per unit horizontal area: the lateral support of
      (51)'s ``dh/dx`` term. With gravity it makes the net tangential force
      point down the steepest descent of the free surface ``z``, and on a
      profile along the fall line it depends on the surface slope only;
    - basal Coulomb resistance ``(1 - lambda) tan(phi_bed)`` times the
      bed-normal stress ``sigma_b``, plus an optional ``cohesion``;
    - the transverse Coulomb shear of the paper's (51),
      ``sin(phi_int) |d((1 - lambda) h_n)/dn|`` per unit normal stress, ``n``
      the bed-tangent direction across the incipient motion and ``h_n`` the
      bed-normal thickness; taken as resisting, as the paper assumes after (50).

    The factor of safety ``F`` is the resistance over the net tangential force
    (both per unit bed-normal force). ``mass_flow__factor_of_safety`` is the
    smallest ``F`` over the candidate depths, and ``mass_flow__release_thickness``
    the deepest candidate layer with ``F < factor_of_safety_threshold``.
    :meth:`release` moves that layer into ``mass_flow__thickness``.

    On an infinite plane of slope ``theta`` with a uniform layer,
    ``F = (1 - lambda) tan(phi_bed) / tan(theta)``: the infinite-slope limit of
    (52), and the cohesionless factor of safety of Landlab's
    ``LandslideProbability`` with ``lambda = w rho_w / rho``. A profile of (53),
    ``dH/dx = Theta = tan(theta) - (1 - lambda) tan(phi_bed)`` with ``H`` the
    vertical thickness and ``x`` horizontal, is at limiting equilibrium,
    ``F = 1``, at every depth. Where the free surface is horizontal nothing
    drives and ``F = inf``, as where there is no soil; nodes that are not core
    nodes are not screened (``F = inf``, nothing released).

    The basal pore-pressure ratio ``lambda = p_bed / sigma_0`` comes from one of
    ``pore_pressure_ratio`` (the same at every depth), ``water_table_height``
    (e.g. ``"aquifer__thickness"`` of ``GroundwaterDupuitPercolator``) or
    ``relative_wetness`` (e.g. ``"soil__mean_relative_wetness"`` of
    ``LandslideProbability``); the last two give ``lambda`` at depth ``d`` from
    a slope-parallel water table (:func:`pore_pressure_ratio_from_water_table`).
    Each may be a float, a node array, or the name of a node field, which is
    re-read at every call. With none of them, ``lambda = 0``.

    Fields are checked at construction and at every call; bad input raises a
    ``ValueError`` (or a landlab ``FieldError`` for a missing field) that names
    the parameter or field and its allowed range, before any field changes.

    Parameters
    ----------
    grid : RasterModelGrid
        The grid, with node fields ``topographic__elevation`` and
        ``soil__depth``, and optionally ``bedrock__elevation``.
    bed_friction_angle : float or array of float, optional
        Basal friction angle ``phi_bed`` of the failure surface (degrees, in
        [0, 70]).
    internal_friction_angle : float or array of float, optional
        Internal friction angle ``phi_int`` (degrees, in [0, 70]) of the
        transverse shear.
    mixture_density : float or array of float, optional
        Bulk density ``rho`` of the wet soil, the mixture (kg/m3, > 0).
    pore_pressure_ratio : float, array of float or str, optional
        ``lambda`` in [0, 1] at the base of every candidate layer, or the name of
        a node field that holds it.
    water_table_height : float, array of float or str, optional
        Vertical height ``h_w`` (m, in [0, soil__depth]) of a slope-parallel
        water table above the base of the soil, or the name of a node field that
        holds it, e.g. ``"aquifer__thickness"``.
    relative_wetness : float, array of float or str, optional
        ``w = h_w / h`` in [0, 1], or the name of a node field that holds it,
        e.g. ``"soil__mean_relative_wetness"``.
    fluid_density : float, optional
        Pore-fluid density ``rho_w`` (kg/m3, in [0, mixture_density]), used with
        ``water_table_height`` or ``relative_wetness``.
    cohesion : float or array of float, optional
        Cohesion ``C`` of the failure surface (Pa, >= 0), root and soil
        together. Not in the paper: it adds ``C / sigma_b`` to the resistance.
    transverse_shear : bool, optional
        Include the transverse Coulomb shear (the ``sin(phi_int)`` term of
        (51)). False is the more conservative screening.
    failure_depth_count : int, optional
        Number ``n`` of candidate failure depths, ``f h`` for
        ``f = 1/n, ..., 1`` (in [1, 100]).
    factor_of_safety_threshold : float, optional
        A candidate layer is unstable where ``F`` is below this (in (0, 10]).
    g : float, optional
        Gravitational acceleration (m/s2, in (0, 100]).

    Examples
    --------
    A 30 degree plane mantled by 1 m of soil, with ``phi_bed = 35`` degrees;
    the lower half of the hillslope is wet (``lambda = 0.3``).

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> from landlab_coulomb.source_area_screener import SourceAreaScreener
    >>> grid = RasterModelGrid((6, 8), xy_spacing=2.0)
    >>> slope = np.tan(np.radians(30.0))
    >>> z = grid.add_field("topographic__elevation", -slope * grid.x_of_node)
    >>> soil = grid.add_ones("soil__depth", at="node")
    >>> wet = np.where(grid.x_of_node > 7.0, 0.3, 0.0)
    >>> screener = SourceAreaScreener(
    ...     grid, bed_friction_angle=35.0, pore_pressure_ratio=wet
    ... )
    >>> screener.run_one_step()
    >>> fs = grid.at_node["mass_flow__factor_of_safety"].reshape(grid.shape)
    >>> fs[2, 1:7].round(3)
    array([1.213, 1.213, 1.213, 0.849, 0.849, 0.849])

    That is ``(1 - lambda) tan(35) / tan(30)``. :meth:`release` moves the
    unstable soil into ``mass_flow__thickness`` and returns its volume (m3);
    the released material's ``lambda`` is kept for the flow.

    >>> float(screener.release())
    48.0
    >>> grid.at_node["mass_flow__thickness"].reshape(grid.shape)[2]
    array([0., 0., 0., 0., 1., 1., 1., 0.])
    >>> screener.released_pore_pressure_ratio.reshape(grid.shape)[2]
    array([0. , 0. , 0. , 0. , 0.3, 0.3, 0.3, 0. ])

    Screened again, the scar is stable: no soil is left there. The column at
    its head is now undercut by the 1 m scarp, so a failure can retrogress if
    screening and release are repeated.

    >>> screener.run_one_step()
    >>> fs[2, 1:7].round(3)
    array([1.213, 1.213, 0.846,   inf,   inf,   inf])

    References
    ----------
    **Required Software Citation(s) Specific to this Component**

    Iverson, R. M., & Denlinger, R. P. (2001). Flow of variably fluidized granular
    masses across three-dimensional terrain: 1. Coulomb mixture theory. Journal of
    Geophysical Research, 106(B1), 537-552. https://doi.org/10.1029/2000JB900329

    **Additional References**

    Hungr, O., Salgado, F. M., & Byrne, P. M. (1989). Evaluation of a
    three-dimensional method of slope stability analysis. Canadian Geotechnical
    Journal, 26(4), 679-686.

    Pack, R. T., Tarboton, D. G., & Goodwin, C. N. (1998). The SINMAP approach to
    terrain stability mapping. 8th Congress of the International Association of
    Engineering Geology, Vancouver.

    Strauch, R., Istanbulluoglu, E., Nudurupati, S. S., Bandaragoda, C.,
    Gasparini, N. M., & Tucker, G. E. (2018). A hydroclimatological approach to
    predicting regional landslide probability using Landlab. Earth Surface
    Dynamics, 6(1), 49-75.

    Litwin, D. G., Tucker, G. E., Barnhart, K. R., & Harman, C. J. (2020).
    GroundwaterDupuitPercolator: A Landlab component for groundwater flow.
    Journal of Open Source Software, 5(46), 1935.
    """

    _name = "SourceAreaScreener"

    _unit_agnostic = False

    _cite_as = IVERSON_DENLINGER_2001

    _info = {
        "topographic__elevation": {
            "dtype": float,
            "intent": "inout",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "Land surface topographic elevation",
        },
        "soil__depth": {
            "dtype": float,
            "intent": "inout",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "Depth of soil or weathered bedrock",
        },
        "bedrock__elevation": {
            "dtype": float,
            "intent": "in",
            "optional": True,
            "units": "m",
            "mapping": "node",
            "doc": "elevation of the bedrock surface",
        },
        "aquifer__thickness": {
            "dtype": float,
            "intent": "in",
            "optional": True,
            "units": "m",
            "mapping": "node",
            "doc": "thickness of saturated zone",
        },
        "soil__mean_relative_wetness": {
            "dtype": float,
            "intent": "in",
            "optional": True,
            "units": "None",
            "mapping": "node",
            "doc": (
                "Indicator of soil wetness; relative depth perched water table "
                "within the soil layer"
            ),
        },
        "mass_flow__thickness": {
            "dtype": float,
            "intent": "inout",
            "optional": True,
            "units": "m",
            "mapping": "node",
            "doc": "Vertical thickness of the flowing grain-fluid mixture",
        },
        "mass_flow__factor_of_safety": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "-",
            "mapping": "node",
            "doc": (
                "Smallest factor of safety (basal resistance over net driving "
                "shear, static limit of (39)) over the candidate failure depths; "
                "inf where nothing drives or there is no soil"
            ),
        },
        "mass_flow__release_thickness": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": (
                "Vertical thickness of the deepest unstable candidate layer of "
                "soil (0 where every candidate is stable)"
            ),
        },
    }

    def __init__(
        self,
        grid,
        bed_friction_angle=30.0,
        internal_friction_angle=35.0,
        mixture_density=2000.0,
        pore_pressure_ratio=None,
        water_table_height=None,
        relative_wetness=None,
        fluid_density=WATER_DENSITY,
        cohesion=0.0,
        transverse_shear=True,
        failure_depth_count=4,
        factor_of_safety_threshold=1.0,
        g=9.80665,
    ):
        super().__init__(grid)
        if not isinstance(grid, RasterModelGrid):
            raise ValueError(
                "grid: SourceAreaScreener needs a RasterModelGrid, "
                f"not {type(grid).__name__}"
            )
        nodes = grid.number_of_nodes
        self._shape = grid.shape
        self._dx = float(grid.dx)
        self._dy = float(grid.dy)
        status = np.asarray(grid.status_at_node)
        self._usable = (status != grid.BC_NODE_IS_CLOSED).reshape(self._shape)
        self._core = np.zeros(nodes, dtype=bool)
        self._core[grid.core_nodes] = True

        self._tan_bed = np.tan(
            np.radians(_friction_angle(bed_friction_angle, "bed_friction_angle", nodes))
        )
        self._sin_internal = np.sin(
            np.radians(
                _friction_angle(
                    internal_friction_angle, "internal_friction_angle", nodes
                )
            )
        )
        self._density = node_values(
            mixture_density,
            "mixture_density",
            nodes,
            "(0, inf) kg/m3",
            lambda x: x > 0.0,
        )
        self._cohesion = node_values(
            cohesion, "cohesion", nodes, "[0, inf) Pa", lambda x: x >= 0.0
        )
        self._fluid_density = checked_number(
            fluid_density, "fluid_density", "[0, inf) kg/m3", lambda x: x >= 0
        )
        if np.any(self._fluid_density > self._density):
            raise ValueError(
                "fluid_density: must be in [0, mixture_density] kg/m3 (a pore "
                "fluid denser than the mixture would make lambda > 1)"
            )
        self._gravity = checked_number(g, "g", "(0, 100] m/s2", lambda x: 0 < x <= 100)
        self._transverse_shear = checked_flag(transverse_shear, "transverse_shear")
        count = checked_number(
            failure_depth_count,
            "failure_depth_count",
            f"[1, {MAX_FAILURE_DEPTH_COUNT}] (an integer)",
            lambda x: x == int(x) and 1 <= x <= MAX_FAILURE_DEPTH_COUNT,
        )
        self._fractions = np.arange(1, int(count) + 1) / int(count)
        self._threshold = checked_number(
            factor_of_safety_threshold,
            "factor_of_safety_threshold",
            "(0, 10]",
            lambda x: 0 < x <= 10,
        )

        given = {
            name: value
            for name, value in (
                ("pore_pressure_ratio", pore_pressure_ratio),
                ("water_table_height", water_table_height),
                ("relative_wetness", relative_wetness),
            )
            if value is not None
        }
        if len(given) > 1:
            raise ValueError(
                f"{', '.join(given)}: give at most one of pore_pressure_ratio, "
                "water_table_height and relative_wetness"
            )
        self._pressure_kind, self._pressure_source = (
            next(iter(given.items())) if given else (None, None)
        )
        kind, source = self._pressure_kind, self._pressure_source
        if kind is not None and _is_number_like(source):
            if kind == "water_table_height":
                allowed, predicate = "[0, inf) m", (lambda x: x >= 0.0)
            else:
                allowed, predicate = "[0, 1]", (lambda x: (x >= 0.0) & (x <= 1.0))
            self._pressure_source = node_values(source, kind, nodes, allowed, predicate)
        elif kind is not None and not isinstance(source, str):
            raise ValueError(
                f"{kind}: must be a number, an array of one number per node, or "
                f"the name of a node field, not {source!r}"
            )

        self._factors = np.full((self._fractions.size, nodes), np.inf)
        self._released_thickness = np.zeros(nodes)
        self._released_ratio = np.zeros(nodes)
        self._release_ratio = np.zeros(nodes)

        self._read_state()  # validation is complete after this
        self.initialize_output_fields()

    # -- public API -------------------------------------------------------------

    @property
    def failure_depth_fractions(self):
        """The candidate failure depths as fractions of ``soil__depth``."""
        return self._fractions.copy()

    @property
    def factors_of_safety(self):
        """``F`` of the last screening by candidate depth, shape
        ``(failure_depth_count, number_of_nodes)``, row ``k`` for the depth
        ``failure_depth_fractions[k] * soil__depth``."""
        return self._factors.copy()

    @property
    def release_pore_pressure_ratio(self):
        """``lambda`` at the base of ``mass_flow__release_thickness`` at the last
        screening (0 where nothing is unstable)."""
        return self._release_ratio.copy()

    @property
    def released_thickness(self):
        """Vertical thickness (m) moved into ``mass_flow__thickness`` by the last
        :meth:`release` (0 before the first)."""
        return self._released_thickness.copy()

    @property
    def released_pore_pressure_ratio(self):
        """Basal ``lambda`` of the material moved by the last :meth:`release`,
        one value per node (0 where nothing was released).

        A flow component made after the release can start the material with it:
        ``CoulombMixtureFlow(grid, pore_pressure_ratio=...)`` with this array
        where the flow accepts a node array, or with
        :attr:`released_mean_pore_pressure_ratio` where it takes a float.
        """
        return self._released_ratio.copy()

    @property
    def released_mean_pore_pressure_ratio(self):
        """Thickness-weighted mean of :attr:`released_pore_pressure_ratio` over
        the material moved by the last :meth:`release` (0 if none): one
        ``lambda`` for a flow component that takes a float."""
        total = self._released_thickness.sum()
        if total <= 0.0:
            return 0.0
        return float((self._released_ratio * self._released_thickness).sum() / total)

    def run_one_step(self):
        """Screen the current fields: write ``mass_flow__factor_of_safety`` and
        ``mass_flow__release_thickness``.

        The fields (and a pore-pressure state given as a field name) are re-read
        and checked first; on bad input nothing is written.
        """
        state = self._read_state()
        factor, release, ratio = self._screen(state)
        self.initialize_output_fields()
        at_node = self._grid.at_node
        at_node["mass_flow__factor_of_safety"][:] = factor
        at_node["mass_flow__release_thickness"][:] = release
        self._release_ratio = ratio

    def release(self, flow=None):
        """Screen the current fields and move the unstable soil into the flow.

        On core nodes the deepest unstable candidate layer
        (``mass_flow__release_thickness``) is added to ``mass_flow__thickness``
        (created if absent) and taken off ``soil__depth`` and
        ``topographic__elevation``; ``bedrock__elevation`` is not changed, so
        ``bedrock__elevation + soil__depth == topographic__elevation`` holds,
        exactly, wherever it held before. The screening fields keep the result
        this release used: call :meth:`run_one_step` to screen the new surface
        (a release can undercut its neighbours).

        The basal ``lambda`` of the moved material is kept in
        :attr:`released_pore_pressure_ratio`. Given a ``flow``, the material
        goes to it through its ``add_release`` with that ``lambda``; through the
        fields alone, a ``CoulombMixtureFlow`` already running on the grid
        would take the added mass at its own ``pore_pressure_ratio`` (its rule
        for mass added without a pressure).

        Parameters
        ----------
        flow : CoulombMixtureFlow, optional
            The flow component the material is released to, on this grid.

        Returns
        -------
        float
            The released volume (m3).
        """
        if flow is not None and getattr(flow, "grid", None) is not self._grid:
            raise ValueError("flow: must be a component on this screener's grid")
        at_node = self._grid.at_node
        if "mass_flow__thickness" in at_node:
            thickness = at_node["mass_flow__thickness"]
            if thickness.dtype != np.float64 or not thickness.flags.writeable:
                raise ValueError(
                    "mass_flow__thickness: must hold writeable float64 values"
                )
            if not np.all(np.isfinite(thickness[self._core])) or np.any(
                thickness[self._core] < 0.0
            ):
                raise ValueError(
                    "mass_flow__thickness: must be finite and in [0, inf) m on "
                    "core nodes"
                )
        self.run_one_step()
        release = at_node["mass_flow__release_thickness"].copy()
        soil = at_node["soil__depth"]
        z = at_node["topographic__elevation"]
        core = self._core & (release > 0.0)
        new_soil = soil[core] - release[core]
        moved = soil[core] - new_soil
        if "bedrock__elevation" in at_node:
            bedrock = at_node["bedrock__elevation"][core]
            held = bedrock + soil[core] == z[core]
            new_z = np.where(held, bedrock + new_soil, z[core] - moved)
        else:
            new_z = z[core] - moved
        if "mass_flow__thickness" not in at_node:
            self._grid.add_zeros(
                "mass_flow__thickness",
                at="node",
                units=self._info["mass_flow__thickness"]["units"],
            )
        self._released_thickness = np.zeros(self._grid.number_of_nodes)
        self._released_thickness[core] = moved
        self._released_ratio = np.where(core, self._release_ratio, 0.0)
        soil[core] = new_soil
        z[core] = new_z
        if flow is None:
            at_node["mass_flow__thickness"][core] += moved
        else:
            flow.add_release(
                self._released_thickness, pore_pressure_ratio=self._released_ratio
            )
        return float(moved.sum()) * self._dx * self._dy

    pore_pressure_ratio_from_water_table = staticmethod(
        pore_pressure_ratio_from_water_table
    )
    pore_pressure_ratio_from_relative_wetness = staticmethod(
        pore_pressure_ratio_from_relative_wetness
    )

    # -- fields -----------------------------------------------------------------

    def _read_state(self):
        """The checked fields and pore-pressure input, as flat float arrays with
        zeros on closed nodes; raises before anything is written."""
        at_node = self._grid.at_node
        usable = self._usable.reshape(-1)
        for name in ("topographic__elevation", "soil__depth"):
            if name not in at_node:
                raise FieldError(f"{self._name} is missing required field: {name}")
            if at_node[name].dtype != np.float64:
                raise ValueError(f"{name}: must hold float64 values")
        z = np.where(usable, at_node["topographic__elevation"], 0.0)
        h = np.where(usable, at_node["soil__depth"], 0.0)
        if not np.all(np.isfinite(z)):
            raise ValueError(
                "topographic__elevation: must be finite on every node that is not "
                "closed"
            )
        if not np.all(np.isfinite(h)) or np.any(h < 0.0):
            raise ValueError(
                "soil__depth: must be finite and in [0, inf) m on every node that "
                "is not closed"
            )
        if "bedrock__elevation" in at_node:
            core = self._core
            bedrock = at_node["bedrock__elevation"][core]
            room = z[core] - bedrock
            tolerance = 1e-9 * (1.0 + np.abs(z[core]))
            if not np.all(np.isfinite(bedrock)) or np.any(h[core] > room + tolerance):
                raise ValueError(
                    "soil__depth: must be in [0, topographic__elevation - "
                    "bedrock__elevation] m on core nodes (bedrock__elevation "
                    "must be finite)"
                )
        source = self._pressure_values(h, z, usable)
        return z, h, source

    def _pressure_values(self, h, z, usable):
        """The pore-pressure input as node values (m for a water table)."""
        kind, source = self._pressure_kind, self._pressure_source
        if kind is None:
            return None
        label = kind
        if isinstance(source, str):
            if source not in self._grid.at_node:
                raise FieldError(f"{kind}: no node field named {source!r} on the grid")
            label = f"{kind} (field {source!r})"
            values = np.asarray(self._grid.at_node[source], dtype=float)
        else:
            values = source
        values = np.where(usable, values, 0.0)
        if kind == "water_table_height":
            tolerance = 1e-9 * (1.0 + np.abs(z))
            if (
                not np.all(np.isfinite(values))
                or np.any(values < 0.0)
                or np.any(values > h + tolerance)
            ):
                raise ValueError(
                    f"{label}: must be in [0, soil__depth] m on every node that "
                    "is not closed (the water table's height above the base of "
                    "the soil)"
                )
            return np.minimum(values, h)
        if not np.all(np.isfinite(values)) or np.any((values < 0.0) | (values > 1.0)):
            raise ValueError(
                f"{label}: must be in [0, 1] on every node that is not closed"
            )
        if kind == "relative_wetness":
            return values * h
        return values

    # -- the balance ------------------------------------------------------------

    def _gradient(self, values):
        """Horizontal gradient of node values: central differences, one-sided
        beside a closed node, 0 along an axis with both neighbours closed."""
        f = values.reshape(self._shape)
        usable = self._usable
        parts = []
        for axis, spacing in ((1, self._dx), (0, self._dy)):
            lower = np.zeros_like(f)
            upper = np.zeros_like(f)
            has_lower = np.zeros_like(usable)
            has_upper = np.zeros_like(usable)
            if axis == 1:
                lower[:, 1:], upper[:, :-1] = f[:, :-1], f[:, 1:]
                has_lower[:, 1:], has_upper[:, :-1] = usable[:, :-1], usable[:, 1:]
            else:
                lower[1:, :], upper[:-1, :] = f[:-1, :], f[1:, :]
                has_lower[1:, :], has_upper[:-1, :] = usable[:-1, :], usable[1:, :]
            gradient = np.where(
                has_lower & has_upper,
                (upper - lower) / (2.0 * spacing),
                np.where(
                    has_upper,
                    (upper - f) / spacing,
                    np.where(has_lower, (f - lower) / spacing, 0.0),
                ),
            )
            parts.append(gradient.reshape(-1))
        return parts

    def _pressure_ratio_at(self, fraction, h, source):
        if self._pressure_kind is None:
            return np.zeros_like(h)
        if self._pressure_kind == "pore_pressure_ratio":
            return source
        return _ratio_below_water_table(
            source, h, fraction, self._fluid_density / self._density
        )

    def _screen(self, state):
        """Factor of safety by depth; the smallest, the deepest unstable layer and
        its basal lambda."""
        z, h, source = state
        ex, ey = self._gradient(z)
        e2 = ex * ex + ey * ey
        length = np.sqrt(e2)
        driven = self._core & (length > 0.0)
        # Unit horizontal direction of incipient motion: down grad(z).
        safe = np.where(driven, length, 1.0)
        ux, uy = -ex / safe, -ey / safe
        nodes = h.size
        release = np.zeros(nodes)
        ratio_of_release = np.zeros(nodes)
        for k, fraction in enumerate(self._fractions):
            depth = fraction * h
            bx, by = self._gradient(z - depth)
            b2 = bx * bx + by * by
            be = bx * ex + by * ey
            # Net tangential force over normal force, both per unit horizontal
            # area, for the k = 1 closure (docs/screening.md).
            drive = np.sqrt((e2 + be * be) / (1.0 + b2))
            ratio = self._pressure_ratio_at(fraction, h, source)
            resist = (1.0 - ratio) * self._tan_bed
            # sigma_b = rho g_0 d, g_0 = g / (1 + grad(b) . grad(z)) floored as
            # in the flow component; only the cohesion term needs it.
            denominator = np.maximum(1.0 + be, DENOMINATOR_FLOOR)
            sigma = self._density * self._gravity * depth / denominator
            with np.errstate(divide="ignore", invalid="ignore"):
                resist = resist + np.where(
                    self._cohesion > 0.0, self._cohesion / sigma, 0.0
                )
            if self._transverse_shear:
                resist = resist + self._sin_internal * np.abs(
                    self._across_derivative((1.0 - ratio) * depth, ux, uy, bx, by, b2)
                )
            stable_by_default = ~(driven & (depth > 0.0))
            with np.errstate(divide="ignore", invalid="ignore"):
                factor = np.where(stable_by_default, np.inf, resist / drive)
            self._factors[k] = factor
            unstable = factor < self._threshold
            release = np.where(unstable, depth, release)
            ratio_of_release = np.where(unstable, ratio, ratio_of_release)
        factor = self._factors.min(axis=0)
        return factor, release, ratio_of_release

    def _across_derivative(self, values, ux, uy, bx, by, b2):
        """Along-bed derivative of ``c * values`` across the incipient motion.

        The motion is the bed-tangent ``t`` over the horizontal ``(ux, uy)``;
        ``w = n x t`` is the bed-tangent unit vector across it, and the
        derivative is ``c grad(values) . w_h`` (``c = cos`` of the bed slope,
        held at the node's value).
        """
        c = 1.0 / np.sqrt(1.0 + b2)
        tz = bx * ux + by * uy
        t_norm = np.sqrt(1.0 + tz * tz)
        wx = c * (-by * tz - uy) / t_norm
        wy = c * (ux + bx * tz) / t_norm
        qx, qy = self._gradient(values)
        return c * (qx * wx + qy * wy)
