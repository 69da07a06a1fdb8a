"""The generated API reference in docs/ is up to date with the docstrings."""

import importlib.util
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_api_reference_is_current():
    spec = importlib.util.spec_from_file_location("build_api", DOCS / "build_api.py")
    build_api = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(build_api)
    assert (DOCS / "api.md").read_text() == build_api.build(), (
        "docs/api.md is stale: run `python docs/build_api.py`"
    )


def test_docs_index_links_exist():
    index = (DOCS / "index.md").read_text()
    for page in ("theory.md", "numerics.md", "scaling.md", "api.md"):
        assert page in index
        assert (DOCS / page).exists()
