"""Steep terrain against exact solutions: Savage–Hutter caps and Mangeney dam
breaks at several slopes and cell sizes.

- Savage–Hutter parabolic cap (L0 = 50 m, H0 = 5 m, on a looped one-row strip
  along the fall line): L from the second moment and the centroid at 8 s,
  relative to the closed form with K = k_act of (24) (Coulomb closure) or 1
  (hydrostatic), at 2, 1 and 0.5 m cells along the slope.
- The frictionless cap on a 90 m band whose fall line is at 0 and 30 degrees
  to the grid (``landlab_coulomb.scenes.savage_hutter_band``), Coulomb
  closure: L and centroid of its +-4 m middle strip, at 2 and 1 m cells
  (2D, so 0.5 m is left out: it would take hours).
- Mangeney et al. (2000) dam break (h0 = 20 m, 10 s; 4 m and 15 s at 10°),
  hydrostatic closure: L1 of the bed-normal thickness over the fan, at 2, 1 and
  0.5 m cells.

The scenes are the tests' own (``tests/test_steep_terrain.py::cap_on_strip``
and ``cap_on_band``, ``tests/test_verification_exact.py::_mangeney_l1``). Writes
``benchmarks/results/steep_terrain.json`` and ``.png``.

Run: ``NUMBA_NUM_THREADS=1 python benchmarks/steep_terrain.py [--quick]``
(``--quick``: 1 m cells only).
"""

import argparse
import json
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from test_steep_terrain import (  # noqa: E402
    _cap_errors,
    _relative_to_cap,
    cap_on_band,
)
from test_verification_exact import _mangeney_l1  # noqa: E402

CAPS = [
    (20.0, 12.0, 30.0, "coulomb"),
    (35.0, 0.0, 30.0, "coulomb"),
    (45.0, 0.0, 30.0, "coulomb"),
    (35.0, 20.0, 35.0, "coulomb"),
    (35.0, 20.0, 35.0, "hydrostatic"),
    (20.0, 12.0, 30.0, "hydrostatic"),
]
BANDS = [(35.0, 0.0, 30.0, "coulomb"), (45.0, 0.0, 30.0, "coulomb")]
AZIMUTHS = (0.0, 30.0)
DAM_BREAKS = [
    (10.0, 5.0, 4.0, 15.0),
    (30.0, 0.0, 20.0, 10.0),
    (30.0, 20.0, 20.0, 10.0),
    (35.0, 20.0, 20.0, 10.0),
]


def _errors_over(row, label, spacings, errors_at):
    """Fill ``row`` with ``errors_at(spacing)`` = (L, centroid) relative errors
    at each spacing, printing each with its time."""
    row.update(length_error=[], centroid_error=[])
    for spacing in spacings:
        start = time.perf_counter()
        length, centroid = errors_at(spacing)
        row["length_error"].append(length)
        row["centroid_error"].append(centroid)
        print(
            f"{label}, {spacing:g} m: L {100 * length:+.2f} %, centroid "
            f"{100 * centroid:+.2f} % ({time.perf_counter() - start:.0f} s)",
            flush=True,
        )
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    options = parser.parse_args()
    spacings = (1.0,) if options.quick else (2.0, 1.0, 0.5)
    band_spacings = (1.0,) if options.quick else (2.0, 1.0)
    record = {"spacings_m": spacings, "caps": [], "dam_breaks": []}
    record.update(band_spacings_m=band_spacings, bands=[])
    for case in CAPS:
        row = dict(slope=case[0], bed_friction=case[1], internal_friction=case[2],
                   closure=case[3])  # fmt: skip
        label = f"cap {case[0]:g}/{case[1]:g}/{case[2]:g} {case[3]}"
        record["caps"].append(
            _errors_over(row, label, spacings, lambda dx, c=case: _cap_errors(*c, dx))
        )
    for case in BANDS:
        for azimuth in AZIMUTHS:
            row = dict(slope=case[0], bed_friction=case[1], internal_friction=case[2],
                       closure=case[3], azimuth=azimuth)  # fmt: skip
            label = (
                f"band {case[0]:g}/{case[1]:g}/{case[2]:g} {case[3]}, "
                f"azimuth {azimuth:g}"
            )

            def band_errors(spacing, case=case, azimuth=azimuth):
                band = cap_on_band(*case, azimuth, spacing=spacing)
                return _relative_to_cap(*band, *case)

            record["bands"].append(_errors_over(row, label, band_spacings, band_errors))
    for theta, delta, h0, t_end in DAM_BREAKS:
        row = dict(slope=theta, bed_friction=delta, thickness=h0, time=t_end, l1=[])
        for spacing in spacings:
            l1 = _mangeney_l1(theta, delta, h0, t_end, spacing)[0]
            row["l1"].append(l1)
            print(f"dam break {theta:g}/{delta:g}, {spacing:g} m: L1 {100 * l1:.2f} %")
        record["dam_breaks"].append(row)

    suffix = "_quick" if options.quick else ""
    out = ROOT / "benchmarks" / "results" / f"steep_terrain{suffix}"
    out.with_suffix(".json").write_text(json.dumps(record, indent=2) + "\n")
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for row in record["caps"]:
        label = (
            f"cap {row['slope']:g}/{row['bed_friction']:g}/"
            f"{row['internal_friction']:g} {row['closure']}"
        )
        left.plot(spacings, [100 * e for e in row["length_error"]], "o-", label=label)
    for row in record["bands"]:
        label = f"band {row['slope']:g}/0/30, azimuth {row['azimuth']:g}"
        errors = [100 * e for e in row["length_error"]]
        left.plot(band_spacings, errors, "s--", label=label)
    for row in record["dam_breaks"]:
        label = f"Mangeney {row['slope']:g}/{row['bed_friction']:g}"
        right.plot(spacings, [100 * e for e in row["l1"]], "o-", label=label)
    left.axhline(0.0, color="k", lw=0.5)
    left.set(
        xscale="log", xlabel="cell along the slope (m)", ylabel="L error at 8 s (%)"
    )
    right.set(xscale="log", xlabel="cell along the slope (m)", ylabel="L1 of h (%)")
    for axes in (left, right):
        axes.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(out.with_suffix(".png"), dpi=120)


if __name__ == "__main__":
    main()
