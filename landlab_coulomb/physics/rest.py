"""Rest under the Coulomb closure: creep that held neighbours can stop.

The stage applies the internal stresses (24), (25), (30) before basal friction
(31), as two projections. Beside neighbours that friction holds, the split
shares their trial velocities with a cell through locked faces and can leave
it a residual that never vanishes, where the joint problem (both bounded at
once) would hold it. :func:`creep_is_held` asks, after a step, whether a static
state exists that stops every moving cell: more passive earth pressure on the
faces it moves towards, within the bound of (24), with the reaction taken by
the friction reserve of the held neighbours behind them, and its own basal
friction (31a) for the rest. If one exists for every moving cell, the flow is
at rest (``docs/decisions/rest-by-static-admissibility.md``).
"""

import math

import numpy as np
from numba import njit

from ..raster.bed_geometry import face_cross_metric, face_normal_metric
from ..raster.neighbours import CORE, is_wet
from .earth_pressure import face_solid_pressure, solid_pressure

#: Factor by which the spare passive force of a face and the friction reserve
#: of the neighbour behind it must exceed what they are asked to take: it
#: covers the bed metric's cross term on the cell, which the test leaves out.
SAFETY = 2.0


@njit(cache=True, inline="always", error_model="numpy")
def face_support(
    direction, sign, r, c, thickness, velocities, kinds, coefficients, materials,
    geometry, normal_force, record, dt, spacing, dry_thickness,
):  # fmt: skip
    """``(speed, push, cross)``: the speed (m/s) along ``direction`` (0: x,
    1: y) that the face of cell ``(r, c)`` on its ``sign`` side (+1 or -1)
    could still take from the cell by more passive earth pressure; the speed
    each unit of it gives the neighbour there (its reaction); and the speed
    along the other axis that each unit of it gives the cell, through the bed
    metric (its magnitude). The speed is 0 unless that neighbour is a wet core
    cell held at rest; it is limited by the face's bound of (24) and by the
    neighbour's friction reserve, each over :data:`SAFETY`."""
    rn = r + sign * direction
    cn = c + sign * (1 - direction)
    if not (0 <= rn < kinds.shape[0] and 0 <= cn < kinds.shape[1]):
        return 0.0, 0.0, 0.0
    h, hn = thickness[r, c], thickness[rn, cn]
    if (
        kinds[rn, cn] != CORE
        or not is_wet(hn, dry_thickness)
        or velocities[0][rn, cn] != 0.0
        or velocities[1][rn, cn] != 0.0
    ):
        return 0.0, 0.0, 0.0
    reserve = record[0, rn, cn] - record[1, rn, cn]
    if reserve <= 0.0:
        return 0.0, 0.0, 0.0
    g0, ratio = coefficients.normal_gravity, coefficients.pore_pressure_ratio
    pressure = face_solid_pressure(
        solid_pressure(h, ratio[r, c], g0[r, c]),
        solid_pressure(hn, ratio[rn, cn], g0[rn, cn]),
    )
    k_passive = 0.5 * (materials.k_passive[r, c] + materials.k_passive[rn, cn])
    # The face is stored at its low cell, and its force pushes the high cell
    # towards +direction: more compression raises it, whichever side it is.
    face_r, face_c = (r, c) if sign > 0 else (rn, cn)
    spare = max(0.0, (k_passive - 1.0) * pressure - normal_force[face_r, face_c])
    slope_a = geometry.slope_x if direction == 0 else geometry.slope_y
    slope_b = geometry.slope_y if direction == 0 else geometry.slope_x
    cos_theta = geometry.cos_theta
    step = dt / (h * spacing) * face_normal_metric(slope_a[r, c], cos_theta[r, c])
    push = dt / (hn * spacing) * (
        face_normal_metric(slope_a[rn, cn], cos_theta[rn, cn])
        + abs(face_cross_metric(slope_a[rn, cn], slope_b[rn, cn], cos_theta[rn, cn]))
    )  # fmt: skip
    cross = (
        dt
        / (h * spacing)
        * abs(face_cross_metric(slope_a[r, c], slope_b[r, c], cos_theta[r, c]))
    )
    force = min(spare, reserve / push) / SAFETY
    return step * force, push / step, cross / step


@njit(cache=True, error_model="numpy")
def _lean_on_neighbours(
    r, c, state, kinds, coefficients, materials, geometry, memories, record, dt,
    parameters, claims, offset_r, offset_c, accumulate,
):  # fmt: skip
    """Whether moving cell ``(r, c)`` can be held (see :func:`creep_is_held`);
    if ``accumulate``, add the reactions it puts on its neighbours to
    ``claims`` (indexed from ``(offset_r, offset_c)``)."""
    velocities = (state.x_velocity, state.y_velocity)
    u, v = velocities[0][r, c], velocities[1][r, c]
    speed = math.hypot(u, v)
    capacity = record[0, r, c]
    lengthen = (speed + capacity) / speed
    trial = (u * lengthen, v * lengthen)
    # Per axis: the supported speed, the push on the neighbour, the cross term.
    found = np.zeros((2, 3))
    for direction in range(2):
        component = trial[direction]
        if component != 0.0:
            support = face_support(
                direction, 1 if component > 0.0 else -1, r, c, state.thickness,
                velocities, kinds, coefficients, materials, geometry,
                memories[direction].normal_force, record, dt,
                parameters.dx if direction == 0 else parameters.dy,
                parameters.dry_thickness,
            )  # fmt: skip
            for k in range(3):
                found[direction, k] = support[k]
    support_u, push_u, cross_u = found[0, 0], found[0, 1], found[0, 2]
    support_v, push_v, cross_v = found[1, 0], found[1, 1], found[1, 2]
    # Each component's reduction at most its supported speed, the metric's
    # cross term counted against the other component.
    d_u = min(abs(trial[0]), support_u)
    d_v = min(abs(trial[1]), support_v)
    left_u = abs(trial[0]) - d_u + cross_v * d_v
    left_v = abs(trial[1]) - d_v + cross_u * d_u
    if math.hypot(left_u, left_v) > capacity:
        return False
    if accumulate:
        # The least fraction of the reductions that brings the trial speed
        # to the capacity: |trial| - t d on each component.
        a = d_u * d_u + d_v * d_v
        b = abs(trial[0]) * d_u + abs(trial[1]) * d_v
        excess = trial[0] * trial[0] + trial[1] * trial[1] - capacity * capacity
        fraction = 0.0
        if excess > 0.0 and a > 0.0:
            fraction = min(1.0, (b - math.sqrt(max(0.0, b * b - a * excess))) / a)
        if d_u > 0.0:
            cn = c + (1 if u > 0.0 else -1)
            claims[r - offset_r, cn - offset_c] += fraction * d_u * push_u
        if d_v > 0.0:
            rn = r + (1 if v > 0.0 else -1)
            claims[rn - offset_r, c - offset_c] += fraction * d_v * push_v
    return True


@njit(cache=True, error_model="numpy")
def creep_is_held(
    state, kinds, coefficients, materials, geometry, memories, record, dt,
    parameters, region,
):  # fmt: skip
    """Whether some cells move, and every moving core cell of the region could
    be held at rest by its own basal friction with the support of its held
    neighbours (:func:`face_support`).

    ``coefficients`` (a :class:`~landlab_coulomb.state.CellCoefficients`) and
    ``memories`` (the x and y :class:`~landlab_coulomb.state.StressMemory`) are
    those of the last stage, whose projections took ``dt``; ``record`` is that
    stage's friction capacity and trial speed in each cell
    (:func:`~landlab_coulomb.fv.stage.basal_update`). A moving cell's trial
    velocity is its velocity lengthened by its capacity. Each component is
    reduced by what the face ahead can take; the cell is held if its capacity
    covers what is left. The reactions of the least such reductions, summed
    over the cells that lean on a held neighbour, must then fit in its reserve
    over :data:`SAFETY`.
    """
    r0, r1, c0, c1 = region
    unused = np.zeros((1, 1))
    moving = 0
    for r in range(r0, r1):
        for c in range(c0, c1):
            if kinds[r, c] != CORE or (
                state.x_velocity[r, c] == 0.0 and state.y_velocity[r, c] == 0.0
            ):
                continue
            moving += 1
            if not _lean_on_neighbours(
                r, c, state, kinds, coefficients, materials, geometry, memories,
                record, dt, parameters, unused, 0, 0, False,
            ):  # fmt: skip
                return False
    if moving == 0:
        return False
    # Every cell can be held on its own; now what they ask of each neighbour.
    claims = np.zeros((r1 - r0 + 2, c1 - c0 + 2))
    for r in range(r0, r1):
        for c in range(c0, c1):
            if kinds[r, c] == CORE and (
                state.x_velocity[r, c] != 0.0 or state.y_velocity[r, c] != 0.0
            ):
                _lean_on_neighbours(
                    r, c, state, kinds, coefficients, materials, geometry,
                    memories, record, dt, parameters, claims, r0 - 1, c0 - 1, True,
                )  # fmt: skip
    for i in range(claims.shape[0]):
        for j in range(claims.shape[1]):
            if claims[i, j] > 0.0:
                r, c = r0 - 1 + i, c0 - 1 + j
                if SAFETY * claims[i, j] > record[0, r, c] - record[1, r, c]:
                    return False
    return True
