"""Node kinds and looped-boundary twins (``landlab_coulomb.raster.neighbours``).

Every expected value is written out by hand for a small Landlab grid.
"""

import numpy as np
from landlab import RasterModelGrid

from landlab_coulomb.raster.neighbours import (
    CLOSED,
    CORE,
    GHOST,
    OPEN,
    looped_twins,
    node_kinds,
)


def test_node_kinds():
    """CORE -> 0, FIXED_VALUE and FIXED_GRADIENT -> OPEN, CLOSED -> CLOSED."""
    grid = RasterModelGrid((4, 5))
    grid.status_at_node[grid.nodes_at_left_edge] = grid.BC_NODE_IS_CLOSED
    grid.status_at_node[grid.nodes_at_top_edge] = grid.BC_NODE_IS_FIXED_GRADIENT
    grid.status_at_node[7] = grid.BC_NODE_IS_CLOSED
    kinds = node_kinds(grid.status_at_node, grid.shape)
    expected = np.array(
        [
            [CLOSED, OPEN, OPEN, OPEN, OPEN],
            [CLOSED, CORE, CLOSED, CORE, OPEN],
            [CLOSED, CORE, CORE, CORE, OPEN],
            [OPEN, OPEN, OPEN, OPEN, OPEN],  # top edge set last: corners included
        ]
    )
    assert kinds.shape == (4, 5)
    np.testing.assert_array_equal(kinds, expected)


def test_looped_twins_both_directions():
    """Landlab loops column 0 <-> column ncols-2, ncols-1 <-> 1 (rows likewise).

    5 x 6 grid: period 4 columns and 3 rows. Written out by hand for the
    non-corner ghosts of the left column: (r, 0) -> (r, 4); right column:
    (r, 5) -> (r, 1); bottom row (0, c) -> (3, c); top row (4, c) -> (1, c);
    corner (0, 0) -> (3, 4).
    """
    grid = RasterModelGrid((5, 6))
    grid.set_looped_boundaries(True, True)
    kinds = node_kinds(grid.status_at_node, grid.shape)
    assert (kinds[0, :] == GHOST).all() and (kinds[:, 0] == GHOST).all()
    ghost, twin = looped_twins(kinds)
    pairs = {int(g): int(t) for g, t in zip(ghost, twin, strict=True)}
    ncols = 6

    def flat(r, c):
        return r * ncols + c

    for r in (1, 2, 3):
        assert pairs[flat(r, 0)] == flat(r, 4)
        assert pairs[flat(r, 5)] == flat(r, 1)
    for c in (1, 2, 3, 4):
        assert pairs[flat(0, c)] == flat(3, c)
        assert pairs[flat(4, c)] == flat(1, c)
    assert pairs[flat(0, 0)] == flat(3, 4)
    assert pairs[flat(4, 5)] == flat(1, 1)
    assert len(pairs) == 2 * 6 + 2 * 3
    assert (kinds.reshape(-1)[twin] == CORE).all()


def test_looped_twins_sides_only():
    """Only the sides looped: every ghost is in column 0 or ncols-1, twin across."""
    grid = RasterModelGrid((4, 5))
    grid.set_looped_boundaries(False, True)
    kinds = node_kinds(grid.status_at_node, grid.shape)
    ghost, twin = looped_twins(kinds)
    assert ghost.size > 0
    for g, t in zip(ghost, twin, strict=True):
        rg, cg = divmod(int(g), 5)
        rt, ct = divmod(int(t), 5)
        assert rg == rt
        assert (cg, ct) in ((0, 3), (4, 1))
        assert kinds[rt, ct] == CORE
