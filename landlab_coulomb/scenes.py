"""Ready-made scenes for :class:`~landlab_coulomb.CoulombMixtureFlow`.

A scene is a :class:`~landlab.RasterModelGrid` that carries the two fields the
component needs, ``topographic__elevation`` (the bed) and
``mass_flow__thickness`` (the release, as vertical thickness), and whose
boundary conditions are already set.

* :func:`synthetic_valley` builds a deterministic mountain valley with a debris
  flow release near its head.
* :func:`msh2021` loads the December 2021 landslide and debris flow near Mount
  St. Helens, Washington, from the Landlab tutorial data.
* :func:`savage_hutter_band` lays a Savage–Hutter parabolic cap, uniform
  across a finite band, on a plane whose fall line is at any angle to the grid.

The verification scenes of the tests and of ``benchmarks/accuracy_suite.py``
(one copy of each, so that both measure the same thing):

* :func:`dam_break_strip` and :func:`mangeney_strip`: one-row dam breaks on a
  plane in slope coordinates (Mangeney et al. 2000; Ritter on the flat);
* :func:`savage_hutter_strip`: the parabolic cap on a one-row strip;
* :func:`plane_slab`: the uniform slab of (46);
* :func:`viscous_channel`: the channel of (49);
* :func:`flat_layer`: a static uniform layer, for the drainage of (63);
* :func:`column_collapse`: a granular column against a wall;
* :func:`thacker_bowl`: Thacker's paraboloid bowl.
"""

import math
import os
from pathlib import Path

import numpy as np
from landlab import RasterModelGrid
from landlab.io import esri_ascii
from scipy.ndimage import distance_transform_edt

__all__ = [
    "column_collapse",
    "dam_break_strip",
    "find_data_dir",
    "flat_layer",
    "mangeney_strip",
    "msh2021",
    "plane_slab",
    "savage_hutter_band",
    "savage_hutter_strip",
    "synthetic_valley",
    "thacker_bowl",
    "viscous_channel",
]

#: Standard gravity (m/s2), as in :mod:`landlab_coulomb.analytic`.
_G = 9.80665

#: Environment variable naming a data folder (the one that holds ``msh2021/``).
DATA_ENV_VAR = "LANDLAB_COULOMB_DATA"

_NODATA = -9999.0

_MSH2021_FILES = {
    "dem": "pre_runout_DEM.asc",
    "polygon": "landslide_polygon.asc",
    "depth": "landslide_depth.asc",
    "difference": "DEM_of_Difference.asc",
}


# Seed of the roughness of synthetic_valley: the terrain is the same every time.
_ROUGHNESS_SEED = 2001


def _roughness(x, y, rms, seed=_ROUGHNESS_SEED, waves=32):
    """Smooth, isotropic-looking bumps of root-mean-square height ``rms``.

    A sum of plane waves with wavelengths from 60 m to 600 m, amplitudes
    growing with wavelength (a red spectrum) and directions and phases drawn
    from a generator with a fixed seed.
    """
    rng = np.random.default_rng(seed)
    wavelength = np.geomspace(60.0, 600.0, waves)
    amplitude = wavelength / np.sqrt(0.5 * np.sum(wavelength**2))
    direction = rng.uniform(0.0, np.pi, waves)
    phase = rng.uniform(0.0, 2.0 * np.pi, waves)
    bumps = np.zeros_like(x)
    terms = zip(amplitude, 2.0 * np.pi / wavelength, direction, phase, strict=True)
    for a, k, theta, p in terms:
        bumps += a * np.sin(k * (x * np.cos(theta) + y * np.sin(theta)) + p)
    return rms * bumps


def _smooth_step(x, center, width):
    """Go smoothly from 1 (``x << center``) to 0 (``x >> center``)."""
    return 0.5 * (1.0 - np.tanh((x - center) / width))


def _integral_of_smooth_step(x, center, width):
    """An antiderivative of :func:`_smooth_step` in ``x``, free of overflow."""
    a = (x - center) / width
    log_cosh = np.logaddexp(a, -a) - np.log(2.0)
    return 0.5 * (x - width * log_cosh)


def synthetic_valley(
    spacing=10.0,
    length=2500.0,
    width=1500.0,
    upper_slope=32.0,
    fan_slope=3.0,
    slope_break=900.0,
    break_width=300.0,
    wall_slope=0.55,
    fan_wall_slope=0.03,
    floor_width=30.0,
    meander_amplitude=60.0,
    meander_wavelength=1800.0,
    roughness=1.0,
    release_x=250.0,
    release_thickness=10.0,
    release_length=300.0,
    release_width=130.0,
    outlet_elevation=100.0,
):
    """A synthetic mountain valley with a debris-flow release near its head.

    The valley runs along ``x``, from its head at ``x = 0`` down to a gentle fan
    at ``x = length``. Its long profile is concave: the slope of the channel
    floor is ``upper_slope`` in the upper part and eases smoothly (a ``tanh``
    over ``break_width`` around ``slope_break``) to ``fan_slope`` on the fan.
    Across the valley the bed rises from a rounded floor (about
    ``floor_width`` wide) with side slope ``wall_slope`` (a V/U shape); the
    walls flatten to ``fan_wall_slope`` on the fan, so the valley opens out. The
    centreline bends gently (a sine of ``meander_amplitude``). A smooth,
    deterministic roughness of root-mean-square height ``roughness`` is added: a
    sum of plane waves, 60 m to 600 m long, whose directions and phases come
    from a random generator with a fixed seed.

    The release is a smooth lens, ``release_thickness`` thick at its centre,
    ``release_length`` long along the valley and ``release_width`` wide,
    centred on the channel at ``x = release_x``. Its thickness is
    ``T (1 - r**2)**2`` with ``r`` the elliptical radius, so the volume is about
    ``pi/12 * T * release_length * release_width`` (about 1.0e5 m3 with the
    defaults).

    Boundaries: the head (left edge) and both sides (top and bottom edges) are
    closed walls; the downstream end (right edge) is open, so material that
    reaches it leaves the grid (and is counted by
    :attr:`CoulombMixtureFlow.outflow_volume`). With the default friction of
    the demo (``bed_friction_angle=30``, ``pore_pressure_ratio=0.55``) the
    deposit stops on the fan, well inside the grid.

    Parameters
    ----------
    spacing : float, optional
        Node spacing (m). The grid has ``round(width / spacing)`` rows and
        ``round(length / spacing)`` columns, so the terrain does not depend on
        the resolution.
    length, width : float, optional
        Extent of the scene along and across the valley (m).
    upper_slope, fan_slope : float, optional
        Slope of the channel floor (degrees) at the head and on the fan.
    slope_break, break_width : float, optional
        Where (m from the head) and over what distance (m) the floor slope goes
        from ``upper_slope`` to ``fan_slope``.
    wall_slope, fan_wall_slope : float, optional
        Gradient (m/m) of the valley walls in the upper valley and on the fan.
    floor_width : float, optional
        Width scale (m) of the rounded valley floor.
    meander_amplitude, meander_wavelength : float, optional
        Lateral excursion (m) and wavelength (m) of the valley centreline.
    roughness : float, optional
        Root-mean-square height (m) of the deterministic bed roughness.
    release_x : float, optional
        Distance (m) of the release centre from the head.
    release_thickness : float, optional
        Largest vertical thickness of the release (m).
    release_length, release_width : float, optional
        Extent of the release lens along and across the valley (m).
    outlet_elevation : float, optional
        Elevation of the channel floor at the downstream end (m).

    Returns
    -------
    RasterModelGrid
        Grid with ``topographic__elevation`` and ``mass_flow__thickness`` at
        nodes.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_coulomb.scenes import synthetic_valley
    >>> grid = synthetic_valley(spacing=50.0)
    >>> grid.shape
    (30, 50)
    >>> z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    >>> bool(z[15, 0] > z[15, -1])
    True
    >>> volume = grid.at_node["mass_flow__thickness"].sum() * grid.dx * grid.dy
    >>> bool(5e4 < volume < 2e5)
    True

    The head and the sides are closed, the downstream edge is open.

    >>> from landlab import NodeStatus
    >>> bool(np.all(grid.status_at_node[grid.nodes_at_left_edge] == NodeStatus.CLOSED))
    True
    >>> bool(np.all(grid.status_at_node[grid.nodes_at_top_edge] == NodeStatus.CLOSED))
    True
    >>> right = grid.nodes_at_right_edge[1:-1]
    >>> bool(np.all(grid.status_at_node[right] == NodeStatus.FIXED_VALUE))
    True
    """
    spacing = float(spacing)
    if not spacing > 0.0:
        raise ValueError(f"spacing: must be > 0, not {spacing!r}")
    nrows = int(round(width / spacing))
    ncols = int(round(length / spacing))
    if nrows < 5 or ncols < 5:
        raise ValueError(
            f"spacing: {spacing} m leaves fewer than 5 rows or columns on a "
            f"{length} m x {width} m scene"
        )
    grid = RasterModelGrid((nrows, ncols), xy_spacing=spacing)
    x = grid.x_of_node
    y = grid.y_of_node
    x_end = x.max()

    # Long profile: the floor slope eases from upper_slope to fan_slope.
    s_top = np.tan(np.radians(upper_slope))
    s_fan = np.tan(np.radians(fan_slope))

    def height_above_outlet(distance):
        return s_fan * distance + (s_top - s_fan) * _integral_of_smooth_step(
            distance, slope_break, break_width
        )

    floor = outlet_elevation + height_above_outlet(x_end) - height_above_outlet(x)

    # Cross-section: a rounded V whose walls flatten on the fan.
    centre = 0.5 * y.max() + meander_amplitude * np.sin(
        2.0 * np.pi * x / meander_wavelength
    )
    across = y - centre
    walls = fan_wall_slope + (wall_slope - fan_wall_slope) * _smooth_step(
        x, slope_break + break_width, break_width
    )
    valley = walls * (np.sqrt(across**2 + floor_width**2) - floor_width)

    bumps = _roughness(x, y, roughness)
    grid.add_field(
        "topographic__elevation",
        floor + valley + bumps,
        at="node",
        units="m",
    )

    # Release: a smooth lens on the channel near the head.
    release_centre = 0.5 * y.max() + meander_amplitude * np.sin(
        2.0 * np.pi * release_x / meander_wavelength
    )
    r2 = ((x - release_x) / (0.5 * release_length)) ** 2 + (
        (y - release_centre) / (0.5 * release_width)
    ) ** 2
    thickness = release_thickness * np.clip(1.0 - r2, 0.0, None) ** 2
    thickness[grid.boundary_nodes] = 0.0
    grid.add_field("mass_flow__thickness", thickness, at="node", units="m")

    # Closed head and sides, open downstream end (right, top, left, bottom).
    grid.set_closed_boundaries_at_grid_edges(False, True, True, True)
    return grid


def find_data_dir(data_dir=None):
    """The folder that holds the scene data (the one with ``msh2021/`` in it).

    Looked up in this order: the ``data_dir`` argument; the environment
    variable ``LANDLAB_COULOMB_DATA``; ``shared/data`` beside the repository
    (``<repository>/../shared/data``, where a checkout keeps its shared data).

    Parameters
    ----------
    data_dir : str or path, optional
        A folder to use instead of searching.

    Returns
    -------
    pathlib.Path
        The data folder.

    Raises
    ------
    FileNotFoundError
        If no candidate folder exists.

    Examples
    --------
    >>> from landlab_coulomb.scenes import find_data_dir
    >>> find_data_dir("/no/such/folder")
    Traceback (most recent call last):
    ...
    FileNotFoundError: no scene data folder: tried /no/such/folder ...
    """
    if data_dir is not None:
        candidates = [Path(data_dir)]
    else:
        candidates = []
        if os.environ.get(DATA_ENV_VAR):
            candidates.append(Path(os.environ[DATA_ENV_VAR]))
        # Beside the checkout, seen from an editable install or from the
        # repository root (after a plain ``pip install .``).
        candidates.append(
            Path(__file__).resolve().parents[1] / ".." / "shared" / "data"
        )
        candidates.append(Path.cwd() / ".." / "shared" / "data")
    for candidate in candidates:
        if candidate.is_dir():
            return candidate.resolve()
    tried = ", ".join(str(c) for c in candidates)
    raise FileNotFoundError(
        f"no scene data folder: tried {tried} (pass data_dir, or set "
        f"{DATA_ENV_VAR} to the folder that holds msh2021/)"
    )


def _msh2021_folder(folder):
    """The folder with the msh2021 files: ``folder/msh2021`` or ``folder``."""
    for candidate in (folder / "msh2021", folder):
        if all((candidate / name).is_file() for name in _MSH2021_FILES.values()):
            return candidate
    missing = [
        name
        for name in _MSH2021_FILES.values()
        if not (folder / "msh2021" / name).is_file()
    ]
    raise FileNotFoundError(
        f"msh2021 data not found in {folder / 'msh2021'} "
        f"(missing: {', '.join(missing)})"
    )


def _read_ascii(path, name, grid=None):
    """Read an ESRI ASCII grid onto the nodes of ``grid`` (a new grid if None)."""
    with open(path) as stream:
        return esri_ascii.load(stream, at="node", name=name, out=grid)


def msh2021(data_dir=None):
    """The December 2021 landslide and debris flow near Mount St. Helens, WA.

    A retrogressive enlargement of a 2009 landslide scar ran about 780 m down
    the 2009 path (about 237 m of drop, ``H/L`` about 0.30), was checked by two
    forest-road fills and stopped at the river valley. The grids are 80
    columns by 122 rows of 10 m cells.

    The release is the 30 source cells of ``landslide_polygon.asc``: the flow
    thickness there is minus ``landslide_depth.asc`` (about 22,500 m3 in all),
    and the bed under it is the pre-event DEM plus that (negative) depth, so
    that bed plus thickness is the pre-event surface. The DEM's NODATA nodes
    (its last column) are closed; the rest of the perimeter is open. In the
    other grids NODATA means "outside the source" or "unchanged" and is read as
    0.

    Besides ``topographic__elevation`` (the lowered bed) and
    ``mass_flow__thickness`` (the release), the grid carries
    ``landslide__source`` (1 at the source cells, else 0) and
    ``observed__elevation_change`` (the DEM of Difference, after minus before,
    m; 0 where unchanged), both at nodes.

    Parameters
    ----------
    data_dir : str or path, optional
        Data folder holding ``msh2021/`` (or the ``msh2021`` folder itself).
        Found by :func:`find_data_dir` when omitted.

    Returns
    -------
    RasterModelGrid
        The scene.

    Raises
    ------
    FileNotFoundError
        If the data cannot be found.

    Notes
    -----
    The data are the Landlab MassWastingRunout tutorial data (repository
    ``landlab/landlab``, folder ``docs/source/tutorials/mass_wasting_runout/``,
    MIT licence). The event and the MassWastingRunout model calibrated on it
    are described in Keck, J., Istanbulluoglu, E., Campforts, B., Tucker, G., &
    Horner-Devine, A. (2024), A landslide runout model for sediment
    transport, landscape evolution, and hazard assessment applications, Earth
    Surface Dynamics, 12, 1165-1191, https://doi.org/10.5194/esurf-12-1165-2024.

    Examples
    --------
    The data live outside the package; without them this example only checks
    that loading fails cleanly.

    >>> from landlab_coulomb.scenes import msh2021
    >>> try:
    ...     grid = msh2021()
    ... except FileNotFoundError:
    ...     grid = None
    >>> grid is None or grid.shape == (122, 80)
    True
    >>> grid is None or int(grid.at_node["landslide__source"].sum()) == 30
    True
    """
    folder = _msh2021_folder(find_data_dir(data_dir))

    grid = _read_ascii(folder / _MSH2021_FILES["dem"], "topographic__elevation")
    fields = {}
    for key, name in (
        ("polygon", "landslide__source"),
        ("depth", "landslide__depth"),
        ("difference", "observed__elevation_change"),
    ):
        _read_ascii(folder / _MSH2021_FILES[key], name, grid=grid)
        values = grid.at_node[name]
        values[values == _NODATA] = 0.0
        fields[name] = values

    z = grid.at_node["topographic__elevation"]
    grid.set_nodata_nodes_to_closed(z, _NODATA)
    closed = z == _NODATA
    # The solver never reads closed nodes; give them their nearest valid
    # elevation so that hillshades and file viewers see no -9999 cliff.
    _, (rows, cols) = distance_transform_edt(
        closed.reshape(grid.shape), return_indices=True
    )
    z[closed] = z.reshape(grid.shape)[rows, cols].reshape(-1)[closed]

    source = (fields["landslide__source"] > 0) & ~closed
    thickness = np.where(source, -fields["landslide__depth"], 0.0)
    z += np.where(source, fields["landslide__depth"], 0.0)
    grid.at_node.pop("landslide__depth")
    grid.add_field("mass_flow__thickness", thickness, at="node", units="m")
    return grid


def savage_hutter_band(
    slope,
    azimuth,
    spacing=2.0,
    half_width=45.0,
    margin=10.0,
    length=50.0,
    thickness=5.0,
    duration=8.0,
    gravity=9.80665,
):
    """A Savage–Hutter parabolic cap, uniform across a band, on an inclined plane.

    The plane falls at ``slope`` degrees, its fall line at ``azimuth`` degrees
    (counter-clockwise) to the grid's x axis. The release has the bed-normal
    thickness ``thickness (1 - (xi / length)^2)`` at slope-parallel distance
    ``xi`` from its centre along the fall line, within ``half_width`` of the
    centre line (horizontal distance across it), released from rest. The grid
    covers the band and ``margin`` on each side, from ``length + 20`` behind
    the centre to ``2.5 length`` ahead of the frictionless travel
    ``g sin(slope) duration^2 / 2``, with open edges. The lateral edges of the
    band thin its centre a little: at 2 m cells and 35 degrees the cap's
    length at 8 s in a strip of +-4 m about the centre line is 0.6 % shorter
    with ``half_width = 45`` than on an infinite band.

    Parameters
    ----------
    slope, azimuth : float
        Plane inclination and fall-line direction (degrees).
    spacing : float
        Cell size (m).
    half_width, margin, length, thickness : float
        Band half-width, grid margin beside it, cap half-length and centre
        thickness (bed-normal), in m.
    duration : float
        Time (s) whose travel the grid must hold.
    gravity : float
        For the travel (m/s2).

    Returns
    -------
    grid : RasterModelGrid
        With ``topographic__elevation`` and ``mass_flow__thickness``
        (vertical).
    along : ndarray
        Slope-parallel distance of each node down the fall line from the cap's
        centre (m).
    across : ndarray
        Horizontal distance of each node from the centre line (m).

    Examples
    --------
    >>> grid, along, across = savage_hutter_band(35.0, 30.0, spacing=4.0)
    >>> grid.shape
    (65, 83)
    >>> h = grid.at_node["mass_flow__thickness"] * np.cos(np.radians(35.0))
    >>> round(float(h.max()), 1), bool(np.all(np.abs(across[h > 0]) <= 45.0))
    (5.0, True)
    """
    cos_slope = np.cos(np.radians(slope))
    angle = np.radians(azimuth)
    travel = 0.5 * gravity * np.sin(np.radians(slope)) * duration**2
    behind, ahead = -length - 20.0, travel + 2.5 * length
    side = half_width + margin
    # Corners of the covered rectangle (horizontal: along the fall line
    # xi cos(slope)), rotated into the grid.
    p = np.array([behind, behind, ahead, ahead]) * cos_slope
    q = np.array([-side, side, -side, side])
    xs = p * np.cos(angle) - q * np.sin(angle)
    ys = p * np.sin(angle) + q * np.cos(angle)
    shape = (
        int((ys.max() - ys.min()) / spacing) + 3,
        int((xs.max() - xs.min()) / spacing) + 3,
    )
    grid = RasterModelGrid(
        shape,
        xy_spacing=spacing,
        xy_of_lower_left=(xs.min() - spacing, ys.min() - spacing),
    )
    x, y = grid.x_of_node, grid.y_of_node
    horizontal = x * np.cos(angle) + y * np.sin(angle)
    across = -x * np.sin(angle) + y * np.cos(angle)
    along = horizontal / cos_slope
    grid.add_field(
        "topographic__elevation", -horizontal * np.tan(np.radians(slope)), at="node"
    )
    normal = thickness * np.maximum(1.0 - (along / length) ** 2, 0.0)
    normal[np.abs(across) > half_width] = 0.0
    grid.add_field("mass_flow__thickness", normal / cos_slope, at="node", units="m")
    return grid, along, across


def thacker_bowl(cells=100):
    """Thacker's (1981) planar oscillation at ``t = 0`` on ``[-2, 2]^2``.

    The paraboloid bowl of :func:`landlab_coulomb.analytic.thacker_planar_bowl`
    (a = 1, h0 = 0.1, sigma = 0.5), ``cells`` by ``cells`` core cells with a
    ring of closed-boundary nodes around them, holding
    ``topographic__elevation``, ``mass_flow__thickness`` and both velocity
    fields. Its exact solution is the classical equations'
    (``terrain_metric=False``), with no friction.

    Examples
    --------
    >>> grid = thacker_bowl(50)
    >>> grid.shape, round(float(grid.dx), 3)
    ((52, 52), 0.08)
    """
    from .analytic import thacker_planar_bowl

    dx = 4.0 / cells
    grid = RasterModelGrid(
        (cells + 2, cells + 2), xy_spacing=dx, xy_of_lower_left=(-2 - dx, -2 - dx)
    )
    h, u, v, bed = thacker_planar_bowl(grid.x_of_node, grid.y_of_node, 0.0)
    grid.add_field("topographic__elevation", bed, at="node")
    grid.add_field("mass_flow__thickness", h, at="node")
    grid.add_field("mass_flow__x_velocity", u, at="node")
    grid.add_field("mass_flow__y_velocity", v, at="node")
    return grid


def dam_break_strip(theta, h0, length, n_up, n_dn, dxi):
    """A 3-row strip in slope coordinates for dam breaks on a plane.

    Closed top and bottom rows, open ends; slope-parallel cells of ``dxi``
    (horizontal spacing ``dxi cos(theta)``), bed ``b = -xi sin(theta)``, the dam
    on the face at ``xi = 0`` with ``n_up`` cells behind it and ``n_dn`` ahead,
    and a reservoir of bed-normal thickness ``h0`` over ``-length < xi < 0``.

    Returns
    -------
    grid : RasterModelGrid
    xi : ndarray
        The cell centres along the strip (one row, m).

    Examples
    --------
    >>> grid, xi = dam_break_strip(30.0, 2.0, 4.0, 6, 4, 1.0)
    >>> grid.shape, xi[:2].tolist()
    ((3, 10), [-5.5, -4.5])
    """
    th = np.radians(theta)
    cos_t = np.cos(th)
    ncols = n_up + n_dn
    grid = RasterModelGrid((3, ncols), xy_spacing=dxi * cos_t)
    grid.set_closed_boundaries_at_grid_edges(False, True, False, True)
    xi = (np.arange(ncols) - n_up + 0.5) * dxi
    xi_node = np.tile(xi, 3)
    grid.add_field("topographic__elevation", -xi_node * np.sin(th), at="node")
    grid.add_field(
        "mass_flow__thickness",
        np.where((xi_node < 0.0) & (xi_node > -length), h0 / cos_t, 0.0),
        at="node",
    )
    return grid, xi


def mangeney_strip(theta, delta, h0, t_end, dxi, coarse=2.0, g=_G):
    """:func:`dam_break_strip` sized for Mangeney's dam break up to ``t_end``.

    The reservoir spans ``-L < xi < 0`` with ``L = 2 c0 t_end + 25 m``
    (``c0 = sqrt(g cos(theta) h0)``): in the frame sliding with the reservoir
    the disturbance from its upstream tail travels at ``c0`` and meets the dam
    rarefaction after ``t_end``, so the fan sees an infinite reservoir. The
    strip reaches 20 m beyond the exact front at ``t_end``. Cell centres sit at
    ``(k + 1/2) dxi``, aligned for every ``dxi = coarse / 2^j``, so that pairs
    of fine cells restrict exactly onto a coarse one. ``theta = delta = 0`` is
    Ritter's dam break.

    Returns
    -------
    grid : RasterModelGrid
    xi : ndarray
        The cell centres along the strip (one row, m).

    Examples
    --------
    >>> grid, xi = mangeney_strip(30.0, 20.0, 20.0, 10.0, 2.0)
    >>> grid.shape
    (3, 332)
    """
    from .analytic import mangeney_front_positions

    c0 = math.sqrt(g * math.cos(math.radians(theta)) * h0)
    length = 2.0 * c0 * t_end + 25.0
    _, x_front = mangeney_front_positions(t_end, h0, theta, delta, g)
    n_up = int(math.ceil((length + 6.0) / coarse) * round(coarse / dxi))
    n_dn = int(math.ceil((float(x_front) + 20.0) / coarse) * round(coarse / dxi))
    return dam_break_strip(theta, h0, length, n_up, n_dn, dxi)


def savage_hutter_strip(
    slope, spacing=1.0, length=50.0, thickness=5.0, duration=8.0, ahead=None,
    behind=80.0, edges="looped", g=_G,
):  # fmt: skip
    """The Savage–Hutter parabolic cap on a one-row strip along the fall line.

    Bed-normal thickness ``thickness (1 - (xi / length)^2)`` at slope-parallel
    distance ``xi`` from the cap's centre, uniform across, released from rest;
    ``behind`` m of strip above the centre and ``ahead`` (default: the
    frictionless travel in ``duration`` plus 150 m) below it, in cells of
    ``spacing`` along the slope. ``edges="looped"`` loops the strip across
    (closed ends); ``"closed"`` closes all four edges.

    Returns
    -------
    grid : RasterModelGrid
    xi : ndarray
        Slope-parallel position of every node from the cap's centre (m).

    Examples
    --------
    >>> grid, xi = savage_hutter_strip(20.0, spacing=2.0)
    >>> grid.shape, float(xi[40])
    ((3, 168), 1.0)
    """
    th = np.radians(slope)
    cos_t = np.cos(th)
    if ahead is None:
        ahead = 0.5 * g * np.sin(th) * duration**2 + 150.0
    n_up, n_dn = int(behind / spacing), int(ahead / spacing)
    ncols = n_up + n_dn
    if edges == "looped":
        grid = looped_strip(ncols, spacing * cos_t)
    else:
        grid = RasterModelGrid((3, ncols), xy_spacing=spacing * cos_t)
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    xi = np.tile((np.arange(ncols) - n_up + 0.5) * spacing, 3)
    grid.add_field("topographic__elevation", -xi * np.sin(th), at="node")
    normal = thickness * np.maximum(1.0 - (xi / length) ** 2, 0.0)
    grid.add_field("mass_flow__thickness", normal / cos_t, at="node")
    return grid, xi


def plane_slab(theta, azimuth, thickness=1.0, half=31, margin=3, spacing=1.0, v0=0.0):
    """A square slab of uniform bed-normal ``thickness`` on an inclined plane.

    The bed is ``b = -tan(theta) (x cos(a) + y sin(a))`` about the grid's
    centre; the slab covers ``2 half + 1`` cells square with ``margin`` dry
    cells around it. With ``v0 > 0`` it starts at slope-parallel speed ``v0``
    down the fall line (horizontal velocity ``v0 cos(theta) (cos a, sin a)``).

    Returns
    -------
    grid : RasterModelGrid
    centre : ndarray of bool
        The central 3 x 3 cells, read before the edge waves arrive.
    direction : ndarray
        The unit fall-line direction ``(cos a, sin a)``.
    along : ndarray
        Horizontal distance of every node along the fall line from the centre.

    Examples
    --------
    >>> grid, centre, direction, along = plane_slab(35.0, 30.0, half=5)
    >>> grid.shape, int(centre.sum())
    ((17, 17), 9)
    """
    n = 2 * half + 1 + 2 * margin
    grid = RasterModelGrid((n, n), xy_spacing=spacing)
    mid = 0.5 * (n - 1) * spacing
    x = grid.x_of_node - mid
    y = grid.y_of_node - mid
    a = math.radians(azimuth)
    direction = np.array([math.cos(a), math.sin(a)])
    cos_t = math.cos(math.radians(theta))
    along = x * direction[0] + y * direction[1]
    grid.add_field(
        "topographic__elevation", -math.tan(math.radians(theta)) * along, at="node"
    )
    extent = (half + 0.5) * spacing
    inside = (np.abs(x) < extent) & (np.abs(y) < extent)
    grid.add_field(
        "mass_flow__thickness", np.where(inside, thickness / cos_t, 0.0), at="node"
    )
    if v0 > 0.0:
        names = ("mass_flow__x_velocity", "mass_flow__y_velocity")
        for name, d in zip(names, direction, strict=True):
            grid.add_field(name, np.where(inside, v0 * cos_t * d, 0.0), at="node")
    centre = (np.abs(x) < 1.5 * spacing) & (np.abs(y) < 1.5 * spacing)
    return grid, centre, direction, along


def viscous_channel(ncross, width, thickness=0.1, slope=10.0, length=8.0, dxi=0.1):
    """A slab in a rectangular channel along the fall line, for (49).

    A slab of bed-normal ``thickness`` and ``length`` m along the fall line of
    a ``slope``-degree plane, ``width`` wide over ``ncross`` cells, in cells of
    ``dxi`` along the slope, with 5 dry cells above it and 3 m below, closed
    walls all round.

    Returns
    -------
    grid : RasterModelGrid
    middle : int
        The column of the slab's middle.
    y : ndarray
        Cross-stream position of the core cells of a column from one wall (m).

    Examples
    --------
    >>> grid, middle, y = viscous_channel(20, 0.2)
    >>> grid.shape, middle, round(float(y[0]), 3)
    ((22, 115), 45, 0.005)
    """
    th = math.radians(slope)
    cos_t = math.cos(th)
    dy = width / ncross
    n_up, n_slab, n_dn = 5, int(round(length / dxi)), int(math.ceil(3.0 / dxi))
    ncols = n_up + n_slab + n_dn
    nrows = ncross + 2
    grid = RasterModelGrid((nrows, ncols), xy_spacing=(dxi * cos_t, dy))
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    xi = np.tile((np.arange(ncols) - n_up + 0.5) * dxi, nrows)
    grid.add_field("topographic__elevation", -xi * math.sin(th), at="node")
    inside = (xi > 0.0) & (xi < length)
    grid.add_field(
        "mass_flow__thickness", np.where(inside, thickness / cos_t, 0.0), at="node"
    )
    return grid, n_up + n_slab // 2, (np.arange(ncross) + 0.5) * dy


def flat_layer(n=6, thickness=1.0):
    """A uniform layer over the whole core of an ``n`` x ``n`` flat grid of 1 m
    cells with closed walls: it cannot move, so only its pore pressure changes.

    Examples
    --------
    >>> grid = flat_layer()
    >>> float(grid.at_node["mass_flow__thickness"].sum())
    16.0
    """
    grid = RasterModelGrid((n, n), xy_spacing=1.0)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_zeros("topographic__elevation", at="node")
    h = grid.add_zeros("mass_flow__thickness", at="node")
    h[grid.core_nodes] = thickness
    return grid


def looped_strip(ncols, spacing):
    """A one-row strip: 3 rows of ``ncols`` nodes of ``spacing`` (m), looped
    across (uniform in y, no side walls), closed at both ends; the 1-D scenes
    of the verification and stability studies.

    Examples
    --------
    >>> grid = looped_strip(6, 0.5)
    >>> grid.shape, len(grid.core_nodes)
    ((3, 6), 4)
    """
    grid = RasterModelGrid((3, ncols), xy_spacing=spacing)
    grid.set_looped_boundaries(True, False)
    for edge in (grid.nodes_at_left_edge, grid.nodes_at_right_edge):
        grid.status_at_node[edge] = grid.BC_NODE_IS_CLOSED
    return grid


def column_collapse(cells_per_width, width=1.0, height=1.0, run=4.0):
    """A granular column against a closed wall on flat ground.

    A column ``width`` wide and ``height`` high in cells of ``width /
    cells_per_width``, uniform across a looped one-row strip that runs ``run``
    m from the wall to a closed far end.

    Examples
    --------
    >>> grid = column_collapse(8)
    >>> grid.shape, float(grid.at_node["mass_flow__thickness"].sum())
    ((3, 34), 8.0)
    """
    dx = width / cells_per_width
    grid = looped_strip(int(round(run / dx)) + 2, dx)
    grid.add_zeros("topographic__elevation", at="node")
    thickness = grid.add_zeros("mass_flow__thickness", at="node")
    core = grid.core_nodes
    thickness[core[grid.x_of_node[core] - 0.5 * dx < width]] = height
    return grid
