"""The row spans of a sub-step change no result: a diagonal flow with every
term on gives, to the bit, what it gives when every kernel works on the whole
region (the plain reference path, ``docs/decisions/wet-row-spans.md``)."""

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow


def _diagonal_flow(earth_pressure, whole_region):
    grid = RasterModelGrid((40, 40), xy_spacing=2.0)
    x, y = grid.x_of_node, grid.y_of_node
    along, across = (x + y) / np.sqrt(2.0), (y - x) / np.sqrt(2.0)
    bed = -0.9 * along + 1.2 * np.abs(across) + 0.05 * np.sin(x / 3.0)
    r = np.hypot(x - 12.0, y - 12.0)
    grid.add_field("topographic__elevation", bed, at="node")
    grid.add_field(
        "mass_flow__thickness", np.where(r < 5.0, 2.0 - r / 2.5, 0.0), at="node"
    )
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=10.0, earth_pressure=earth_pressure,
        pore_pressure_ratio=0.4, hydraulic_diffusivity=1e-3, fluid_viscosity=0.05,
    )  # fmt: skip
    stepper = flow._stepper
    if whole_region:

        def every_column():
            stepper.spans[:] = stepper.all_columns
            stepper.grown_spans[:] = stepper.all_columns

        stepper.find_spans = every_column
        every_column()
    for _ in range(6):
        flow.run_one_step(1.0)
    return grid, flow


@pytest.mark.parametrize("earth_pressure", ["coulomb", "hydrostatic"])
def test_row_spans_change_nothing(earth_pressure):
    grid, flow = _diagonal_flow(earth_pressure, whole_region=False)
    reference, reference_flow = _diagonal_flow(earth_pressure, whole_region=True)
    # The spans do leave out part of the box: the test sees the difference.
    stepper = flow._stepper
    r0, r1, c0, c1 = stepper.region()
    held = np.clip(stepper.spans[r0:r1, 1] - stepper.spans[r0:r1, 0], 0, None)
    assert held.sum() < 0.6 * (r1 - r0) * (c1 - c0)
    assert flow.substep_count == reference_flow.substep_count > 50
    for name in grid.at_node:
        assert np.array_equal(
            grid.at_node[name], reference.at_node[name], equal_nan=True
        ), name
