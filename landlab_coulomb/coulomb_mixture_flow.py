"""CoulombMixtureFlow: depth-averaged grain-fluid flow over 3-D terrain.

The component solves the mass balance (19) and the momentum balance (39) of
Iverson & Denlinger (2001) on a Landlab raster, in the terrain-following frame of
``docs/theory.md``: vertical thickness ``H`` and the horizontal components ``u`` of
the bed-tangent velocity. It keeps the Landlab face of the solver: fields,
checks, and the calls a model makes; the time stepping is
:class:`~landlab_coulomb.stepper.SSPRK2Stepper`, and ``docs/numerics.md`` maps
each term of (39) to its module.
"""

import warnings

import numpy as np
from landlab import Component, RasterModelGrid

from .fv.coarse_grid import slopes_at_order_one
from .parameters import (
    DENOMINATOR_FLOOR,
    Parameters,
    check_choice,
    checked_flag,
    checked_number,
    lateral_stress_materials,
    node_values,
    tangent_of_angle,
    unit_interval,
)
from .physics.basal_drag import drag_coefficient
from .physics.basal_rheology import RHEOLOGIES
from .physics.gravity import static_normal_stress
from .physics.lateral_viscosity import kinematic_viscosity
from .physics.pore_pressure import drained_fraction
from .raster import field_scan
from .raster.neighbours import CLOSED, CORE, node_kinds
from .stepper import SSPRK2Stepper

_EARTH_PRESSURE = ("coulomb", "hydrostatic")
_AGE_FIELD = "mass_flow__pore_pressure_drainage_age"

#: The largest speed accepted in the velocity fields (m/s).
MAX_SPEED = 1000.0
_CLOSED_BOUNDARIES = ("free_slip", "rough")
_DIFFUSION_METHODS = ("series", "first_term")
_TRANSPORT_MODES = ("pressure", "ratio")


#: BibTeX of the paper, the ``_cite_as`` of the package's components.
IVERSON_DENLINGER_2001 = """
@article{iverson2001flow,
  author = {Iverson, Richard M. and Denlinger, Roger P.},
  title = {Flow of variably fluidized granular masses across three-dimensional
    terrain: 1. Coulomb mixture theory},
  journal = {Journal of Geophysical Research: Solid Earth},
  volume = {106},
  number = {B1},
  pages = {537--552},
  year = {2001},
  doi = {10.1029/2000JB900329}
}
"""


class CoulombMixtureFlow(Component):
    """Coulomb mixture flow of Iverson & Denlinger (2001) on a raster grid.

    Advances the depth-averaged mass balance (19) and momentum balance (39) of a
    grain-fluid mixture across three-dimensional terrain. The state is the
    vertical thickness ``mass_flow__thickness`` (volume per unit horizontal area,
    so that it adds directly to topography) and the horizontal components of the
    depth-averaged, bed-tangent velocity. Basal Coulomb friction with the
    pore-pressure ratio ``lambda = p_bed / sigma_0`` and basal viscous drag
    ``3 v_f mu v / h`` resist motion; material stops exactly where friction holds
    it.

    The basal pore pressure moves with the material (59) and drains normal to the
    bed (63); lateral viscous stresses act along the bed. The lateral stress of
    the solid is Coulomb's: earth pressure between the active and passive limits
    of (24)/(25), and the transverse Coulomb shear of (30), both applied as an
    implicit, bounded exchange between neighbouring cells.

    Boundaries follow ``grid.status_at_node``: closed nodes are walls, open
    (fixed-value or fixed-gradient) nodes let mass out but not in, and looped nodes
    are periodic. Thickness on boundary nodes is ignored.

    Fields are checked and re-read at every call, so a model may change them
    between calls (erosion, a new release, a replaced field); a bad value raises
    a ``ValueError`` naming the field, before anything changes. Pore pressure
    between calls follows three rules: a pressure the user writes is read as
    given (with ``mass_flow__pore_pressure_drainage_age``, as drained that far);
    a pressure of 0 under mass that has not drained means "not given", and
    ``pore_pressure_ratio`` applies (so a release after :meth:`deposit` gets it
    again); mass added without a pressure takes ``pore_pressure_ratio`` and
    mixes with what was there. Only the cells that changed get a new state. A
    deposit at rest stays at rest until a field changes: further time costs one
    step of drainage. A call's last sub-step ends exactly at the call's end, so
    one 20 s call and two 10 s calls take different sub-steps (and differ by
    the scheme's error, not by round-off).

    Parameters
    ----------
    grid : RasterModelGrid
        The grid. Fields ``topographic__elevation`` and ``mass_flow__thickness``
        must exist at nodes.
    bed_friction_angle : float or array of float, optional
        Basal friction angle ``phi_bed`` (degrees, in [0, 70]); a node array may
        vary in space.
    internal_friction_angle : float or array of float, optional
        Internal friction angle ``phi_int`` (degrees, in [0, 70]).
    mixture_density : float, optional
        Mixture density ``rho`` (kg/m3, > 0).
    fluid_viscosity : float, optional
        Pore-fluid viscosity ``mu`` (Pa s, in [0, 1e4]).
    fluid_volume_fraction : float, optional
        Fluid volume fraction ``v_f`` (in [0, 1]).
    hydraulic_diffusivity : float, optional
        Pore-pressure diffusivity ``D`` (m2/s, >= 0) of the bed-normal drainage
        (63); 0: pore pressure does not dissipate.
    pore_pressure_ratio : float or array of float, optional
        ``kappa`` in [0, 1], one value or one per node: the initial ``lambda``
        where no pore-pressure field is given, and that of mass added without
        one (:meth:`add_release` gives a release its own).
    earth_pressure : {"coulomb", "hydrostatic"}, optional
        Lateral stress closure. ``"coulomb"``: the solid's lateral stress
        coefficient lies between ``k_act`` and ``k_pass`` of (24) (both equal to
        (25) where ``phi_bed >= phi_int``): the active limit where the flow
        extends, the passive one where it compresses, and whatever value in
        between holds it where it does not deform; neighbouring columns exchange
        the transverse Coulomb shear
        (30), ``tau <= k (1 - lambda) sin(phi_int) rho g_z h^2 / 2``; closed
        boundaries carry it only if ``closed_boundaries="rough"``.
        ``"hydrostatic"``: ``k = 1`` and no
        transverse shear (the D-Claw choice; cheaper). The wave speed of the
        time step is ``sqrt(g_0 H)`` with either closure, raised to
        ``sqrt(k_eff g_0 H)`` only where ``k_act > 1`` and the excess over
        hydrostatic is explicit.
    closed_boundaries : {"free_slip", "rough"}, optional
        What closed nodes are to the transverse Coulomb shear (30) of
        ``earth_pressure="coulomb"``: ``"free_slip"`` (the default, as in
        GeoClaw and D-Claw) walls carry no shear, so a one-row strip between
        closed edges behaves as the same strip looped across; ``"rough"``
        walls resist the flow along them with the Coulomb shear, for flumes
        and channels. Either way a closed node stops the flow normal to it.
    pore_pressure_diffusion : {"series", "first_term"}, optional
        Form of (63) used for pore-pressure diffusion: the full series, or the
        paper's approximation (first term for h / sqrt(4 D t) > 0.5, else 0).
    pore_pressure_transport : {"pressure", "ratio"}, optional
        What moves with the material: the basal pore pressure itself, as (59)
        says, or the ratio ``lambda``. Without drainage (``D = 0``) a spreading
        flow keeps its source's pressure under (59), so its thin parts liquefy;
        ``"ratio"`` keeps a uniform ``kappa`` uniform instead.
    curvature : bool, optional
        Include the centripetal normal stress of (31b) in basal friction.
    lateral_viscous_stress : bool, optional
        Include the lateral viscous terms ``v_f mu h lap(v)`` of (39), written
        along the bed; closed boundaries are no-slip walls for them. They are
        explicit, so they limit the step to ``rho dx^2 / (4 v_f mu)``.
    order : {1, 2}, optional
        Spatial order of the reconstruction.
    cfl : float, optional
        Courant number in [0.01, 1).
    g : float, optional
        Gravitational acceleration (m/s2, in (0, 100]).
    dry_thickness : float, optional
        Thickness (m, >= 0) below which a cell keeps its mass but has zero
        velocity.
    backend : str or backend, optional
        The kernel set (:mod:`landlab_coulomb.backends`): ``"numba-cpu"``, or
        an object with the same operations.
    basal_rheology : {"coulomb", "voellmy"}, optional
        Basal resistance. ``"coulomb"``: the effective-stress Coulomb friction
        of (31a)/(31b), the paper's. ``"voellmy"``: that friction plus the
        turbulent resistance ``rho g |V|^2 / xi`` along the bed of Voellmy
        (1955) and Salm (1993), the form AvaFrame, r.avaflow and RAMMS use
        (D-Claw uses a Manning resistance instead). It is not a term of (39).
        It vanishes at rest, so where material stops and what holds it are
        the Coulomb friction's; moving, it bounds the speed: a uniform layer
        of bed-normal thickness ``h`` on a plane tends to ``sqrt(xi h cos(theta)
        (tan(theta) - (1 - lambda) tan(phi_bed)))``. Applied implicitly with the
        Coulomb friction (``docs/decisions/voellmy-turbulent-resistance.md``).
    turbulence_coefficient : float, optional
        Voellmy's ``xi`` (m/s2, > 0) of ``basal_rheology="voellmy"``, unused
        otherwise; a smaller ``xi`` resists more.
    terrain_metric : bool, optional
        The 3-D terrain formulation of the paper (default): ``g_0 = g / (1 +
        grad(b) . grad(eta))``, friction on the bed-normal stress, the bed
        metric in the lateral stresses, the curvature of (31b). ``False``
        solves the classical shallow-water equations on the horizontal plane
        instead: ``g_0 = g``, ``cos(theta) = 1``, no metric and no curvature,
        with the bed only in the gravity force ``-g H grad(b)``. For
        comparisons with classical solutions such as Thacker's bowl
        (``docs/decisions/classical-equations.md``), not for real terrain.

    Examples
    --------
    A 2 m thick block on flat ground with a 20 degree bed friction angle, inside
    walls, collapses and stops; no material is lost. Its margins spread, while
    its centre keeps its height, as in granular column-collapse experiments.

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> from landlab_coulomb import CoulombMixtureFlow
    >>> grid = RasterModelGrid((20, 20), xy_spacing=1.0)
    >>> grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    >>> _ = grid.add_zeros("topographic__elevation", at="node")
    >>> h = grid.add_zeros("mass_flow__thickness", at="node")
    >>> h[(abs(grid.x_of_node - 9.5) < 3) & (abs(grid.y_of_node - 9.5) < 3)] = 2.0
    >>> flow = CoulombMixtureFlow(
    ...     grid, bed_friction_angle=20.0, internal_friction_angle=30.0
    ... )
    >>> volume = flow.volume
    >>> elapsed = flow.run_until_rest(60.0)
    >>> flow.is_at_rest
    True
    >>> bool(abs(flow.volume - volume) < 1e-12 * volume)
    True
    >>> int((h > 0).sum()), float(h.max())
    (264, 2.0)

    References
    ----------
    **Required Software Citation(s) Specific to this Component**

    Iverson, R. M., & Denlinger, R. P. (2001). Flow of variably fluidized granular
    masses across three-dimensional terrain: 1. Coulomb mixture theory. Journal of
    Geophysical Research, 106(B1), 537-552. https://doi.org/10.1029/2000JB900329

    **Additional References**

    Audusse, E., Bouchut, F., Bristeau, M.-O., Klein, R., & Perthame, B. (2004).
    A fast and stable well-balanced scheme with hydrostatic reconstruction for
    shallow water flows. SIAM Journal on Scientific Computing, 25(6), 2050-2065.

    Bollermann, A., Chen, G., Kurganov, A., & Noelle, S. (2013). A well-balanced
    reconstruction of wet/dry fronts for the shallow water equations. Journal of
    Scientific Computing, 56, 267-290.

    Hintermueller, M., Ito, K., & Kunisch, K. (2002). The primal-dual active set
    strategy as a semismooth Newton method. SIAM Journal on Optimization, 13(3),
    865-888.

    Mangeney, A., Heinrich, P., & Roche, R. (2000). Analytical solution for testing
    debris avalanche numerical models. Pure and Applied Geophysics, 157,
    1081-1096.

    Salm, B. (1993). Flow, flow transition and runout distances of flowing
    avalanches. Annals of Glaciology, 18, 221-226.

    Voellmy, A. (1955). Ueber die Zerstoerungskraft von Lawinen. Schweizerische
    Bauzeitung, 73, 159-165, 212-217, 246-249, 280-285.
    """

    _name = "CoulombMixtureFlow"

    _unit_agnostic = False

    _cite_as = IVERSON_DENLINGER_2001

    _info = {
        "topographic__elevation": {
            "dtype": float,
            "intent": "in",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "Land surface topographic elevation",
        },
        "soil__depth": {
            "dtype": float,
            "intent": "inout",
            "optional": True,
            "units": "m",
            "mapping": "node",
            "doc": "Depth of soil or weathered bedrock",
        },
        "mass_flow__thickness": {
            "dtype": float,
            "intent": "inout",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "Vertical thickness of the flowing grain-fluid mixture",
        },
        "mass_flow__x_velocity": {
            "dtype": float,
            "intent": "inout",
            "optional": True,
            "units": "m/s",
            "mapping": "node",
            "doc": "x component of the depth-averaged, bed-tangent velocity",
        },
        "mass_flow__y_velocity": {
            "dtype": float,
            "intent": "inout",
            "optional": True,
            "units": "m/s",
            "mapping": "node",
            "doc": "y component of the depth-averaged, bed-tangent velocity",
        },
        "mass_flow__basal_pore_pressure": {
            "dtype": float,
            "intent": "inout",
            "optional": True,
            "units": "Pa",
            "mapping": "node",
            "doc": "Pore-fluid pressure at the base of the flowing mixture",
        },
        "mass_flow__pore_pressure_drainage_age": {
            "dtype": float,
            "intent": "inout",
            "optional": True,
            "units": "-",
            "mapping": "node",
            "doc": (
                "Drainage age D t / h^2 of the basal pore pressure, (63): a "
                "layer of this age has drained as far as a fresh one of its "
                "thickness in t (kept so that a run can be resumed)"
            ),
        },
        "mass_flow__max_thickness": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "Largest vertical flow thickness since the maxima were reset",
        },
        "mass_flow__max_speed": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "m/s",
            "mapping": "node",
            "doc": "Largest along-bed flow speed since the maxima were reset",
        },
    }

    def __init__(
        self,
        grid,
        bed_friction_angle=30.0,
        internal_friction_angle=35.0,
        mixture_density=2000.0,
        fluid_viscosity=0.0,
        fluid_volume_fraction=0.4,
        hydraulic_diffusivity=0.0,
        pore_pressure_ratio=0.0,
        earth_pressure="coulomb",
        closed_boundaries="free_slip",
        pore_pressure_diffusion="series",
        pore_pressure_transport="pressure",
        curvature=True,
        lateral_viscous_stress=True,
        order=2,
        cfl=0.45,
        g=9.80665,
        dry_thickness=1e-6,
        backend="numba-cpu",
        basal_rheology="coulomb",
        turbulence_coefficient=500.0,
        terrain_metric=True,
    ):
        super().__init__(grid)
        if not isinstance(grid, RasterModelGrid):
            raise ValueError(
                f"grid: CoulombMixtureFlow needs a RasterModelGrid, "
                f"not {type(grid).__name__}"
            )
        shape = grid.shape
        self._shape = shape
        self._dx = float(grid.dx)
        self._dy = float(grid.dy)
        self._kinds = node_kinds(grid.status_at_node, shape)
        nodes = grid.number_of_nodes

        tan_bed_friction = tangent_of_angle(
            bed_friction_angle, "bed_friction_angle", nodes, shape
        )
        tan_internal_friction = tangent_of_angle(
            internal_friction_angle, "internal_friction_angle", nodes, shape
        )
        density = checked_number(
            mixture_density, "mixture_density", "(0, inf)", lambda x: x > 0
        )
        viscosity = checked_number(
            fluid_viscosity, "fluid_viscosity", "[0, 1e4] Pa s", lambda x: 0 <= x <= 1e4
        )
        volume_fraction = checked_number(
            fluid_volume_fraction, "fluid_volume_fraction", "[0, 1]", unit_interval
        )
        diffusivity = checked_number(
            hydraulic_diffusivity, "hydraulic_diffusivity", "[0, inf)", lambda x: x >= 0
        )
        self._kappa = node_values(
            pore_pressure_ratio, "pore_pressure_ratio", nodes, "[0, 1]",
            unit_interval, shape,
        )  # fmt: skip
        if np.ndim(pore_pressure_ratio) == 0:
            # One value: no array per node is kept.
            self._kappa = np.broadcast_to(self._kappa[0, 0], shape)
        gravity = checked_number(g, "g", "(0, 100] m/s2", lambda x: 0 < x <= 100)
        cfl = checked_number(cfl, "cfl", "[0.01, 1)", lambda x: 0.01 <= x < 1)
        dry_thickness = checked_number(
            dry_thickness, "dry_thickness", "[0, inf)", lambda x: x >= 0
        )
        check_choice(earth_pressure, "earth_pressure", _EARTH_PRESSURE)
        check_choice(closed_boundaries, "closed_boundaries", _CLOSED_BOUNDARIES)
        check_choice(
            pore_pressure_diffusion, "pore_pressure_diffusion", _DIFFUSION_METHODS
        )
        if isinstance(order, (bool, np.bool_)):
            raise ValueError(f"order: must be one of (1, 2), not {order!r}")
        check_choice(order, "order", (1, 2))
        curvature = checked_flag(curvature, "curvature")
        terrain_metric = checked_flag(terrain_metric, "terrain_metric")
        check_choice(basal_rheology, "basal_rheology", tuple(RHEOLOGIES))
        turbulence_coefficient = checked_number(
            turbulence_coefficient, "turbulence_coefficient", "(0, inf) m/s2",
            lambda x: x > 0,
        )  # fmt: skip
        lateral_viscous_stress = checked_flag(
            lateral_viscous_stress, "lateral_viscous_stress"
        )
        check_choice(
            pore_pressure_transport, "pore_pressure_transport", _TRANSPORT_MODES
        )
        coulomb = earth_pressure == "coulomb"
        self._parameters = Parameters(
            order=int(order),
            curvature=bool(curvature),
            pressure_mode=pore_pressure_transport == "pressure",
            first_term=pore_pressure_diffusion == "first_term",
            density=density,
            gravity=gravity,
            dry_thickness=dry_thickness,
            dx=self._dx,
            dy=self._dy,
            diffusivity=diffusivity,
            drag_coefficient=drag_coefficient(volume_fraction, viscosity, density),
            viscosity=(
                kinematic_viscosity(volume_fraction, viscosity, density)
                if lateral_viscous_stress
                else 0.0
            ),
            denominator_floor=DENOMINATOR_FLOOR,
            rheology=RHEOLOGIES[basal_rheology],
            rough_walls=closed_boundaries == "rough",
            inverse_turbulence_coefficient=1.0 / turbulence_coefficient,
        )
        self._warned_coarse = False
        self._stepper = SSPRK2Stepper(
            self._kinds,
            self._parameters,
            lateral_stress_materials(tan_bed_friction, tan_internal_friction, coulomb),
            cfl,
            internal_stress=coulomb,
            backend=backend,
            terrain_metric=terrain_metric,
        )
        stepper = self._stepper
        interior = np.zeros(self._shape, dtype=bool)
        interior[1:-1, 1:-1] = self._kinds[1:-1, 1:-1] == CLOSED
        if stepper.looped and np.any(interior.reshape(-1)[stepper.twin]):
            # The ghost would be a copy of a wall
            # (docs/decisions/looped-ghost-copies.md).
            raise ValueError(
                "status_at_node: a closed interior node lies on a row or column "
                "that a looped boundary copies (column 1 or ncols - 2, row 1 or "
                "nrows - 2); close it elsewhere or do not loop that axis"
            )
        self._first_term = pore_pressure_diffusion == "first_term"
        self._allocate()
        self._check_fields()
        self._bind_fields()
        core = self._kinds == CORE
        given = "mass_flow__basal_pore_pressure" in grid.at_node
        self._read_pore_pressure(core, core if given else np.zeros_like(core))

        # Validation is complete: from here on the grid may be changed.
        self.initialize_output_fields()
        optional = ["mass_flow__x_velocity", "mass_flow__y_velocity"]
        optional += ["mass_flow__basal_pore_pressure"]
        if diffusivity > 0.0:
            optional.append(_AGE_FIELD)
        for name in optional:
            if name not in grid.at_node:
                grid.add_zeros(name, at="node", units=self._info[name]["units"])
        self._bind_fields()
        nrows, ncols = shape
        self._write_pore_pressure((0, nrows, 0, ncols))
        self._remember_fields()

    # -- public API -------------------------------------------------------------

    @property
    def time(self):
        """Simulated seconds since the component was made; settable (s, >= 0),
        e.g. to the saved time of a run that a new component continues from
        its fields."""
        return self._stepper.time

    @time.setter
    def time(self, value):
        self._stepper.time = checked_number(
            value, "time", "[0, inf) s", lambda x: x >= 0.0
        )

    @property
    def volume(self):
        """Volume of the flowing mixture on the core nodes (m3)."""
        h = self._grid.at_node["mass_flow__thickness"]
        return float(h[self._grid.core_nodes].sum()) * self._dx * self._dy

    @property
    def outflow_volume(self):
        """Volume (m3) that has left through open boundaries."""
        return self._stepper.outflow

    @property
    def is_at_rest(self):
        """True if the last sub-step changed no thickness and left every velocity 0.

        With the Coulomb closure also when the cells it left moving could all
        be held by a static state (their friction and their held neighbours'
        earth pressure, within (24)); it then stopped them
        (``docs/decisions/rest-by-static-admissibility.md``). False before the
        first step: a release starts at rest but is not a deposit.
        Pore-pressure diffusion in a static deposit is not motion.
        """
        return self._stepper.is_at_rest

    @property
    def pore_pressure_clip_count(self):
        """How often the pore-pressure ratio was clipped to [0, 1] since creation."""
        return self._stepper.pore_pressure_clips

    @property
    def unsettled_projection_count(self):
        """How many grid lines' internal-stress projections did not settle
        since creation and took the approximate, energy-safe fallback; 0 in
        every verification case."""
        return self._stepper.unsettled_projections

    @property
    def substep_count(self):
        """Internal SSP-RK2 sub-steps taken since creation (redone ones excluded)."""
        return self._stepper.substeps

    @property
    def redone_step_count(self):
        """Sub-steps redone with a smaller step because a stage broke CFL 1."""
        return self._stepper.redone_steps

    def calc_time_step(self):
        """Largest stable time step (s) for the current state (CFL condition).

        Returns ``inf`` when nothing is wet.
        """
        self._sync_from_fields()
        return self._stepper.calc_time_step()

    def run_one_step(self, dt):
        """Advance the flow by ``dt`` seconds, sub-stepping internally.

        Parameters
        ----------
        dt : float
            Duration (s, >= 0).
        """
        dt = checked_number(dt, "dt", "[0, inf)", lambda x: x >= 0)
        self._advance(dt, stop_at_rest=False)

    def run_until_rest(self, max_time):
        """Run until the first sub-step after which :attr:`is_at_rest` holds.

        Parameters
        ----------
        max_time : float
            Most simulated seconds to run (>= 0).

        Returns
        -------
        float
            The simulated seconds that were run.
        """
        max_time = checked_number(max_time, "max_time", "[0, inf)", lambda x: x >= 0)
        return self._advance(max_time, stop_at_rest=True)

    def deposit(self):
        """Add the flow thickness to the topography and zero the flow.

        The thickness on core nodes is added to ``topographic__elevation`` and, if
        it exists, to ``soil__depth``; thickness, velocity and pore pressure are
        then set to zero. Mass released later on the same grid takes
        ``pore_pressure_ratio`` again (see :attr:`is_at_rest` and the class
        docstring on fields between calls).
        """
        at_node = self._grid.at_node
        core = self._grid.core_nodes
        thickness = at_node["mass_flow__thickness"]
        at_node["topographic__elevation"][core] += thickness[core]
        if "soil__depth" in at_node:
            at_node["soil__depth"][core] += thickness[core]
        for name in (
            "mass_flow__thickness",
            "mass_flow__x_velocity",
            "mass_flow__y_velocity",
            "mass_flow__basal_pore_pressure",
            _AGE_FIELD,
        ):
            if name in at_node:
                at_node[name][core] = 0.0
        for plane in self._stepper.scalars:
            plane.reshape(-1)[core] = 0.0
        for written in (self._written_pressure, self._written_ratio):
            written.reshape(-1)[core] = 0.0
        self._remember_fields()
        self._stepper.is_at_rest = False

    def add_release(self, thickness, pore_pressure_ratio=None):
        """Add released material on core nodes, with its own pore pressure.

        The added material is undrained, with ``lambda`` = ``pore_pressure_ratio``
        (``kappa`` if not given); where mass is already there the two mix like
        pressures, ``lambda = (H_old lambda_old + H_added lambda_added) / H`` with
        ``lambda_old`` the current (drained) ratio, and the mixture starts
        undrained. Works on a new or a running component, before or after
        :meth:`deposit`.

        Parameters
        ----------
        thickness : float or array of float
            Vertical thickness to add (m, >= 0), one value per node (or one for
            every core node); it must be 0 on boundary nodes.
        pore_pressure_ratio : float or array of float, optional
            ``lambda`` of the added material, in [0, 1].

        Returns
        -------
        float
            The added volume (m3).

        Examples
        --------
        >>> from landlab import RasterModelGrid
        >>> grid = RasterModelGrid((5, 5))
        >>> _ = grid.add_zeros("topographic__elevation", at="node")
        >>> _ = grid.add_zeros("mass_flow__thickness", at="node")
        >>> flow = CoulombMixtureFlow(grid, pore_pressure_ratio=0.2)
        >>> release = np.zeros(grid.number_of_nodes)
        >>> release[12] = 2.0
        >>> flow.add_release(release, pore_pressure_ratio=0.6)
        2.0
        >>> p = grid.at_node["mass_flow__basal_pore_pressure"][12]
        >>> print(round(p / (2000.0 * 9.80665 * 2.0), 12))
        0.6
        """
        nodes = self._grid.number_of_nodes
        shape = self._shape
        added = node_values(
            thickness, "thickness", nodes, "[0, inf) m", lambda x: x >= 0.0, shape
        )
        ratio_added = self._kappa
        if pore_pressure_ratio is not None:
            ratio_added = node_values(
                pore_pressure_ratio, "pore_pressure_ratio", nodes, "[0, 1]",
                unit_interval, shape,
            )  # fmt: skip
        core = self._kinds == CORE
        if np.ndim(thickness) == 0:
            added = np.where(core, added, 0.0)
        elif np.any(added[~core] > 0.0):
            raise ValueError("thickness: must be 0 on boundary nodes")
        self._sync_from_fields()
        cells = core & (added > 0.0)
        if not np.any(cells):
            return 0.0
        stepper = self._stepper
        at_node = self._grid.at_node
        sigma_old = self._static_normal_stress()
        pressure = at_node["mass_flow__basal_pore_pressure"].reshape(shape)
        ratio_old = np.where(sigma_old > 0.0, pressure / np.where(
            sigma_old > 0.0, sigma_old, 1.0), 0.0)  # fmt: skip
        old = stepper.thickness.copy()
        stepper.thickness[cells] += added[cells]
        ratio = (old * ratio_old + added * ratio_added) / np.where(
            cells, stepper.thickness, 1.0
        )
        if stepper.scalar_count == 0 and np.any(ratio[cells] > 0.0):
            stepper.set_scalar_count(3 if self._parameters.diffusivity > 0.0 else 1)
        if self._parameters.pressure_mode:
            ratio = ratio * self._static_normal_stress()
        stepper.scalars[0][cells] = ratio[cells]
        stepper.scalars[1:][:, cells] = 0.0
        if stepper.looped:
            stepper.copy_to_ghosts(stepper.thickness, stepper.scalars)
        stepper.is_at_rest = False
        stepper.find_wet_box()
        self._write_pore_pressure((0, shape[0], 0, shape[1]))
        self._remember_fields()
        return float(added[cells].sum() * self._parameters.dx * self._parameters.dy)

    def reset_maxima(self):
        """Start the running maxima afresh from the current state, e.g. for
        per-event hazard maps in a model that releases many events on one grid.

        A new component keeps the maxima already in the fields, so that a run
        can be resumed from saved fields; call this to start a new event.
        """
        self._sync_from_fields()
        for maximum in self._stepper.maxima:
            maximum[:] = 0.0
        nrows, ncols = self._shape
        self._stepper.record_maxima((0, nrows, 0, ncols), self._stepper.all_columns)

    # -- fields -----------------------------------------------------------------

    def _check_fields(self):
        """Check the grid's fields (at construction and at every call); raise
        before anything is changed."""
        at_node = self._grid.at_node
        for name, info in self._info.items():
            if name not in at_node:
                continue
            field = at_node[name]
            if field.dtype != np.float64:
                raise ValueError(
                    f"{name}: must hold float64 values, not {field.dtype} (convert "
                    "it with .astype(float) before adding it to the grid)"
                )
            if info["intent"] != "in" and not field.flags.writeable:
                raise ValueError(
                    f"{name}: must be writeable (the component updates it)"
                )
        found = self._scan_fields()
        if found[field_scan.BAD_BED]:
            raise ValueError(
                "topographic__elevation: must be finite on every node that is not "
                "closed"
            )
        if found[field_scan.BAD_THICKNESS]:
            raise ValueError(
                "mass_flow__thickness: must be finite and in [0, inf) on core nodes"
            )
        for name, bad in (
            ("mass_flow__x_velocity", field_scan.BAD_X_VELOCITY),
            ("mass_flow__y_velocity", field_scan.BAD_Y_VELOCITY),
        ):
            if found[bad]:
                raise ValueError(
                    f"{name}: must be finite and in [-{MAX_SPEED:g}, {MAX_SPEED:g}] "
                    "m/s on core nodes (faster than any gravity flow on Earth)"
                )
        for name, bad in (
            ("mass_flow__basal_pore_pressure", field_scan.BAD_PRESSURE),
            (_AGE_FIELD, field_scan.BAD_AGE),
        ):
            if found[bad]:
                raise ValueError(
                    f"{name}: must be finite and in [0, inf) on core nodes"
                )
        return found

    def _scan_fields(self):
        """:func:`~landlab_coulomb.raster.field_scan.scan_fields` on the grid's
        fields as they are now, against what the component last wrote."""
        at_node = self._grid.at_node

        def plane(name):
            if name not in at_node:
                return field_scan.ABSENT
            return at_node[name].reshape(self._shape)

        return field_scan.scan_fields(
            self._kinds, plane("topographic__elevation"),
            plane("mass_flow__thickness"), plane("mass_flow__x_velocity"),
            plane("mass_flow__y_velocity"), plane("mass_flow__basal_pore_pressure"),
            plane(_AGE_FIELD), self._written_bed, self._written_thickness,
            self._written_pressure, MAX_SPEED,
        )  # fmt: skip

    def _allocate(self):
        shape = self._shape
        self._bed = np.zeros(shape) if self._stepper.looped else None
        self._written_pressure = np.zeros(shape)
        self._written_ratio = np.zeros(shape)
        self._written_thickness = np.zeros(shape)
        self._written_bed = np.zeros(shape)

    def _bind_fields(self):
        """Bind the grid's fields, as they are now (a field may have been replaced
        between calls); zeros for optional ones not there yet."""
        at_node = self._grid.at_node
        topography = at_node["topographic__elevation"].reshape(self._shape)
        if self._stepper.looped:
            self._bed[:] = topography
        views = []
        for name in (
            "mass_flow__thickness",
            "mass_flow__x_velocity",
            "mass_flow__y_velocity",
            "mass_flow__max_thickness",
            "mass_flow__max_speed",
        ):
            field = at_node[name] if name in at_node else np.zeros(self._shape)
            views.append(field.reshape(self._shape))
        bed = self._bed if self._stepper.looped else topography
        self._stepper.bind(bed, *views)
        if self._stepper.looped:
            self._stepper.copy_to_ghosts(self._bed, *views[:3])

    def _remember_fields(self, box=None):
        """Keep what the component wrote, to tell the user's edits between
        calls: in ``box`` (the cells a call updated) or everywhere (None)."""
        at_node = self._grid.at_node
        nrows, ncols = self._shape
        r0, r1, c0, c1 = (0, nrows, 0, ncols) if box is None else box
        window = (slice(r0, r1), slice(c0, c1))
        self._written_thickness[window] = self._stepper.thickness[window]
        if box is None:
            self._written_bed[:] = at_node["topographic__elevation"].reshape(
                self._shape
            )

    def _read_pore_pressure(self, cells, edited):
        """The transported pore-pressure state of ``cells`` from the fields.

        Where the user wrote a pore pressure (``edited``), it is read as an
        undrained state (or drained as far as the drainage-age field says); a
        pore pressure of 0 under mass means "not given": ``kappa`` applies. Mass
        added without a pressure takes ``kappa`` and mixes with what was there.
        Cells not in ``cells`` keep their state, drainage age included.
        """
        at_node = self._grid.at_node
        stepper = self._stepper
        pressure_mode = self._parameters.pressure_mode
        thickness = stepper.thickness
        sigma0 = self._static_normal_stress()
        if "mass_flow__basal_pore_pressure" in at_node:
            pressure = at_node["mass_flow__basal_pore_pressure"].reshape(self._shape)
        else:
            pressure = np.zeros(self._shape)
        wet = cells & (sigma0 > 0.0)
        limit = sigma0 * (1.0 + 1e-9) + 1e-9
        if np.any(pressure[wet & edited] > limit[wet & edited]):
            raise ValueError(
                "mass_flow__basal_pore_pressure: must be in [0, sigma_0] on "
                "core nodes, sigma_0 = rho g_0 H being the static basal "
                "normal stress (lambda <= 1)"
            )
        age = np.zeros(self._shape)
        if _AGE_FIELD in at_node and self._parameters.diffusivity > 0.0:
            age[edited] = at_node[_AGE_FIELD].reshape(self._shape)[edited]
        # A pressure of 0 under mass that has not drained means "not given".
        given = wet & edited & ((pressure > 0.0) | (age > 0.0))
        ratio = np.where(wet & edited, self._kappa, 0.0)
        ratio[given] = self._undrained_ratio(pressure[given], age[given], sigma0[given])
        added = wet & ~edited
        if np.any(added):
            old = self._written_thickness[added]
            new = np.maximum(thickness[added], old)
            ratio[added] = (
                old * self._written_ratio[added] + (new - old) * self._kappa[added]
            ) / new
        value = ratio * sigma0 if pressure_mode else ratio
        stepper.scalars[0][cells] = value[cells]
        if self._parameters.diffusivity > 0.0:
            age = np.where(given, age, 0.0)[cells]
            stepper.scalars[1][cells] = age
            # The deficit p_ref - p_bed is the age's (the state is a function
            # of the fields, docs/decisions/drainage-age-mixing.md).
            stepper.scalars[2][cells] = value[cells] * drained_fraction(
                age, self._first_term, True
            )
        if stepper.scalar_count == 0 and np.any(stepper.scalars[0] > 0.0):
            stepper.set_scalar_count(3 if self._parameters.diffusivity > 0.0 else 1)

    def _undrained_ratio(self, pressure, age, sigma0):
        """The undrained lambda that p_bed = ``pressure`` stands for after
        drainage age ``age`` (arrays, sigma_0 > 0)."""
        fraction = drained_fraction(age, self._first_term)
        drained = fraction > 0.0
        observed = np.minimum(pressure / sigma0, 1.0)
        # Fully drained (the fraction underflows): nothing is left to drain.
        # A pressure left above a nearly drained state reads as liquefied
        # (the stage clips it to lambda = 1).
        with np.errstate(over="ignore"):
            ratio = observed / np.where(drained, fraction, 1.0)
        return np.where(drained, ratio, 0.0)

    def _write_pore_pressure(self, box):
        """p_bed = lambda sigma_0 (and the drainage age) on the box (rows r0:r1,
        columns c0:c1)."""
        r0, r1, c0, c1 = box
        if r1 <= r0:
            return
        at_node = self._grid.at_node
        stepper = self._stepper
        window = (slice(r0, r1), slice(c0, c1))
        core = self._kinds[window] == CORE
        pressure = at_node["mass_flow__basal_pore_pressure"].reshape(self._shape)
        if stepper.scalar_count:
            stepper.update_geometry(box, stepper.all_columns)
            stepper.prepare(stepper.state, box, stepper.all_columns)
            coefficients = stepper.coefficients
            sigma0 = static_normal_stress(
                self._parameters.density, coefficients.normal_gravity,
                stepper.thickness,
            )  # fmt: skip
            ratio = np.where(core, coefficients.pore_pressure_ratio[window], 0.0)
            new = np.where(core, ratio * sigma0[window], 0.0)
            # Where the field already stands for the state, it stays bit for
            # bit (docs/decisions/restart.md).
            kept = core & (sigma0[window] > 0.0)
            old, s0 = pressure[window][kept], sigma0[window][kept]
            age = stepper.scalars[1][window][kept] if stepper.scalar_count == 3 else 0.0
            value = self._undrained_ratio(old, np.broadcast_to(age, old.shape), s0)
            if self._parameters.pressure_mode:
                # A ratio that a nearly drained age made huge may overflow:
                # it then matches no state and the field is rewritten.
                with np.errstate(over="ignore"):
                    value = value * s0
            # _undrained_ratio clips at lambda = 1, so an old p_bed above the
            # new sigma_0 (a liquefied cell that thinned) would also match; it
            # is not admissible and is rewritten.
            same = (value == stepper.scalars[0][window][kept]) & (old <= s0)
            new[kept] = np.where(same, old, new[kept])
            pressure[window] = new
            self._written_ratio[window] = ratio
        else:
            pressure[window][core] = 0.0
            self._written_ratio[window][core] = 0.0
        if stepper.scalar_count == 3:
            at_node[_AGE_FIELD].reshape(self._shape)[window] = np.where(
                core, stepper.scalars[1][window], 0.0
            )
        self._written_pressure[window] = pressure[window]

    def _sync_from_fields(self):
        """Check and re-read the grid's fields: users may change them between
        calls. Local edits stay local: only the cells whose thickness or pore
        pressure changed get a new pore-pressure state."""
        found = self._check_fields()
        stepper = self._stepper
        self._bind_fields()
        changed = (
            found[field_scan.PRESSURE_EDITED] or found[field_scan.THICKNESS_EDITED]
        )
        if changed or found[field_scan.BED_EDITED] or found[field_scan.MOVING]:
            stepper.is_at_rest = False
        if changed:
            at_node = self._grid.at_node
            pressure = at_node["mass_flow__basal_pore_pressure"].reshape(self._shape)
            core = self._kinds == CORE
            edited = core & (pressure != self._written_pressure)
            cells = edited | (core & (stepper.thickness != self._written_thickness))
            self._read_pore_pressure(cells, edited)
            self._written_pressure[:] = pressure
        if stepper.looped:
            stepper.copy_to_ghosts(stepper.scalars)
        stepper.find_wet_box()
        return changed or found[field_scan.BED_EDITED]

    def _static_normal_stress(self):
        """sigma_0 = rho g_0 H on every node (Pa), from the current fields."""
        stepper = self._stepper
        nrows, ncols = self._shape
        box = (0, nrows, 0, ncols)
        stepper.update_geometry(box, stepper.all_columns)
        state = stepper.state._replace(scalars=stepper.scalars[:0])
        stepper.prepare(state, box, stepper.all_columns)
        return static_normal_stress(
            self._parameters.density, stepper.coefficients.normal_gravity,
            stepper.thickness,
        )  # fmt: skip

    def _advance(self, duration, stop_at_rest):
        edited = self._sync_from_fields()
        if self._parameters.order == 1 and not self._warned_coarse:
            self._warn_if_too_coarse_for_order_one()
        elapsed, touched = self._stepper.advance(duration, stop_at_rest)
        self._write_pore_pressure(touched)
        self._read_back_pore_pressure(touched)
        # A call changes the thickness only where it updated; the user's edits
        # may lie anywhere.
        self._remember_fields(None if edited else touched)
        return elapsed

    def _warn_if_too_coarse_for_order_one(self):
        """Warn (once) where order 1 loses over 10 % of the driving force of
        material that should slide
        (:func:`~landlab_coulomb.fv.coarse_grid.slopes_at_order_one`)."""
        stepper = self._stepper
        p = self._parameters
        thickness = stepper.thickness
        wet = (self._kinds == CORE) & (thickness > p.dry_thickness)
        if not np.any(wet):
            return
        full, kept = slopes_at_order_one(stepper.bed, thickness, p.dx, p.dy)
        pressure = self._grid.at_node["mass_flow__basal_pore_pressure"]
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = (
                (1.0 + full * full)
                * pressure.reshape(self._shape)
                / (p.density * p.gravity * thickness)
            )
        friction = (1.0 - np.clip(np.nan_to_num(ratio), 0.0, 1.0)) * (
            stepper.materials.tan_bed_friction
        )
        sliding = wet & (full > friction)
        lossy = sliding & (kept < 0.9 * full)
        volume = thickness[wet].sum()
        share = thickness[lossy].sum() / volume
        if share <= 0.01:
            return
        self._warned_coarse = True
        stalled = thickness[sliding & (kept <= friction)].sum() / volume
        kept_share = np.average(kept[lossy] / full[lossy], weights=thickness[lossy])
        warnings.warn(
            f"order=1: {100 * share:.3g} % of the wet volume should slide where "
            "the bed drops more than 0.2 H per cell (dx tan(theta) against "
            "the thickness H); there the first-order reconstruction keeps "
            f"{kept_share:.2g} of the driving force (volume-weighted), and "
            f"{100 * stalled:.3g} % cannot start at all. Use "
            "order=2, or cells with dx tan(theta) below 0.2 H "
            "(docs/decisions/order-one-on-coarse-grids.md).",
            UserWarning,
            stacklevel=3,
        )

    def _read_back_pore_pressure(self, box):
        """Take the pore-pressure state of the box back from the fields just
        written, as a component rebuilt from them would, so that a restart from
        saved fields continues to round-off (``docs/decisions/restart.md``)."""
        r0, r1, c0, c1 = box
        stepper = self._stepper
        if r1 <= r0 or stepper.scalar_count == 0:
            return
        at_node = self._grid.at_node
        cells = np.zeros(self._shape, dtype=bool)
        cells[r0:r1, c0:c1] = self._kinds[r0:r1, c0:c1] == CORE
        pressure = at_node["mass_flow__basal_pore_pressure"].reshape(self._shape)
        given = cells & (pressure > 0.0)
        if stepper.scalar_count == 3:
            given |= cells & (at_node[_AGE_FIELD].reshape(self._shape) > 0.0)
        if np.any(given):
            self._read_pore_pressure(given, given)
            if stepper.looped:
                stepper.copy_to_ghosts(stepper.scalars)
