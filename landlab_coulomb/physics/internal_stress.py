"""Earth pressure (24)/(25) and transverse shear (30) as a bounded projection.

Both are internal stresses of the granular solid that resist the relative
motion of neighbouring columns, bounded by Coulomb failure. They act after the
explicit stage update and before basal friction (``docs/numerics.md``):

- **normal** (earth pressure): each face's deviatoric force within the bounds of
  :func:`.earth_pressure.normal_force_bounds`, on the velocity component normal
  to the face;
- **shear**: each face's tangential force within
  :func:`.transverse_shear.shear_force_bound`, with ``k P`` from the normal
  solve, on the tangential component.

Along one grid row (or column) the wet core cells form a chain. With ``s_j = dt
/ (H_j dx)`` the post-step velocity is ``u_j = u*_j + s_j (F_{j-1/2} -
F_{j+1/2})``, and the forces solve the bounded problem of
:mod:`landlab_coulomb.linalg.bounded_tridiagonal`, whose optimality conditions
are the Coulomb rules on every face: active while extending, passive while
compressing, locked otherwise. The projection conserves momentum and never adds
kinetic energy; the shear's target is the grid shear rate of the fall-line
frame's extension rather than 0, clamped to the trial strain
(:func:`subtract_frame_extension`), so that it adds none either.

A closed neighbour is an immovable wall for the normal force, and free-slip for
the shear unless ``rough_walls``; a dry neighbour ends the chain freely, and so
does an open one, except that it carries the explicit extra pressure of a
``k_act`` above 1 (the material continues beyond it). A looped line is one
cyclic chain where all its cells are wet, and a wet run across its seam one
chain that wraps
(``docs/decisions/cyclic-chains.md``). Material at rest is projected like the
rest (``docs/decisions/bounded-line-projection.md``).
"""

import numpy as np
from numba import njit, prange

from ..linalg.bounded_tridiagonal import (
    WORK_ROWS,
    bounded_chain_forces,
    bounded_cycle_forces,
)
from ..raster.bed_geometry import face_cross_metric, face_normal_metric
from ..raster.neighbours import CLOSED, CORE, GHOST, OPEN, is_wet
from .earth_pressure import face_solid_pressure, normal_force_bounds, solid_pressure
from .transverse_shear import shear_force_bound

# Rows of a chain's scratch space.
STEP, STRAIN, CROSS, LOWER, UPPER, EXPLICIT, FORCE, ACTIVE, SPARE = range(9)
WORK = 9
SCRATCH_ROWS = WORK + WORK_ROWS


@njit(cache=True, inline="always", error_model="numpy")
def chain_lines(direction, region):
    """``(first_line, last_line, first, last)``: the grid lines of a region along
    ``direction`` (rows if 0, columns if 1) and the positions along them."""
    r0, r1, c0, c1 = region
    if direction == 0:
        return r0, r1, c0, c1
    return c0, c1, r0, r1


@njit(cache=True, inline="always", error_model="numpy")
def chain_views(scratch, n):
    """The rows of a chain's scratch space, ``n`` cells long (``n + 1`` faces):
    ``(step, strain, lower, upper, explicit, force, active, cross)``."""
    nf = n + 1
    return (
        scratch[STEP, :n], scratch[STRAIN, :nf], scratch[LOWER, :nf],
        scratch[UPPER, :nf], scratch[EXPLICIT, :nf], scratch[FORCE, :nf],
        scratch[ACTIVE, :nf], scratch[CROSS, :n],
    )  # fmt: skip


@njit(cache=True, inline="always", error_model="numpy")
def chain_cell(direction, line, position, period):
    """(row, column) of ``position`` along grid line ``line`` (a row if
    ``direction`` is 0, a column if 1). On a looped line (``period`` > 0: its
    ``period`` core cells are at positions ``1..period``) positions beyond the
    seam wrap around (``docs/decisions/cyclic-chains.md``)."""
    if period > 0:
        if position > period:
            position -= period
        elif position < 1:
            position += period
    return (line, position) if direction == 0 else (position, line)


@njit(cache=True, inline="always", error_model="numpy")
def in_chain(kinds, thickness, dry_thickness, direction, line, position):
    """Whether the cell at ``position`` of grid line ``line`` is a wet core cell."""
    r, c = chain_cell(direction, line, position, 0)
    return kinds[r, c] == CORE and is_wet(thickness[r, c], dry_thickness)


@njit(cache=True, inline="always", error_model="numpy")
def next_chain(kinds, thickness, dry_thickness, direction, line, position, last):
    """``(start, stop)`` of the first chain at or after ``position`` and before
    ``last``; ``start == last`` if there is none."""
    while position < last and not in_chain(
        kinds, thickness, dry_thickness, direction, line, position
    ):
        position += 1
    start = position
    while position < last and in_chain(
        kinds, thickness, dry_thickness, direction, line, position
    ):
        position += 1
    return start, position


@njit(cache=True, inline="always", error_model="numpy")
def chain_strain(direction, line, start, n, velocity, strain, period=0, cyclic=False):
    """``u_j - u_{j-1}`` on the chain's faces ``0..n``; the outside is at rest,
    unless the chain is ``cyclic`` (face ``n`` is then face 0)."""
    for f in range(n + 1):
        low_r, low_c = chain_cell(direction, line, start - 1 + f, period)
        high_r, high_c = chain_cell(direction, line, start + f, period)
        low = velocity[low_r, low_c] if f > 0 or cyclic else 0.0
        high = velocity[high_r, high_c] if f < n or cyclic else 0.0
        strain[f] = high - low


@njit(cache=True, inline="always", error_model="numpy")
def subtract_frame_extension(
    direction, line, start, n, extension, spacing, strain, period=0, cyclic=False
):
    """Take ``spacing`` times the mean ``extension`` of its two cells from the
    strain of each face between two chain cells (all faces if ``cyclic``;
    the end faces of an open chain border the outside, at rest), at most the
    strain itself and only of its sign: the target lies between 0 and the
    trial strain, so the shear force still opposes the face's relative
    motion and adds no kinetic energy."""
    first, stop = (0, n) if cyclic else (1, n)
    for f in range(first, stop):
        low_r, low_c = chain_cell(direction, line, start - 1 + f, period)
        high_r, high_c = chain_cell(direction, line, start + f, period)
        rate = extension[low_r, low_c] + extension[high_r, high_c]
        if rate != 0.0:
            offset = spacing * (0.5 * rate)
            trial = strain[f]
            strain[f] -= min(max(offset, min(trial, 0.0)), max(trial, 0.0))


@njit(cache=True, error_model="numpy")
def assemble_chain(
    direction, shear, line, start, stop, thickness, coefficients, kinds, materials,
    geometry, velocity, other, memory, dt, spacing, scratch, rough_walls, period=0,
    cyclic=False, extension=None,
):  # fmt: skip
    """Steps, bounds, the explicit part (applied to ``velocity`` and, through
    the bed metric, to the ``other`` component), strains and the warm start of
    the chain ``start:stop`` in ``scratch``. ``period`` > 0 on a
    looped line (positions wrap, :func:`chain_cell`); a ``cyclic`` chain is the
    whole looped line, whose face ``n`` is its face 0 (both between its last
    and first cells).

    A chain's end face against a closed node carries shear only if
    ``rough_walls`` (``docs/decisions/free-slip-closed-walls.md``).

    ``extension`` (shear only; None: none): each cell's grid shear rate from
    the fall-line frame's normal strain
    (:func:`.transverse_shear.frame_extension_field`). Each face between two
    chain cells subtracts ``spacing`` times its mean from the strain, clamped
    between 0 and the trial strain (:func:`subtract_frame_extension`), so that
    the shear (30) resists the frame's shear, a locked face keeps the extension
    and the force still opposes the relative motion (``docs/theory.md``).
    """
    # docs/decisions/named-state.md: arrays out of their containers once.
    g0, ratio = coefficients.normal_gravity, coefficients.pore_pressure_ratio
    k_active, k_passive, sin_phi_int = (
        materials.k_active, materials.k_passive, materials.sin_internal_friction
    )  # fmt: skip
    cos_theta = geometry.cos_theta
    normal_force, shear_force, normal_active, shear_active = memory
    n = stop - start
    nf = n + 1
    step, strain, lower, upper, explicit, force, active, cross = chain_views(scratch, n)
    # A force along the acted component a moves the velocity by G^-1 e_a
    # (docs/decisions/earth-pressure-metric.md).
    acts_on_x = (direction == 0) != shear
    slope_a = geometry.slope_x if acts_on_x else geometry.slope_y
    slope_b = geometry.slope_y if acts_on_x else geometry.slope_x
    for j in range(n):
        r, c = chain_cell(direction, line, start + j, period)
        mobility = dt / (thickness[r, c] * spacing)
        step[j] = mobility * face_normal_metric(slope_a[r, c], cos_theta[r, c])
        cross[j] = mobility * face_cross_metric(
            slope_a[r, c], slope_b[r, c], cos_theta[r, c]
        )
    # Face f lies between chain cells f - 1 and f and is stored at the first.
    for f in range(nf):
        lower[f] = upper[f] = explicit[f] = 0.0
        # Each face's P, k_act, k_pass, sin(phi_int), cos(theta): the
        # mean of its two cells (P harmonic); a chain's end face only against a
        # wall, with the inside cell's values.
        ra, ca = chain_cell(direction, line, start - 1 + f, period)
        rb, cb = chain_cell(direction, line, start + f, period)
        if (f == 0 or f == n) and not cyclic:
            rw, cw = (ra, ca) if f == 0 else (rb, cb)
            rc, cc = (rb, cb) if f == 0 else (ra, ca)
            if kinds[rw, cw] == OPEN and not shear:
                # The material continues beyond an open edge, and so does the
                # extra pressure of a k_act above 1 (docs/decisions/open-edges.md).
                pressure = solid_pressure(thickness[rc, cc], ratio[rc, cc], g0[rc, cc])
                explicit[f] = normal_force_bounds(
                    pressure, k_active[rc, cc], k_passive[rc, cc]
                )[0]
                continue
            if kinds[rw, cw] != CLOSED or (shear and not rough_walls):
                continue
            pressure = solid_pressure(thickness[rc, cc], ratio[rc, cc], g0[rc, cc])
            k_act, k_pass = k_active[rc, cc], k_passive[rc, cc]
            sin_phi = sin_phi_int[rc, cc]
            cos_bed = cos_theta[rc, cc]
        else:
            pressure = face_solid_pressure(
                solid_pressure(thickness[ra, ca], ratio[ra, ca], g0[ra, ca]),
                solid_pressure(thickness[rb, cb], ratio[rb, cb], g0[rb, cb]),
            )
            k_act = 0.5 * (k_active[ra, ca] + k_active[rb, cb])
            k_pass = 0.5 * (k_passive[ra, ca] + k_passive[rb, cb])
            sin_phi = 0.5 * (sin_phi_int[ra, ca] + sin_phi_int[rb, cb])
            cos_bed = 0.5 * (cos_theta[ra, ca] + cos_theta[rb, cb])
        if shear:
            tau = shear_force_bound(sin_phi, cos_bed, pressure, normal_force[ra, ca])
            lower[f] = -tau
            upper[f] = tau
        else:
            explicit[f], lower[f], upper[f] = normal_force_bounds(
                pressure, k_act, k_pass
            )
    for j in range(n):
        r, c = chain_cell(direction, line, start + j, period)
        velocity[r, c] += step[j] * (explicit[j] - explicit[j + 1])
        other[r, c] += cross[j] * (explicit[j] - explicit[j + 1])
    chain_strain(direction, line, start, n, velocity, strain, period, cyclic)
    if shear and extension is not None:
        subtract_frame_extension(
            direction, line, start, n, extension, spacing, strain, period, cyclic
        )
    # The last forces on these faces start the iteration.
    for f in range(nf):
        low_r, low_c = chain_cell(direction, line, start - 1 + f, period)
        if shear:
            force[f] = shear_force[low_r, low_c]
            active[f] = shear_active[low_r, low_c]
        else:
            force[f] = normal_force[low_r, low_c] - explicit[f]
            active[f] = normal_active[low_r, low_c]


@njit(cache=True, error_model="numpy")
def apply_chain_forces(
    direction, shear, line, start, stop, velocity, other, memory, scratch, period=0
):
    """Apply the chain's forces in ``scratch`` to ``velocity`` (and ``other``)
    and keep them, with their active set, in ``memory`` for the next
    projection."""
    normal_force, shear_force, normal_active, shear_active = memory
    n = stop - start
    step, _, _, _, explicit, force, active, cross = chain_views(scratch, n)
    for j in range(n):
        r, c = chain_cell(direction, line, start + j, period)
        velocity[r, c] += step[j] * (force[j] - force[j + 1])
        other[r, c] += cross[j] * (force[j] - force[j + 1])
    for f in range(n + 1):
        r, c = chain_cell(direction, line, start - 1 + f, period)
        if shear:
            shear_force[r, c] = force[f]
            shear_active[r, c] = active[f]
        else:
            normal_force[r, c] = explicit[f] + force[f]
            normal_active[r, c] = active[f]


@njit(cache=True, error_model="numpy")
def _project_chain(
    direction, shear, line, start, stop, thickness, coefficients, kinds, materials,
    geometry, velocity, other, memory, dt, spacing, scratch, rough_walls, period,
    cyclic, extension,
):  # fmt: skip
    """Assemble, solve and apply one chain; 1 if the solver did not settle."""
    assemble_chain(
        direction, shear, line, start, stop, thickness, coefficients, kinds,
        materials, geometry, velocity, other, memory, dt, spacing, scratch,
        rough_walls, period, cyclic, extension,
    )  # fmt: skip
    n = stop - start
    step, strain, lower, upper, _, force, active, _ = chain_views(scratch, n)
    if cyclic:
        iterations = bounded_cycle_forces(
            step, strain[:n], lower[:n], upper[:n], force[:n], active[:n],
            scratch[WORK:],
        )  # fmt: skip
        force[n] = force[0]
        active[n] = active[0]
    else:
        iterations = bounded_chain_forces(
            step, strain, lower, upper, force, active, scratch[WORK:]
        )
    apply_chain_forces(
        direction,
        shear,
        line,
        start,
        stop,
        velocity,
        other,
        memory,
        scratch,
        period,
    )
    return 1 if iterations < 0 else 0


@njit(cache=True, parallel=True, error_model="numpy")
def internal_stress_pass(
    direction, shear, thickness, coefficients, kinds, materials, geometry,
    velocity, other, memory, dt, dry_thickness, spacing, region, spans,
    rough_walls, extension=None,
):  # fmt: skip
    """Project one velocity component along the chains of one direction.

    ``direction`` 0: chains along rows, faces ``(r, c)|(r, c + 1)`` stored at
    ``[r, c]``; 1: along columns, faces ``(r, c)|(r + 1, c)``. ``shear`` False:
    earth pressure on the normal component; True: transverse shear on the
    tangential component, bounded with the normal forces of the same faces in
    ``memory`` (a :class:`~landlab_coulomb.state.StressMemory`, which keeps each
    face's last forces and active sets to start the next projection).
    ``coefficients`` gives ``g_0`` and ``lambda`` (a
    :class:`~landlab_coulomb.state.CellCoefficients`), ``materials`` ``k_act``,
    ``k_pass`` and ``sin(phi_int)``, ``geometry`` the bed slopes and
    ``cos(theta)`` (a :class:`~landlab_coulomb.state.BedGeometry`).
    ``rough_walls``: whether closed nodes carry transverse shear. ``velocity``
    (the acted component) and ``other`` (the other one, which a force moves
    through the off-diagonal bed metric) are updated in place on the region's
    wet core cells. ``extension`` (shear only): the cells' grid shear rates
    from the fall-line frame's normal strain, which the shear does not resist
    (:func:`assemble_chain`); None: the grid frame.

    ``spans`` (shape ``(lines, 2)``: rows if ``direction`` is 0, columns if 1)
    bound the positions searched for chains on each line
    (:func:`~landlab_coulomb.raster.wet_region.row_spans`: every wet cell of
    the line lies within its span); a looped line is searched whole.

    Returns the number of chains whose active-set iteration did not settle.
    """
    first_line, last_line, first, last = chain_lines(direction, region)
    unsettled = np.zeros(last_line - first_line, dtype=np.int64)
    size = kinds.shape[1] if direction == 0 else kinds.shape[0]
    for line in prange(first_line, last_line):
        # A looped line (both ends looped ghosts, docs/decisions/cyclic-chains.md):
        # all wet, one cyclic chain; a wet run across the seam, one chain that
        # wraps; the runs in between as usual.
        low_r, low_c = chain_cell(direction, line, 0, 0)
        high_r, high_c = chain_cell(direction, line, size - 1, 0)
        looped = (
            first == 0 and last == size and size > 3
            and kinds[low_r, low_c] == GHOST and kinds[high_r, high_c] == GHOST
        )  # fmt: skip
        position, stop = first, last
        if not looped:
            position, stop = max(first, spans[line, 0]), min(last, spans[line, 1])
            if position >= stop:
                continue
        scratch = np.empty((SCRATCH_ROWS, last - first + 2))
        period = 0
        if looped:
            period = size - 2
            head = 1
            while head <= period and in_chain(
                kinds, thickness, dry_thickness, direction, line, head
            ):
                head += 1
            if head > period:
                unsettled[line - first_line] += _project_chain(
                    direction, shear, line, 1, period + 1, thickness,
                    coefficients, kinds, materials, geometry, velocity, other, memory,
                    dt, spacing, scratch, rough_walls, period, True, extension,
                )  # fmt: skip
                continue
            tail = period
            while tail >= 1 and in_chain(
                kinds, thickness, dry_thickness, direction, line, tail
            ):
                tail -= 1
            position, stop = 1, period + 1
            if head > 1 and tail < period:
                unsettled[line - first_line] += _project_chain(
                    direction, shear, line, tail + 1, period + head, thickness,
                    coefficients, kinds, materials, geometry, velocity, other, memory,
                    dt, spacing, scratch, rough_walls, period, False, extension,
                )  # fmt: skip
                position, stop = head, tail + 1
        while position < stop:
            start, position = next_chain(
                kinds, thickness, dry_thickness, direction, line, position, stop
            )
            if start < position:
                unsettled[line - first_line] += _project_chain(
                    direction, shear, line, start, position, thickness,
                    coefficients, kinds, materials, geometry, velocity, other, memory,
                    dt, spacing, scratch, rough_walls, period, False, extension,
                )  # fmt: skip
    return unsettled.sum()
