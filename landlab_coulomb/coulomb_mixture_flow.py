"""CoulombMixtureFlow: depth-averaged grain-fluid flow over 3-D terrain.

The component solves the mass balance (19) and the momentum balance (39) of
Iverson & Denlinger (2001) on a Landlab raster, in the terrain-following frame of
``docs/theory.md``: vertical thickness ``H`` and the horizontal components ``u`` of
the bed-tangent velocity. It keeps the Landlab face of the solver: fields,
checks, and the calls a model makes; the time stepping is
:class:`~landlab_coulomb.stepper.SSPRK2Stepper`, and ``docs/numerics.md`` maps
each term of (39) to its module.
"""

import numpy as np
from landlab import Component, RasterModelGrid

from .parameters import (
    DENOMINATOR_FLOOR,
    Parameters,
    check_choice,
    checked_number,
    lateral_stress_materials,
    tangent_of_angle,
    unit_interval,
)
from .physics.basal_drag import drag_coefficient
from .physics.basal_rheology import COULOMB
from .physics.gravity import static_normal_stress
from .physics.lateral_viscosity import kinematic_viscosity
from .raster.neighbours import CLOSED, CORE, node_kinds
from .stepper import SSPRK2Stepper

_EARTH_PRESSURE = ("coulomb", "hydrostatic")
_DIFFUSION_METHODS = ("series", "first_term")
_TRANSPORT_MODES = ("pressure", "ratio")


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

    Parameters
    ----------
    grid : RasterModelGrid
        The grid. Fields ``topographic__elevation`` and ``mass_flow__thickness``
        must exist at nodes.
    bed_friction_angle : float or array of float, optional
        Basal friction angle ``phi_bed`` (degrees, in [0, 90)); a node array may
        vary in space.
    internal_friction_angle : float or array of float, optional
        Internal friction angle ``phi_int`` (degrees, in [0, 90)).
    mixture_density : float, optional
        Mixture density ``rho`` (kg/m3, > 0).
    fluid_viscosity : float, optional
        Pore-fluid viscosity ``mu`` (Pa s, >= 0).
    fluid_volume_fraction : float, optional
        Fluid volume fraction ``v_f`` (in [0, 1]).
    hydraulic_diffusivity : float, optional
        Pore-pressure diffusivity ``D`` (m2/s, >= 0) of the bed-normal drainage
        (63); 0: pore pressure does not dissipate.
    pore_pressure_ratio : float, optional
        ``kappa`` in [0, 1]: the initial ``lambda`` where no pore-pressure field is
        given.
    earth_pressure : {"coulomb", "hydrostatic"}, optional
        Lateral stress closure. ``"coulomb"``: the solid's lateral stress
        coefficient lies between ``k_act`` and ``k_pass`` of (24) (both equal to
        (25) where ``phi_bed >= phi_int``): the active limit where the flow
        extends, the passive one where it compresses, and whatever value in
        between holds it where it does not deform; neighbouring columns exchange
        the transverse Coulomb shear
        (30), ``tau <= k (1 - lambda) sin(phi_int) rho g_z h^2 / 2``; closed
        boundaries are rough walls for it. ``"hydrostatic"``: ``k = 1`` and no
        transverse shear (the D-Claw choice; cheaper, and the wave speed of the
        time step is ``sqrt(g_0 H)`` instead of ``sqrt(k_pass g_0 H)``).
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
        Courant number in (0, 1).
    g : float, optional
        Gravitational acceleration (m/s2, > 0).
    dry_thickness : float, optional
        Thickness (m, >= 0) below which a cell keeps its mass but has zero
        velocity.
    backend : str or backend, optional
        The kernel set (:mod:`landlab_coulomb.backends`): ``"numba-cpu"``, or
        an object with the same operations.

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
    """

    _name = "CoulombMixtureFlow"

    _unit_agnostic = False

    _cite_as = """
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
        "mass_flow__max_thickness": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "m",
            "mapping": "node",
            "doc": "Largest vertical flow thickness since the component was made",
        },
        "mass_flow__max_speed": {
            "dtype": float,
            "intent": "out",
            "optional": False,
            "units": "m/s",
            "mapping": "node",
            "doc": "Largest along-bed flow speed since the component was made",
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
        pore_pressure_diffusion="series",
        pore_pressure_transport="pressure",
        curvature=True,
        lateral_viscous_stress=True,
        order=2,
        cfl=0.45,
        g=9.80665,
        dry_thickness=1e-6,
        backend="numba-cpu",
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
            fluid_viscosity, "fluid_viscosity", "[0, inf)", lambda x: x >= 0
        )
        volume_fraction = checked_number(
            fluid_volume_fraction, "fluid_volume_fraction", "[0, 1]", unit_interval
        )
        diffusivity = checked_number(
            hydraulic_diffusivity, "hydraulic_diffusivity", "[0, inf)", lambda x: x >= 0
        )
        self._kappa = checked_number(
            pore_pressure_ratio, "pore_pressure_ratio", "[0, 1]", unit_interval
        )
        gravity = checked_number(g, "g", "(0, inf)", lambda x: x > 0)
        cfl = checked_number(cfl, "cfl", "(0, 1)", lambda x: 0 < x < 1)
        dry_thickness = checked_number(
            dry_thickness, "dry_thickness", "[0, inf)", lambda x: x >= 0
        )
        check_choice(earth_pressure, "earth_pressure", _EARTH_PRESSURE)
        check_choice(
            pore_pressure_diffusion, "pore_pressure_diffusion", _DIFFUSION_METHODS
        )
        check_choice(order, "order", (1, 2))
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
            rheology=COULOMB,
        )
        self._stepper = SSPRK2Stepper(
            self._kinds,
            self._parameters,
            lateral_stress_materials(tan_bed_friction, tan_internal_friction, coulomb),
            cfl,
            internal_stress=coulomb,
            backend=backend,
        )
        self._allocate()
        self._validate_fields()
        self._bind_fields()
        self._read_pore_pressure(validate=True)

        # Validation is complete: from here on the grid may be changed.
        self.initialize_output_fields()
        for name in ("mass_flow__x_velocity", "mass_flow__y_velocity"):
            if name not in grid.at_node:
                grid.add_zeros(name, at="node", units=self._info[name]["units"])
        if "mass_flow__basal_pore_pressure" not in grid.at_node:
            grid.add_zeros("mass_flow__basal_pore_pressure", at="node", units="Pa")
        self._bind_fields()
        nrows, ncols = shape
        self._write_pore_pressure((0, nrows, 0, ncols))

    # -- public API -------------------------------------------------------------

    @property
    def time(self):
        """Simulated seconds since the component was made."""
        return self._stepper.time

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

        False before the first step: a release starts at rest but is not a
        deposit. Pore-pressure diffusion in a static deposit is not motion.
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
        then set to zero.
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
        ):
            at_node[name][core] = 0.0
        for plane in self._stepper.scalars:
            plane.reshape(-1)[core] = 0.0
        self._written_pressure.reshape(-1)[core] = 0.0
        self._stepper.is_at_rest = False

    # -- fields -----------------------------------------------------------------

    def _validate_fields(self):
        """Check the input fields; raise ValueError before anything is changed."""
        at_node = self._grid.at_node
        core = self._kinds.reshape(-1) == CORE
        usable = self._kinds.reshape(-1) != CLOSED
        z = at_node["topographic__elevation"]
        if not np.all(np.isfinite(z[usable])):
            raise ValueError(
                "topographic__elevation: must be finite on every node that is not "
                "closed"
            )
        h = at_node["mass_flow__thickness"]
        if not np.all(np.isfinite(h[core])) or np.any(h[core] < 0.0):
            raise ValueError(
                "mass_flow__thickness: must be finite and in [0, inf) on core nodes"
            )
        for name in ("mass_flow__x_velocity", "mass_flow__y_velocity"):
            if name in at_node and not np.all(np.isfinite(at_node[name][core])):
                raise ValueError(f"{name}: must be finite on core nodes")
        if "mass_flow__basal_pore_pressure" in at_node:
            p = at_node["mass_flow__basal_pore_pressure"][core]
            if not np.all(np.isfinite(p)) or np.any(p < 0.0):
                raise ValueError(
                    "mass_flow__basal_pore_pressure: must be finite and in "
                    "[0, sigma_0] on core nodes"
                )

    def _allocate(self):
        shape = self._shape
        if self._stepper.looped:
            self._bed = np.empty(shape)
        else:
            self._bed = self._grid.at_node["topographic__elevation"].reshape(shape)
        self._written_pressure = np.zeros(shape)

    def _bind_fields(self):
        """Bind the grid's fields (zeros for optional ones not there yet)."""
        at_node = self._grid.at_node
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
        self._stepper.bind(self._bed, *views)

    def _read_pore_pressure(self, validate=False):
        """Undrained scalar from the field (age 0), or kappa where there is none."""
        at_node = self._grid.at_node
        stepper = self._stepper
        pressure_mode = self._parameters.pressure_mode
        core = self._kinds == CORE
        stepper.scalars[:] = 0.0
        if "mass_flow__basal_pore_pressure" not in at_node:
            ratio = np.where(core, self._kappa, 0.0)
            sigma0 = self._static_normal_stress() if pressure_mode else None
        else:
            pressure = at_node["mass_flow__basal_pore_pressure"].reshape(self._shape)
            sigma0 = self._static_normal_stress()
            if validate:
                limit = sigma0 * (1.0 + 1e-9) + 1e-9
                if np.any(pressure[core] > limit[core]):
                    raise ValueError(
                        "mass_flow__basal_pore_pressure: must be in [0, sigma_0] on "
                        "core nodes, sigma_0 = rho g_0 H being the static basal "
                        "normal stress (lambda <= 1)"
                    )
            wet = core & (sigma0 > 0.0)
            ratio = np.zeros(self._shape)
            ratio[wet] = np.minimum(pressure[wet] / sigma0[wet], 1.0)
        stepper.scalars[0] = ratio * sigma0 if pressure_mode else ratio
        if not np.any(ratio > 0.0):
            stepper.set_scalar_count(0)
        else:
            stepper.set_scalar_count(2 if self._parameters.diffusivity > 0.0 else 1)

    def _write_pore_pressure(self, box):
        """p_bed = lambda sigma_0 on the box (rows r0:r1, columns c0:c1)."""
        r0, r1, c0, c1 = box
        if r1 <= r0:
            return
        stepper = self._stepper
        window = (slice(r0, r1), slice(c0, c1))
        pressure = self._grid.at_node["mass_flow__basal_pore_pressure"].reshape(
            self._shape
        )
        if stepper.scalar_count:
            stepper.update_geometry(box)
            stepper.prepare(stepper.state, box)
            coefficients = stepper.coefficients
            sigma0 = static_normal_stress(
                self._parameters.density, coefficients.normal_gravity,
                stepper.thickness,
            )  # fmt: skip
            pressure[window] = np.where(
                self._kinds[window] == CORE,
                (coefficients.pore_pressure_ratio * sigma0)[window],
                0.0,
            )
        else:
            pressure[window][self._kinds[window] == CORE] = 0.0
        self._written_pressure[window] = pressure[window]

    def _sync_from_fields(self):
        """Re-read the grid's fields: users may change them between calls."""
        stepper = self._stepper
        self._bind_fields()
        pressure = self._grid.at_node["mass_flow__basal_pore_pressure"].reshape(
            self._shape
        )
        if not np.array_equal(pressure, self._written_pressure):
            self._read_pore_pressure()
            self._written_pressure[:] = pressure
        if stepper.looped:
            self._bed[:] = self._grid.at_node["topographic__elevation"].reshape(
                self._shape
            )
            stepper.copy_to_ghosts(self._bed, *stepper.state[:3], stepper.scalars)
        stepper.find_wet_box()

    def _static_normal_stress(self):
        """sigma_0 = rho g_0 H on every node (Pa), from the current fields."""
        stepper = self._stepper
        nrows, ncols = self._shape
        box = (0, nrows, 0, ncols)
        stepper.update_geometry(box)
        state = stepper.state._replace(scalars=stepper.scalars[:0])
        stepper.prepare(state, box)
        return static_normal_stress(
            self._parameters.density, stepper.coefficients.normal_gravity,
            stepper.thickness,
        )  # fmt: skip

    def _advance(self, duration, stop_at_rest):
        self._sync_from_fields()
        elapsed, touched = self._stepper.advance(duration, stop_at_rest)
        self._write_pore_pressure(touched)
        return elapsed
