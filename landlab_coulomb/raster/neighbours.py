"""Node kinds, the neighbour predicates, and looped-boundary twins.

Each node of the ``(nrows, ncols)`` raster is one of four kinds, and each
question a kernel asks about a neighbour is one predicate here:

- :func:`carries_flow`: a core node or a looped ghost: it holds flow, so the
  reconstruction and the fluxes use its values;
- :func:`has_bed`: any node that is not closed: its elevation is data (closed
  nodes often hold NODATA), so the bed geometry may difference across it, and
  across an open edge as well;
- :func:`is_wet`: thicker than ``dry_thickness``: a velocity and a
  pore-pressure state are defined there.
"""

import numpy as np
from landlab import NodeStatus
from numba import njit

CORE = 0
OPEN = 1
CLOSED = 2
GHOST = 3


def node_kinds(status_at_node, shape):
    """Classify nodes as CORE, OPEN, CLOSED or GHOST (looped) on a (rows, cols) array.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4))
    >>> grid.status_at_node[grid.nodes_at_left_edge] = grid.BC_NODE_IS_CLOSED
    >>> node_kinds(grid.status_at_node, grid.shape)
    array([[2, 1, 1, 1],
           [2, 0, 0, 1],
           [2, 1, 1, 1]], dtype=int8)
    """
    status = np.asarray(status_at_node).reshape(shape)
    kinds = np.full(shape, CLOSED, dtype=np.int8)
    kinds[status == NodeStatus.CORE] = CORE
    kinds[status == NodeStatus.FIXED_VALUE] = OPEN
    kinds[status == NodeStatus.FIXED_GRADIENT] = OPEN
    kinds[status == NodeStatus.LOOPED] = GHOST
    return kinds


@njit(cache=True, inline="always", error_model="numpy")
def carries_flow(kind):
    """Whether a node of this kind holds flow (a core node or a looped ghost).

    Examples
    --------
    >>> carries_flow(CORE), carries_flow(GHOST), carries_flow(OPEN)
    (True, True, False)
    """
    return kind == CORE or kind == GHOST


@njit(cache=True, inline="always", error_model="numpy")
def flow_neighbour(kinds, r, c):
    """Whether node ``(r, c)`` exists and holds flow.

    Examples
    --------
    >>> import numpy as np
    >>> kinds = np.array([[CORE, OPEN]], dtype=np.int8)
    >>> flow_neighbour(kinds, 0, 0), flow_neighbour(kinds, 0, 1)
    (True, False)
    >>> flow_neighbour(kinds, 0, 2), flow_neighbour(kinds, -1, 0)
    (False, False)
    """
    nrows, ncols = kinds.shape
    return 0 <= r < nrows and 0 <= c < ncols and carries_flow(kinds[r, c])


@njit(cache=True, inline="always", error_model="numpy")
def has_bed(kinds, r, c):
    """Whether node ``(r, c)`` exists and its elevation is data (not closed).

    Examples
    --------
    >>> import numpy as np
    >>> kinds = np.array([[CORE, OPEN, CLOSED]], dtype=np.int8)
    >>> has_bed(kinds, 0, 1), has_bed(kinds, 0, 2), has_bed(kinds, 0, 3)
    (True, False, False)
    """
    nrows, ncols = kinds.shape
    return 0 <= r < nrows and 0 <= c < ncols and kinds[r, c] != CLOSED


@njit(cache=True, inline="always", error_model="numpy")
def is_wet(thickness, dry_thickness):
    """Whether a cell of this thickness has a velocity (thicker than dry).

    Examples
    --------
    >>> is_wet(1e-6, 1e-6), is_wet(2e-6, 1e-6)
    (False, True)
    """
    return thickness > dry_thickness


def looped_twins(kinds):
    """Flat indices ``(ghost, twin)`` pairing each looped node with its core twin.

    Landlab's looped perimeter nodes are copies of the core rows and columns at the
    opposite side: column 0 mirrors column ``ncols - 2`` and column ``ncols - 1``
    mirrors column 1 (likewise for rows), so the period is ``n - 2`` cells.

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((4, 5))
    >>> grid.set_looped_boundaries(False, True)
    >>> ghost, twin = looped_twins(node_kinds(grid.status_at_node, grid.shape))
    >>> [(int(g), int(t)) for g, t in zip(ghost, twin)][:2]
    [(5, 8), (9, 6)]
    """
    nrows, ncols = kinds.shape
    rows, cols = np.nonzero(kinds == GHOST)
    looped_x = np.any(kinds[1:-1, 0] == GHOST) if nrows > 2 else False
    looped_y = np.any(kinds[0, 1:-1] == GHOST) if ncols > 2 else False
    twin_rows = rows.copy()
    twin_cols = cols.copy()
    if looped_x:
        twin_cols[cols == 0] = ncols - 2
        twin_cols[cols == ncols - 1] = 1
    if looped_y:
        twin_rows[rows == 0] = nrows - 2
        twin_rows[rows == nrows - 1] = 1
    ghost = rows * ncols + cols
    twin = twin_rows * ncols + twin_cols
    is_copy = ghost != twin
    return ghost[is_copy].astype(np.int64), twin[is_copy].astype(np.int64)


@njit(cache=True, error_model="numpy")
def copy_to_ghosts(array2d, ghost, twin):
    """Overwrite looped ghost nodes with their twins' values (in place)."""
    flat = array2d.reshape(-1)
    for k in range(ghost.size):
        flat[ghost[k]] = flat[twin[k]]


def copy_planes_to_ghosts(arrays, ghost, twin, shape):
    """:func:`copy_to_ghosts` on every ``shape`` plane of each array."""
    for array in arrays:
        for plane in array.reshape(-1, *shape):
            copy_to_ghosts(plane, ghost, twin)
