"""The source hook: mass, momentum and pore-pressure content added per stage.

Mass-change terms "may be appended ... with little difficulty" (the paper,
after (19)). A source (entrainment from the bed, a hydrograph inflow) fills a
:class:`~landlab_coulomb.state.Sources` with rates per unit horizontal area:
thickness (m/s), momentum (m2/s2) and scalar content ``H s`` (scalar units x
m/s); the stage adds ``dt`` times each to the conserved quantities after the
fluxes. With ``active`` False nothing is read or added, so the empty hook
costs nothing and changes no bit.
"""

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def add_mass_and_momentum(sources, r, c, dt, thickness, x_momentum, y_momentum):
    """``(H, H u, H v)`` of cell ``(r, c)`` after ``dt`` of the sources."""
    if not sources.active:
        return thickness, x_momentum, y_momentum
    return (
        thickness + dt * sources.thickness[r, c],
        x_momentum + dt * sources.x_momentum[r, c],
        y_momentum + dt * sources.y_momentum[r, c],
    )


@njit(cache=True, inline="always", error_model="numpy")
def add_scalar(sources, k, r, c, dt, content):
    """Scalar content ``H s`` of scalar ``k`` in cell ``(r, c)`` after ``dt``."""
    if not sources.active:
        return content
    return content + dt * sources.scalars[k, r, c]
