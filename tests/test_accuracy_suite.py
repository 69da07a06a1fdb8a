"""The accuracy-against-cost suite (``benchmarks/accuracy_suite.py``): its
errors fall with refinement, its Pareto fronts are consistent, and its record
has what ``docs/speed_and_accuracy.md`` reads.

The quick suite is run once for the module (about 30 CPU s warm on one
thread). The observed orders quoted below are the quick suite's, order 2 at
CFL 0.45, between its two resolutions (2026-12-18); the floors sit under them
with room for other machines' round-off, not for a worse scheme.
"""

import json
import math
from pathlib import Path

import numba
import pytest
from accuracy_suite import CASES, run_suite

# Order 1 on the demo's coarse cells warns; the suite measures it on purpose.
pytestmark = pytest.mark.filterwarnings("ignore:order=1:UserWarning")

RESULTS = Path(__file__).resolve().parents[1] / "benchmarks" / "results"

#: Case -> (observed order, asserted floor) of the reference setting.
ORDER_FLOORS = {
    "mangeney30": (0.87, 0.6),  # L1 0.93 % -> 0.50 % at 2 -> 1 m
    "mangeney35": (0.84, 0.6),  # 0.96 % -> 0.53 %
    "ritter": (0.94, 0.8),  # 1.40 % -> 0.73 % at 0.5 -> 0.25 m
    # The Coulomb cap's error is mostly the closure's difference from
    # Savage-Hutter's, which refinement barely changes: 1.27 % -> 1.10 %
    # (gentle), 1.55 % -> 1.38 % (steep).
    "cap_gentle": (0.21, 0.1),
    "cap_steep": (0.17, 0.1),
    "channel": (1.69, 1.2),  # 1.45 % -> 0.45 % at 10 -> 20 cells across
    "bowl": (1.63, 1.3),  # 0.160 -> 0.052 at 25^2 -> 50^2
    "column": (1.36, 0.8),  # 12.4 % -> 4.8 % against L0/32
    "demo": (1.17, 0.5),  # 8.2 % -> 3.6 % at 80 -> 40 m against 20 m
}
#: Cases exact to round-off in the reference setting at every resolution.
ROUND_OFF = ("slab", "drainage")
#: Where order 1 must be worse than order 2 at the finer quick resolution.
ORDER_ONE_WORSE = ("mangeney30", "mangeney35", "ritter", "channel", "bowl", "demo")


@pytest.fixture(scope="module")
def quick():
    """The quick suite's record, through a JSON round trip as the docs read
    it, on one numba thread as the benchmark runs it."""
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        return json.loads(json.dumps(run_suite(quick=True)))
    finally:
        numba.set_num_threads(threads)


def _case(record, name):
    return next(c for c in record["cases"] if c["name"] == name)


def _errors(case, variant):
    return [
        p["error"]
        for r in case["resolutions"]
        for p in case["points"]
        if p["resolution"] == r and p["variant"] == variant
    ]


def test_every_case_is_run(quick):
    assert [c["name"] for c in quick["cases"]] == [c.name for c in CASES]
    assert set(ORDER_FLOORS) | set(ROUND_OFF) == {c.name for c in CASES}


@pytest.mark.parametrize("name", sorted(ORDER_FLOORS))
def test_error_falls_with_refinement_at_order_2(quick, name):
    """Each step of refinement lowers the error of the reference setting at
    an observed order above the case's floor."""
    case = _case(quick, name)
    orders = case["observed_orders"]["order 2"]
    observed, floor = ORDER_FLOORS[name]
    assert all(order is not None and order > floor for order in orders), orders
    assert orders[-1] == pytest.approx(observed, abs=0.5)
    errors = _errors(case, "order 2")
    assert errors == sorted(errors, reverse=True)


@pytest.mark.parametrize("name", ROUND_OFF)
def test_round_off_cases_stay_exact(quick, name):
    """The hydrostatic slab of (46) and the series drainage of (63) are exact
    at every resolution (measured <= 5.3e-13 and 9.3e-17); their other
    setting is not: the Coulomb closure slows the finite slab's centre by
    about 1 % (its transverse shear carries the edges' difference inward;
    docs/speed_and_accuracy.md section 4), and the
    first-term approximation of (63) is 6.7-10.8 % of kappa off."""
    case = _case(quick, name)
    assert max(_errors(case, "order 2")) < 1e-12
    other = {"slab": "coulomb", "drainage": "first term"}[name]
    assert min(_errors(case, other)) > 1e-3


@pytest.mark.parametrize("name", ORDER_ONE_WORSE)
def test_order_one_is_less_accurate(quick, name):
    case = _case(quick, name)
    assert _errors(case, "order 1")[-1] > 1.5 * _errors(case, "order 2")[-1]


def _dominates(q, p):
    return (
        q["cpu_time"] <= p["cpu_time"]
        and q["error"] <= p["error"]
        and (q["cpu_time"] < p["cpu_time"] or q["error"] < p["error"])
    )


@pytest.mark.parametrize("name", [c.name for c in CASES])
def test_pareto_front_is_consistent(quick, name):
    """The front is non-empty, nothing dominates a point on it, and every
    point off it is dominated by one on it."""
    points = _case(quick, name)["points"]
    front = [p for p in points if p["pareto"]]
    assert front
    for p in front:
        assert not any(_dominates(q, p) for q in points)
    for p in points:
        if not p["pareto"]:
            assert any(_dominates(q, p) for q in front)
    assert len(_case(quick, name)["pareto_front"]) == len(front)


POINT_FIELDS = {"resolution", "variant", "order", "cfl", "options", "error",
                "cpu_time", "wall_time", "substeps", "pareto"}  # fmt: skip
CASE_FIELDS = ("name", "title", "error_norm", "resolution_name", "resolutions",
               "points", "observed_orders", "pareto_front")  # fmt: skip
DEMO_FIELDS = {"runout", "footprint_overlap", "max_speed", "time_to_rest"}


def _check_record(record):
    for key in ("command", "date", "machine", "numba_threads", "repeats",
                "cases", "references", "demo_answer", "total_cpu_time"):  # fmt: skip
        assert key in record, key
    assert record["numba_threads"] == 1
    for case in record["cases"]:
        for key in CASE_FIELDS:
            assert key in case, (case.get("name"), key)
        for point in case["points"]:
            assert POINT_FIELDS <= point.keys(), case["name"]
            assert math.isfinite(point["error"]) and point["cpu_time"] > 0.0
    demo = _case(record, "demo")
    assert all(DEMO_FIELDS <= p.keys() for p in demo["points"])
    assert DEMO_FIELDS <= demo["reference"].keys()
    answer = record["demo_answer"]
    for key in ("tolerance", "spacing", "at_spacing", "cheapest", "reference"):
        assert key in answer
    labels = [r["label"] for r in record["references"]]
    assert any("D-Claw" in label for label in labels)


def test_record_has_the_fields_the_docs_use(quick):
    _check_record(quick)
    overlaps = [p["footprint_overlap"] for p in _case(quick, "demo")["points"]]
    assert all(0.0 <= o <= 1.0 for o in overlaps)


def test_committed_record_has_the_fields_the_docs_use():
    """The full run's JSON, from which the docs' tables are copied."""
    path = RESULTS / "accuracy_suite.json"
    if not path.is_file():
        pytest.skip("benchmarks/results/accuracy_suite.json not written yet")
    record = json.loads(path.read_text())
    assert not record["quick"]
    _check_record(record)
