"""The SSP-RK2 stepper on plain arrays, without a Landlab grid; the seams it
offers (sources, backends) and that the component is a thin face over it."""

import numpy as np
import pytest
from landlab import RasterModelGrid

from landlab_coulomb import CoulombMixtureFlow
from landlab_coulomb.backends import get_backend
from landlab_coulomb.backends.numba_cpu import NumbaCPU
from landlab_coulomb.parameters import (
    DENOMINATOR_FLOOR,
    Parameters,
    lateral_stress_materials,
)
from landlab_coulomb.physics.basal_rheology import COULOMB
from landlab_coulomb.raster.neighbours import CLOSED, CORE
from landlab_coulomb.state import Sources
from landlab_coulomb.stepper import SSPRK2Stepper

SHAPE = (12, 16)
SPACING = 1.0
G = 9.80665


def _arrays():
    """A 2 m block on a gently tilted bed inside walls, as plain arrays."""
    kinds = np.full(SHAPE, CORE, dtype=np.int8)
    kinds[0, :] = kinds[-1, :] = kinds[:, 0] = kinds[:, -1] = CLOSED
    rows, cols = np.indices(SHAPE)
    bed = 0.1 * cols.astype(float)
    thickness = np.where((abs(rows - 5.5) < 2) & (abs(cols - 9.5) < 3), 2.0, 0.0)
    thickness[kinds != CORE] = 0.0
    return kinds, bed, thickness


def _stepper(kinds, earth_pressure, backend="numba-cpu"):
    tan_bed = np.full(SHAPE, np.tan(np.radians(10.0)))
    tan_int = np.full(SHAPE, np.tan(np.radians(30.0)))
    parameters = Parameters(
        order=2, curvature=True, pressure_mode=True, first_term=False,
        density=2000.0, gravity=G, dry_thickness=1e-6, dx=SPACING, dy=SPACING,
        diffusivity=0.0, drag_coefficient=0.0, viscosity=0.0,
        denominator_floor=DENOMINATOR_FLOOR, rheology=COULOMB,
    )  # fmt: skip
    materials = lateral_stress_materials(tan_bed, tan_int, earth_pressure == "coulomb")
    return SSPRK2Stepper(
        kinds, parameters, materials, 0.45, earth_pressure == "coulomb", backend
    )


def _run_arrays(earth_pressure, duration, backend="numba-cpu", sources=None):
    kinds, bed, thickness = _arrays()
    stepper = _stepper(kinds, earth_pressure, backend)
    u, v = np.zeros(SHAPE), np.zeros(SHAPE)
    stepper.bind(bed, thickness, u, v, np.zeros(SHAPE), np.zeros(SHAPE))
    if sources is not None:
        stepper.set_sources(sources)
    stepper.find_wet_box()
    elapsed, _ = stepper.advance(duration, stop_at_rest=False)
    return stepper, thickness, u, v, elapsed


@pytest.mark.parametrize("earth_pressure", ["coulomb", "hydrostatic"])
def test_stepper_on_arrays_matches_the_component_bit_for_bit(earth_pressure):
    """The stepper alone, on arrays, gives the component's answer bit for bit:
    the component adds fields and checks, nothing to the numerics."""
    stepper, thickness, u, v, elapsed = _run_arrays(earth_pressure, 1.0)
    kinds, bed, h0 = _arrays()
    grid = RasterModelGrid(SHAPE, xy_spacing=SPACING)
    grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.add_field("topographic__elevation", bed.reshape(-1), at="node")
    grid.add_field("mass_flow__thickness", h0.reshape(-1), at="node")
    flow = CoulombMixtureFlow(
        grid, bed_friction_angle=10.0, internal_friction_angle=30.0,
        earth_pressure=earth_pressure, fluid_viscosity=0.0,
    )  # fmt: skip
    flow.run_one_step(1.0)
    assert elapsed == 1.0 and flow.time == stepper.time
    assert stepper.substeps == flow.substep_count > 5
    for name, array in (
        ("mass_flow__thickness", thickness),
        ("mass_flow__x_velocity", u),
        ("mass_flow__y_velocity", v),
    ):
        assert np.array_equal(grid.at_node[name], array.reshape(-1)), name
    # The block moved, and the volume is that of the release to round-off.
    assert np.abs(u).max() > 0.1
    assert abs(thickness.sum() - h0.sum()) <= 1e-12 * h0.sum()


def test_stepper_time_accounting_lands_on_the_duration():
    """Sub-steps add up to the asked duration exactly, whatever the CFL step."""
    stepper, *_, elapsed = _run_arrays("hydrostatic", 0.37)
    assert elapsed == 0.37 and stepper.time == 0.37
    again, _ = stepper.advance(0.0, stop_at_rest=False)
    assert again == 0.0 and stepper.time == 0.37


def test_source_hook_off_changes_nothing_and_on_adds_exact_mass():
    """An inactive source hook is bit for bit no hook; an active one with a
    uniform mass rate on the core adds exactly rate x area x time, and zero
    rates give the same numbers as no hook (to the sign of zero)."""
    _, plain, u_plain, _, _ = _run_arrays("coulomb", 0.5)
    empty = np.zeros(SHAPE)
    kinds, _, h0 = _arrays()
    off = Sources(False, empty + 1.0, empty, empty, np.zeros((0, *SHAPE)))
    _, h_off, u_off, _, _ = _run_arrays("coulomb", 0.5, sources=off)
    assert np.array_equal(h_off, plain) and np.array_equal(u_off, u_plain)
    zero = Sources(True, empty, empty, empty, np.zeros((2, *SHAPE)))
    _, h_zero, u_zero, _, _ = _run_arrays("coulomb", 0.5, sources=zero)
    assert np.array_equal(h_zero, plain) and np.array_equal(u_zero, u_plain)
    rate = 1e-3
    on = Sources(
        True, np.where(kinds == CORE, rate, 0.0), empty, empty,
        np.zeros((2, *SHAPE)),
    )  # fmt: skip
    stepper, h_on, *_ = _run_arrays("coulomb", 0.5, sources=on)
    added = rate * 0.5 * np.count_nonzero(kinds == CORE) * SPACING**2
    assert h_on.sum() - h0.sum() == pytest.approx(added, rel=1e-12)


def test_backend_seam_is_used():
    """The stepper reaches the kernels only through its backend: a backend that
    wraps the reference one sees every call, and gives the same answer."""

    class Counting(NumbaCPU):
        calls = 0

        def internal_stresses(self, *args):
            Counting.calls += 1
            return super().internal_stresses(*args)

    _, reference, *_ = _run_arrays("coulomb", 0.3)
    stepper, counted, *_ = _run_arrays("coulomb", 0.3, backend=Counting())
    assert np.array_equal(counted, reference)
    # Two stages per sub-step (more if a stage is redone).
    assert Counting.calls >= 2 * stepper.substeps > 0


def test_unknown_backend_is_refused():
    with pytest.raises(ValueError, match="backend"):
        get_backend("fortran")
