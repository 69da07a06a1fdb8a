"""The notebooks in notebooks/ are stored without outputs and run without errors.

Each notebook is executed top to bottom with nbclient in a fresh ``python3``
kernel (the kernel spec that ipykernel provides; jupyter_client launches it with
the interpreter running the tests). Measured on the shared 2-core machine, one
numba thread: quickstart about 5 s, coulomb_mixture_theory about 11 s, kernel
start-up and numba compilation included, so neither is marked slow.
"""

from pathlib import Path

import pytest

from landlab_coulomb.scenes import find_data_dir

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

NOTEBOOK_DIR = Path(__file__).resolve().parent.parent / "notebooks"
NOTEBOOKS = [
    "quickstart.ipynb",
    "coulomb_mixture_theory.ipynb",
    "landscape_with_debris_flows.ipynb",
    "msh2021_real_event.ipynb",
]
#: Notebooks that read the bundled data folder (skipped where it is absent,
#: like the tests of the scene).
NEEDS_DATA = {"msh2021_real_event.ipynb"}
CELL_TIMEOUT = 300  # s per cell


def _read(name):
    path = NOTEBOOK_DIR / name
    assert path.is_file(), f"missing notebook {path}"
    return nbformat.read(path, as_version=4)


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_is_stored_without_outputs(name):
    nb = _read(name)
    nbformat.validate(nb)
    code_cells = [cell for cell in nb.cells if cell.cell_type == "code"]
    assert code_cells, "no code cells"
    for i, cell in enumerate(code_cells):
        assert cell.get("outputs") == [], f"code cell {i} has stored outputs"
        assert cell.get("execution_count") is None, f"code cell {i} has a count"


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_runs_without_errors(name):
    if name in NEEDS_DATA:
        try:
            find_data_dir()
        except FileNotFoundError as error:
            pytest.skip(f"data folder not available: {error}")
    nb = _read(name)
    client = nbclient.NotebookClient(
        nb,
        timeout=CELL_TIMEOUT,
        kernel_name="python3",
        allow_errors=False,
        resources={"metadata": {"path": str(NOTEBOOK_DIR)}},
    )
    client.execute()  # raises CellExecutionError on the first failing cell
    errors = [
        (i, out.get("ename"), out.get("evalue"))
        for i, cell in enumerate(nb.cells)
        if cell.cell_type == "code"
        for out in cell.get("outputs", [])
        if out.get("output_type") == "error"
    ]
    assert not errors, errors
    # every code cell ran
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            assert cell.get("execution_count") is not None, f"cell {i} did not run"
