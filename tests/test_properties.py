"""Property tests (hypothesis) of the reliability issue: random terrain, random
releases, random parameters within their documented ranges, both closures,
orders 1 and 2 and every boundary kind.

Scenes: 8-14 rows and columns of 1-20 m cells; a plane of up to 40 degrees at
any azimuth plus up to four smooth bumps; one to three caps, cones or blocks
of up to 5 m; phi_bed and phi_int 10-40 degrees (phi_bed sometimes varying in
space), kappa 0-0.9, D in {0, 1e-4, 1e-2} m2/s, mu in {0, 0.05} Pa s, both
pore-pressure transports and diffusion forms, curvature and lateral viscosity
on or off, dry_thickness in {0, 1e-6, 1e-3} m, cfl in {0.2, 0.45, 0.9}.
Strategies draw plain recipes, so a falsifying example prints as a short
scene that can be rebuilt with the builders below.

Every boundary kind is a pytest parameter, so that each one (with each order
and closure) runs whatever hypothesis draws:

- ``closed``: walls on all four edges;
- ``open``: every edge open, each fixed-value or fixed-gradient (drawn);
- ``looped``: periodic in x and y over a periodic bed;
- ``mixed``: one axis looped or none (drawn), each other edge closed,
  fixed-value or fixed-gradient (drawn);
- ``nodata``: as ``mixed``, plus interior closed nodes (blocks and wall
  segments) whose elevation is the NODATA value -9999, off the rows and
  columns that looped ghosts copy;
- ``seam``: one axis looped, and a closed NODATA node on a row or column that
  a looped ghost copies (the ghost is then a copy of a wall). Refusing such a
  grid with a ValueError passes too.

Thickness on closed nodes is NaN, and on open nodes NaN, 0 or 1 m (drawn): the
component must neither read the one nor let the other in.

``test_flow_properties``: a release from rest starts at lambda = kappa, and
after every call of a short run (1-3 calls, 0.2-3 s in all) keeps:

- volume + outflow_volume at the initial volume to 1e-12 (relative), and
  outflow exactly 0 where no node is open;
- H >= 0 on core nodes, and every field finite on every node that is not
  closed (thickness: on core nodes);
- zero velocity where H <= dry_thickness;
- 0 <= p_bed <= sigma_0 (lambda in [0, 1]) on core nodes, to 1e-12 relative,
  and p_bed = 0 where H = 0; sigma_0 by the solver's own definition (a fresh
  component with pore_pressure_ratio = 1 and no pore-pressure field writes
  p_bed = sigma_0);
- the speed bound, on ``mass_flow__max_speed`` and on the current along-bed
  speed |V| = sqrt(|u|^2 + (u . grad b)^2): at every core node
  |V| <= sqrt(2 g d_eta) + 2 sqrt(k g H_max), d_eta the drop from the highest
  initial free surface (over wet cells) to the lowest bed of the node and its
  eight neighbours (0 if negative; a cell's mass may have diffused one cell
  behind its particles, as on a 30 degree plane where the tail of a sliding
  cap still fills the release row, 0.5 mm thick, at the cap's 4 m/s after 1 s),
  H_max the largest initial thickness. The first term is free fall; the
  second admits a dam-break front, 2 sqrt(k g h0) (Ritter, or Mangeney's
  2 c_0 + m t, which is at most 2 c_0 + sqrt(2 m s) along a path s). k = 1
  with the hydrostatic closure; with the Coulomb closure an extending front
  takes k_act, and where k_act exceeds 1 (phi_bed near or above phi_int,
  (25)) the front's wave speed is sqrt(k_act g h0), so k = max(1, k_act).

Stable piles (``stable_pile``): piles at rest whose free surface is nowhere
steeper than half the effective angle of repose, tan(delta) = (1 - kappa)
tan(phi_bed) (|grad eta| bounded through every face, dry neighbours
included, and the thickness gradient counted k_eff times where the Coulomb
closure's k_act exceeds 1), on gentle terrain (at most 40 % of that budget),
touching open edges or not. ``test_stable_pile_is_bit_for_bit_at_rest``:
after one CFL step, 1 s or 5 s, thickness, velocities and running maxima are
bit for bit as they were (the maxima record the first step), the volume is
unchanged, nothing is out, and is_at_rest holds.
``test_stable_pile_keeps_its_pore_pressure``: p_bed bit for bit unchanged
without drainage, never higher with it.

Each case runs FLOW_EXAMPLES or PILE_EXAMPLES examples (derandomized, so CI
sees the same ones every run).
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb.analytic import earth_pressure_coefficients

G = 9.80665
NODATA = -9999.0
BOUNDARIES = ("closed", "open", "looped", "mixed", "nodata", "seam")
ORDERS = (1, 2)
CLOSURES = ("coulomb", "hydrostatic")
FIELDS = (
    "mass_flow__thickness",
    "mass_flow__x_velocity",
    "mass_flow__y_velocity",
    "mass_flow__basal_pore_pressure",
    "mass_flow__pore_pressure_drainage_age",
    "mass_flow__max_thickness",
    "mass_flow__max_speed",
)
SIDES = ("right", "top", "left", "bottom")
#: Examples per (order, closure, boundary) case: 24 cases per test.
FLOW_EXAMPLES = 6
PILE_EXAMPLES = 5

PROPERTY_SETTINGS = dict(
    deadline=None,
    # No explain phase: it reruns a failing example many times (minutes here).
    phases=(Phase.explicit, Phase.reuse, Phase.generate, Phase.shrink),
    derandomize=True,
    database=None,
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.data_too_large,
        HealthCheck.function_scoped_fixture,
    ],
)


def every_case(examples):
    """Run a property over every order, closure and boundary kind, drawing
    ``examples`` scenes for each."""

    def decorate(test):
        test = given(data=st.data())(test)
        test = settings(max_examples=examples, **PROPERTY_SETTINGS)(test)
        for name, values in (
            ("order", ORDERS), ("earth_pressure", CLOSURES), ("boundary", BOUNDARIES)
        ):  # fmt: skip
            test = pytest.mark.parametrize(name, values)(test)
        return test

    return decorate


def reals(low, high):
    """Floats in [low, high]; no subnormals (a scene scaled by 1e-309 is not
    a scene)."""
    return st.floats(low, high, allow_subnormal=False)


# -- recipes ----------------------------------------------------------------------
# Strategies draw plain recipes (numbers, strings, tuples), so that a falsifying
# example prints as a short reproducible scene; the builders below make arrays.


@st.composite
def layouts(draw, boundary):
    """``(shape, dx, looped_x, looped_y, sides, nodata)``: ``sides`` maps each
    edge that is not looped to "closed", "value" or "gradient"; ``nodata`` is
    a list of interior closed rectangles ``(r0, r1, c0, c1)``."""
    shape = (draw(st.integers(8, 14)), draw(st.integers(8, 14)))
    dx = draw(st.sampled_from((1.0, 2.0, 5.0, 10.0, 20.0)))
    looped_x = looped_y = False
    if boundary == "looped":
        looped_x = looped_y = True
    elif boundary in ("mixed", "nodata"):
        axis = draw(st.sampled_from(("none", "x", "y")))
        looped_x, looped_y = axis == "x", axis == "y"
    elif boundary == "seam":
        axis = draw(st.sampled_from(("x", "y")))
        looped_x, looped_y = axis == "x", axis == "y"
    kinds = {
        "closed": ("closed",),
        "open": ("value", "gradient"),
    }.get(boundary, ("closed", "value", "gradient"))
    sides = {}
    for side in SIDES:
        if side in ("left", "right") and looped_x:
            continue
        if side in ("top", "bottom") and looped_y:
            continue
        sides[side] = draw(st.sampled_from(kinds))
    nodata = []
    if boundary in ("nodata", "seam"):
        nr, nc = shape
        # Interior closed rectangles; "nodata" keeps them off the rows and
        # columns that looped ghosts copy (1 and n - 2), "seam" puts the first
        # one there.
        lo_r, hi_r = (2, nr - 2) if looped_y else (1, nr - 1)
        lo_c, hi_c = (2, nc - 2) if looped_x else (1, nc - 1)
        for i in range(draw(st.integers(1, 3))):
            height, width = draw(st.sampled_from(((1, 1), (2, 2), (3, 2), (1, 4))))
            if draw(st.booleans()):
                height, width = width, height
            if boundary == "seam" and i == 0:
                if looped_x:
                    r0 = draw(st.integers(1, nr - 1 - height))
                    c0 = draw(st.sampled_from((1, nc - 1 - width)))
                else:
                    r0 = draw(st.sampled_from((1, nr - 1 - height)))
                    c0 = draw(st.integers(1, nc - 1 - width))
            else:
                height, width = min(height, hi_r - lo_r), min(width, hi_c - lo_c)
                r0 = draw(st.integers(lo_r, hi_r - height))
                c0 = draw(st.integers(lo_c, hi_c - width))
            nodata.append((r0, r0 + height, c0, c0 + width))
    return shape, dx, looped_x, looped_y, sides, tuple(nodata)


@st.composite
def terrains(draw, max_slope=40.0):
    """A plane (slope in degrees, azimuth in radians) and 0-4 bumps
    ``(x0, y0, amplitude, width)``: centre as fractions of the extent,
    amplitude (signed) and width in cells."""
    slope = draw(reals(0.0, max_slope))
    azimuth = draw(reals(0.0, 2.0 * math.pi))
    bump = st.tuples(
        reals(0.0, 1.0), reals(0.0, 1.0),
        reals(-1.0, 1.0), reals(1.5, 4.0),
    )  # fmt: skip
    return slope, azimuth, tuple(draw(st.lists(bump, max_size=4)))


@st.composite
def releases(draw, max_height=5.0):
    """1-3 caps, cones or blocks ``(centre, radius, height, shape)``: centre an
    index into the core nodes (modulo their number), radius in cells."""
    item = st.tuples(
        st.integers(0, 10_000), reals(0.5, 4.0),
        reals(0.05, max_height), st.sampled_from(("cap", "cone", "block")),
    )  # fmt: skip
    return tuple(draw(st.lists(item, min_size=1, max_size=3)))


@st.composite
def parameters(draw, order, earth_pressure):
    """Keyword arguments within the documented ranges; ``bed_friction_angle``
    is ``(phi, spread, phase)``: phi, or phi + spread sin(x / 3 dx + phase) in
    space (clipped to [10, 40]) where spread > 0."""
    return dict(
        bed_friction_angle=(
            draw(reals(10.0, 40.0)),
            draw(st.sampled_from((0.0, 5.0))),
            draw(reals(0.0, 2.0 * math.pi)),
        ),
        internal_friction_angle=draw(reals(10.0, 40.0)),
        pore_pressure_ratio=draw(reals(0.0, 0.9)),
        hydraulic_diffusivity=draw(st.sampled_from((0.0, 1e-4, 1e-2))),
        fluid_viscosity=draw(st.sampled_from((0.0, 0.05))),
        earth_pressure=earth_pressure,
        closed_boundaries=draw(st.sampled_from(("free_slip", "rough"))),
        pore_pressure_transport=draw(st.sampled_from(("pressure", "ratio"))),
        pore_pressure_diffusion=draw(st.sampled_from(("series", "first_term"))),
        curvature=draw(st.booleans()),
        lateral_viscous_stress=draw(st.booleans()),
        dry_thickness=draw(st.sampled_from((1e-6, 0.0, 1e-3))),
        cfl=draw(st.sampled_from((0.45, 0.2, 0.9))),
        order=order,
    )


#: Thickness written on open nodes (closed ones get NaN): never read, never let in.
OPEN_THICKNESS = st.sampled_from((0.0, math.nan, 1.0))


# -- builders ---------------------------------------------------------------------


#: Grids by (shape, dx), reused: a new RasterModelGrid costs 0.1-0.3 s, more
#: than most examples' simulation.
_GRIDS = {}


def make_grid(layout):
    """The grid of a layout (fields removed, statuses set afresh), and the
    mask of its interior (NODATA) closed nodes."""
    shape, dx, looped_x, looped_y, sides, nodata = layout
    grid = _GRIDS.get((shape, dx))
    if grid is None:
        grid = _GRIDS[shape, dx] = RasterModelGrid(shape, xy_spacing=dx)
    for name in list(grid.at_node):
        grid.delete_field("node", name)
    status = np.full(shape, grid.BC_NODE_IS_FIXED_VALUE, dtype=np.uint8)
    status[1:-1, 1:-1] = grid.BC_NODE_IS_CORE
    # As set_looped_boundaries(looped_y, looped_x) does.
    if looped_y:
        status[[0, -1], :] = grid.BC_NODE_IS_LOOPED
    if looped_x:
        status[1:-1, [0, -1]] = grid.BC_NODE_IS_LOOPED
    kinds = {
        "closed": grid.BC_NODE_IS_CLOSED,
        "value": grid.BC_NODE_IS_FIXED_VALUE,
        "gradient": grid.BC_NODE_IS_FIXED_GRADIENT,
    }
    edges = {"right": (slice(None), -1), "top": (-1, slice(None)),
             "left": (slice(None), 0), "bottom": (0, slice(None))}  # fmt: skip
    for side, kind in sides.items():
        status[edges[side]] = kinds[kind]
    interior = np.zeros(shape, dtype=bool)
    for r0, r1, c0, c1 in nodata:
        interior[r0:r1, c0:c1] = True
    interior &= status == grid.BC_NODE_IS_CORE
    status[interior] = grid.BC_NODE_IS_CLOSED
    grid.status_at_node = status.reshape(-1)
    return grid, interior.reshape(-1)


def node_status(grid):
    """The status at nodes as a plain array (landlab's resets the grid when an
    array derived from it is written)."""
    return np.asarray(grid.status_at_node)


def open_nodes(grid):
    return np.isin(
        node_status(grid),
        (grid.BC_NODE_IS_FIXED_VALUE, grid.BC_NODE_IS_FIXED_GRADIENT),
    )


def copy_ghosts(values, layout):
    """Looped ghost rows and columns take their twins' values (period n - 2)."""
    shape, _, looped_x, looped_y, _, _ = layout
    a = values.reshape(shape)
    if looped_y:
        a[0, :], a[-1, :] = a[-2, :], a[1, :]
    if looped_x:
        a[:, 0], a[:, -1] = a[:, -2], a[:, 1]
    return values


def _wrapped(d, period):
    """A smooth distance, periodic with ``period`` (``None``: plain)."""
    if period is None:
        return d
    return period / math.pi * np.sin(math.pi * d / period)


def terrain_shape(grid, layout, terrain):
    """``(plane, bumps)`` at nodes. The plane falls only along axes that are
    not looped (a tilted plane is not periodic); bumps are periodic along
    looped axes (period n - 2 cells)."""
    _, dx, looped_x, looped_y, _, _ = layout
    slope, azimuth, bumps = terrain
    nr, nc = grid.shape
    x, y = grid.x_of_node, grid.y_of_node
    ax, ay = math.cos(azimuth), math.sin(azimuth)
    if looped_x and looped_y:
        ax = ay = 0.0
    elif looped_x:
        ax, ay = 0.0, math.copysign(1.0, ay)
    elif looped_y:
        ax, ay = math.copysign(1.0, ax), 0.0
    plane = -math.tan(math.radians(slope)) * (ax * x + ay * y)
    period_x = (nc - 2) * dx if looped_x else None
    period_y = (nr - 2) * dx if looped_y else None
    relief = np.zeros_like(x)
    for fx, fy, amplitude, width in bumps:
        d2 = (
            _wrapped(x - fx * (nc - 1) * dx, period_x) ** 2
            + _wrapped(y - fy * (nr - 1) * dx, period_y) ** 2
        )
        relief += amplitude * dx * np.exp(-0.5 * d2 / (width * dx) ** 2)
    return plane, relief


def release_thickness(grid, layout, release, unit=1.0):
    """Thickness on core nodes (0 elsewhere, twins on looped ghosts); heights
    in units of ``unit`` (m)."""
    core = grid.core_nodes
    H = np.zeros(grid.number_of_nodes)
    for index, radius, height, shape in release:
        centre = core[index % core.size]
        r = (
            np.hypot(
                grid.x_of_node - grid.x_of_node[centre],
                grid.y_of_node - grid.y_of_node[centre],
            )
            / grid.dx
        )
        if shape == "block":
            item = np.where(r <= radius, 1.0, 0.0)
        elif shape == "cap":
            item = np.maximum(0.0, 1.0 - (r / (radius + 0.5)) ** 2)
        else:
            item = np.maximum(0.0, 1.0 - r / (radius + 0.5))
        H = np.maximum(H, height * unit * item)
    H[node_status(grid) != grid.BC_NODE_IS_CORE] = 0.0
    return copy_ghosts(H, layout)


def with_boundary_thickness(grid, H, open_thickness):
    """NaN on closed nodes, ``open_thickness`` on open ones."""
    H = H.copy()
    H[node_status(grid) == grid.BC_NODE_IS_CLOSED] = np.nan
    H[open_nodes(grid)] = open_thickness
    return H


def component_kwargs(grid, kwargs):
    """The recipe's keyword arguments, the friction angle made a value or an
    array."""
    phi, spread, phase = kwargs["bed_friction_angle"]
    kwargs = dict(kwargs)
    if spread > 0.0:
        wave = np.sin(grid.x_of_node / (3.0 * grid.dx) + phase)
        kwargs["bed_friction_angle"] = np.clip(phi + spread * wave, 10.0, 40.0)
    else:
        kwargs["bed_friction_angle"] = phi
    return kwargs


# -- what is checked --------------------------------------------------------------


def bed_gradient(grid):
    """Bed gradient at nodes: centred differences, one-sided beside a closed node,
    0 between two (the solver's rule, ``raster/bed_geometry``)."""
    z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    has_bed = (node_status(grid) != grid.BC_NODE_IS_CLOSED).reshape(grid.shape)
    has_bed = np.pad(has_bed, 1, constant_values=False)
    zp = np.pad(z, 1)
    gradients = []
    for axis, spacing in ((1, grid.dx), (0, grid.dy)):
        lo = np.roll(zp, 1, axis)[1:-1, 1:-1]
        hi = np.roll(zp, -1, axis)[1:-1, 1:-1]
        back = np.roll(has_bed, 1, axis)[1:-1, 1:-1]
        ahead = np.roll(has_bed, -1, axis)[1:-1, 1:-1]
        with np.errstate(invalid="ignore"):
            g = np.where(
                back & ahead,
                0.5 * (hi - lo),
                np.where(ahead, hi - z, np.where(back, z - lo, 0.0)),
            )
        gradients.append(g.reshape(-1) / spacing)
    return gradients


def lowest_bed_nearby(grid):
    """The lowest bed over each node and its eight neighbours (closed nodes
    left out): a cell's mass may have spread one cell behind where its
    particles are (the scheme's numerical diffusion), and its speed is theirs."""
    z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    closed = (node_status(grid) == grid.BC_NODE_IS_CLOSED).reshape(grid.shape)
    padded = np.pad(np.where(closed, np.inf, z), 1, constant_values=np.inf)
    nr, nc = grid.shape
    lowest = np.min(
        [padded[i : i + nr, j : j + nc] for i in range(3) for j in range(3)], axis=0
    )
    return lowest.reshape(-1)


def sigma0_of(grid, kwargs):
    """sigma_0 = rho g_0 H on every node, by the solver's own definition: a fresh
    component with pore_pressure_ratio = 1 and no pore-pressure field writes
    p_bed = sigma_0. It is made on the same grid (a new grid costs 0.1-0.3 s),
    the pore-pressure field put aside and put back (the same array, so the
    component under test sees no edit)."""
    name = "mass_flow__basal_pore_pressure"
    kept = grid.at_node[name]
    grid.delete_field("node", name)
    try:
        options = dict(kwargs, pore_pressure_ratio=1.0, hydraulic_diffusivity=0.0)
        CoulombMixtureFlow(grid, **options)
        sigma0 = grid.at_node[name].copy()
    finally:
        grid.add_field(name, kept, at="node", clobber=True)
    assert grid.at_node[name] is kept
    return sigma0


def front_coefficient(kwargs):
    """k of the dam-break front speed 2 sqrt(k g H): 1, or k_act where the
    Coulomb closure's k_act exceeds 1 (an extra pressure, applied explicitly)."""
    if kwargs["earth_pressure"] == "hydrostatic":
        return 1.0
    k_act, _ = earth_pressure_coefficients(
        kwargs["internal_friction_angle"], kwargs["bed_friction_angle"]
    )
    return max(1.0, float(np.max(k_act)))


def check_state(grid, flow, kwargs, start):
    """Every property of ``test_flow_properties`` on the current state."""
    at = grid.at_node
    core = grid.core_nodes
    closed = node_status(grid) == grid.BC_NODE_IS_CLOSED
    H = at["mass_flow__thickness"]
    u, v = at["mass_flow__x_velocity"], at["mass_flow__y_velocity"]
    p = at["mass_flow__basal_pore_pressure"]
    when = f"t = {flow.time:.6g} s"

    # Volume: conserved to round-off; nothing out where nothing is open.
    error = abs(flow.volume + flow.outflow_volume - start["volume"]) / start["volume"]
    assert error <= 1e-12, f"relative volume error {error:.3g}, {when}"
    if not start["has_open"]:
        assert flow.outflow_volume == 0.0, when

    # Positivity and finiteness.
    assert np.all(np.isfinite(H[core])), f"thickness not finite, {when}"
    assert H[core].min() >= 0.0, f"negative thickness {H[core].min()}, {when}"
    for name in FIELDS[1:]:
        if name in at:
            bad = ~np.isfinite(at[name]) & ~closed
            assert not bad.any(), f"{name} not finite at {np.flatnonzero(bad)}, {when}"

    # Dry cells keep their mass and have no velocity.
    dry = core[H[core] <= kwargs["dry_thickness"]]
    assert np.all(u[dry] == 0.0) and np.all(v[dry] == 0.0), f"a dry cell moves, {when}"

    # lambda in [0, 1].
    sigma0 = sigma0_of(grid, kwargs)
    assert p[core].min() >= 0.0, f"p_bed < 0: {p[core].min()}, {when}"
    assert np.all(p[core][H[core] == 0.0] == 0.0), f"p_bed under no mass, {when}"
    excess = p[core] - sigma0[core] * (1.0 + 1e-12)
    worst = core[np.argmax(excess)]
    assert excess.max() <= 0.0, (
        f"lambda = {p[worst] / sigma0[worst]!r} > 1 at node {worst}, {when}"
    )

    # The speed bound.
    gx, gy = bed_gradient(grid)
    speed = np.sqrt(u * u + v * v + (u * gx + v * gy) ** 2)
    drop = np.maximum(start["eta_max"] - lowest_bed_nearby(grid), 0.0)
    front = 2.0 * math.sqrt(start["k"] * G * start["H_max"])
    bound = np.sqrt(2.0 * G * drop) + front
    for name, values in (("|V|", speed), ("max_speed", at["mass_flow__max_speed"])):
        ratio = values[core] / bound[core]
        worst = core[np.argmax(ratio)]
        assert ratio.max() <= 1.0 + 1e-12, (
            f"{name} = {values[worst]:.4g} m/s at node {worst} (H = "
            f"{H[worst]:.3g} m), bound {bound[worst]:.4g} m/s, {when}"
        )


# -- flows ------------------------------------------------------------------------


def make_component(grid, kwargs, boundary):
    """The component, or ``None`` where a "seam" layout is refused with a
    ValueError (refusing a closed node that a looped ghost copies is as good
    as handling it; DESIGN section 4: invalid input raises ValueError)."""
    try:
        return CoulombMixtureFlow(grid, **kwargs)
    except ValueError:
        if boundary != "seam":
            raise
        return None


@every_case(FLOW_EXAMPLES)
def test_flow_properties(order, earth_pressure, boundary, data):
    """Volume, positivity, finiteness, dry cells at rest, lambda bounds and the
    speed bound after every call of a random release from rest, and lambda =
    kappa at the start (see the module docstring)."""
    layout = data.draw(layouts(boundary), label="layout")
    terrain = data.draw(terrains(), label="terrain")
    release = data.draw(releases(), label="release")
    recipe = data.draw(parameters(order, earth_pressure), label="parameters")
    open_thickness = data.draw(OPEN_THICKNESS, label="open_thickness")
    calls = data.draw(st.lists(reals(0.2, 1.0), min_size=1, max_size=3), label="calls")

    grid, interior = make_grid(layout)
    plane, relief = terrain_shape(grid, layout, terrain)
    z = copy_ghosts(100.0 + plane + relief, layout)
    z[interior] = NODATA
    H = release_thickness(grid, layout, release)
    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field(
        "mass_flow__thickness", with_boundary_thickness(grid, H, open_thickness),
        at="node",
    )  # fmt: skip
    kwargs = component_kwargs(grid, recipe)
    flow = make_component(grid, kwargs, boundary)
    if flow is None:
        return
    wet = H > 0.0
    start = dict(
        volume=flow.volume,
        has_open=bool(open_nodes(grid).any()),
        eta_max=float((z[wet] + H[wet]).max()),
        H_max=float(H.max()),
        k=front_coefficient(kwargs),
    )
    assert start["volume"] > 0.0
    # A release without a pore-pressure field starts at lambda = kappa (this
    # also pins sigma0_of, which the bound lambda <= 1 relies on).
    core = grid.core_nodes
    wet_core = core[H[core] > 0.0]
    sigma0 = sigma0_of(grid, kwargs)[wet_core]
    p = grid.at_node["mass_flow__basal_pore_pressure"][wet_core]
    kappa = kwargs["pore_pressure_ratio"]
    assert np.all(np.abs(p - kappa * sigma0) <= 1e-12 * sigma0), "lambda_0 != kappa"
    check_state(grid, flow, kwargs, start)
    for dt in calls:
        flow.run_one_step(dt)
        check_state(grid, flow, kwargs, start)


# -- stable piles -----------------------------------------------------------------


def _face_steps(eta, wet, flows, looped, axis):
    """Per cell of the core block, the largest |d eta| through its faces along
    ``axis`` to neighbours that hold flow (across a seam: the looped twin),
    over faces with a wet cell on either side."""
    worst = np.zeros(eta.shape)
    for shift in (1, -1):
        if looped:
            other, other_flows, other_wet = (
                np.roll(a, shift, axis) for a in (eta, flows, wet)
            )
        else:
            pad = [(0, 0), (0, 0)]
            pad[axis] = (1, 1)
            index = [slice(None), slice(None)]
            index[axis] = slice(1 - shift, eta.shape[axis] + 1 - shift)
            other, other_flows, other_wet = (
                np.pad(a, pad)[tuple(index)] for a in (eta, flows, wet)
            )
        face = flows & other_flows & (wet | other_wet)
        worst = np.maximum(worst, np.where(face, np.abs(eta - other), 0.0))
    return worst


def steepest_surface(grid, layout, eta, wet):
    """A bound of |grad eta| near the wet cells: the largest, over core cells,
    of hypot(largest |d eta| through the x faces, through the y faces) / dx,
    faces between flow-holding cells with a wet cell on either side (walls,
    closed and NODATA nodes, carry no slope)."""
    _, _, looped_x, looped_y, _, _ = layout
    block = (slice(1, -1), slice(1, -1))
    flows = (node_status(grid) == grid.BC_NODE_IS_CORE).reshape(grid.shape)[block]
    eta = np.where(flows, eta.reshape(grid.shape)[block], 0.0)
    wet = flows & wet.reshape(grid.shape)[block]
    ex = _face_steps(eta, wet, flows, looped_x, 1)
    ey = _face_steps(eta, wet, flows, looped_y, 0)
    return float(np.hypot(ex, ey).max()) / grid.dx


#: Share of the effective angle of repose that a stable pile's surface may take.
REPOSE_MARGIN = 0.5


def stable_pile(data, order, earth_pressure, boundary):
    """A pile at rest whose free surface is nowhere steeper than REPOSE_MARGIN
    tan(delta), on gentle terrain; returns ``(grid, flow, H, kwargs,
    duration)``, ``flow`` None where a "seam" layout is refused."""
    layout = data.draw(layouts(boundary), label="layout")
    terrain = data.draw(terrains(max_slope=10.0), label="terrain")
    release = data.draw(releases(max_height=1.0), label="release (x dx)")
    recipe = data.draw(parameters(order, earth_pressure), label="parameters")
    open_thickness = data.draw(OPEN_THICKNESS, label="open_thickness")
    gentleness = data.draw(reals(0.0, 0.4), label="terrain share of budget")
    duration = data.draw(st.sampled_from((None, 1.0, 5.0)), label="duration")

    grid, interior = make_grid(layout)
    kwargs = component_kwargs(grid, recipe)
    kappa = kwargs["pore_pressure_ratio"]
    phi = float(np.min(kwargs["bed_friction_angle"]))
    budget = REPOSE_MARGIN * (1.0 - kappa) * math.tan(math.radians(phi))
    # Where the Coulomb closure's k_act exceeds 1 it is an extra pressure: the
    # thickness gradient counts k_eff times.
    k_eff = 1.0 + (front_coefficient(kwargs) - 1.0) * (1.0 - kappa)

    # Piles may touch open edges: the outflow ghost continues the edge cell.
    H = release_thickness(grid, layout, release, unit=grid.dx)
    wet = H > 0.0

    # Gentle terrain: a share of the budget; the pile scaled into the rest
    # (|d(b + k H)| <= |d b| + k |d H| through every face).
    plane, relief = terrain_shape(grid, layout, terrain)
    shape = plane + relief
    steepest = steepest_surface(grid, layout, shape, wet) if wet.any() else 0.0
    # (A bed flat to round-off is flat: no scaling of it up to the budget.)
    scale = gentleness * budget / steepest if steepest > 1e-9 else 0.0
    z = copy_ghosts(100.0 + scale * shape, layout)
    z[interior] = NODATA
    if wet.any():
        terrain_slope = steepest_surface(grid, layout, z, wet)
        pile_slope = steepest_surface(grid, layout, H, wet)
        H *= min(1.0, (budget - terrain_slope) / (k_eff * pile_slope))
        H = copy_ghosts(H, layout)
        steepest = steepest_surface(grid, layout, z + k_eff * H, wet)
        assert steepest <= budget * (1 + 1e-9)

    grid.add_field("topographic__elevation", z, at="node")
    grid.add_field(
        "mass_flow__thickness", with_boundary_thickness(grid, H, open_thickness),
        at="node",
    )  # fmt: skip
    flow = make_component(grid, kwargs, boundary)
    return grid, flow, H, kwargs, duration


def _run_pile(flow, duration):
    """One CFL step (``None``; 1 s where nothing is wet), or ``duration`` s."""
    if duration is None:
        duration = flow.calc_time_step()
        duration = duration if math.isfinite(duration) else 1.0
    flow.run_one_step(duration)


@every_case(PILE_EXAMPLES)
def test_stable_pile_is_bit_for_bit_at_rest(order, earth_pressure, boundary, data):
    """A stable pile (see ``stable_pile``) stays bit for bit where it is over
    one CFL step, 1 s or 5 s: thickness, velocities and the running maxima
    (which record the first step: max thickness = H, max speed 0), volume,
    nothing out, and is_at_rest."""
    grid, flow, H, kwargs, duration = stable_pile(data, order, earth_pressure, boundary)
    if flow is None:
        return
    at = grid.at_node
    before = {name: at[name].copy() for name in FIELDS if name in at}
    before["mass_flow__max_thickness"][grid.core_nodes] = H[grid.core_nodes]
    assert np.all(before["mass_flow__max_speed"] == 0.0)
    volume = flow.volume
    _run_pile(flow, duration)
    for name in FIELDS[:3] + FIELDS[5:]:
        same = (at[name] == before[name]) | (
            np.isnan(at[name]) & np.isnan(before[name])
        )
        moved = np.flatnonzero(~same)
        assert moved.size == 0, (
            f"{name} changed at nodes {moved}: {before[name][moved]} -> "
            f"{at[name][moved]} (H {before['mass_flow__thickness'][moved]})"
        )
    assert flow.volume == volume and flow.outflow_volume == 0.0
    assert flow.is_at_rest


@every_case(PILE_EXAMPLES)
def test_stable_pile_keeps_its_pore_pressure(order, earth_pressure, boundary, data):
    """The same stable piles: without drainage p_bed is bit for bit unchanged;
    with it, it never rises."""
    grid, flow, H, kwargs, duration = stable_pile(data, order, earth_pressure, boundary)
    if flow is None:
        return
    name = "mass_flow__basal_pore_pressure"
    p0 = grid.at_node[name].copy()
    _run_pile(flow, duration)
    p = grid.at_node[name]
    core = grid.core_nodes
    scale = np.where(p0[core] > 0.0, p0[core], 1.0)
    change = (p[core] - p0[core]) / scale
    if kwargs["hydraulic_diffusivity"] == 0.0:
        moved = np.flatnonzero(p != p0)
        assert moved.size == 0, (
            f"p_bed changed without drainage at nodes {moved}, by up to "
            f"{np.abs(change).max():.3g} (relative)"
        )
    else:
        assert change.max() <= 0.0, f"p_bed rose by {change.max():.3g} (relative)"
