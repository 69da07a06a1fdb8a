"""Write ``docs/api.md``, the API reference, from the package's docstrings.

Run from the repository root: ``python docs/build_api.py``. The test suite checks
that the committed ``docs/api.md`` is what this script writes.

A small generator, not Sphinx: the docstrings are numpydoc text that reads well
as it is, and this keeps the docs build free of extra dependencies.
"""

import importlib
import inspect
import sys
from pathlib import Path

MODULES = (
    "landlab_coulomb.coulomb_mixture_flow",
    "landlab_coulomb.analytic",
    "landlab_coulomb.scaling",
    "landlab_coulomb.scenes",
    "landlab_coulomb.source_area_screener",
    "landlab_coulomb.scoring",
    "landlab_coulomb.landscape",
    "landlab_coulomb.cli",
    "landlab_coulomb.stepper",
    "landlab_coulomb.backends",
)
OUTPUT = Path(__file__).resolve().parent / "api.md"


def _public(module):
    """Public classes and functions defined in ``module``, in source order."""
    members = []
    for name, value in vars(module).items():
        if (
            name.startswith("_")
            or getattr(value, "__module__", None) != module.__name__
        ):
            continue
        if inspect.isclass(value) or inspect.isfunction(value):
            members.append((inspect.getsourcelines(value)[1], name, value))
    return [(name, value) for _, name, value in sorted(members)]


def _entry(title, obj, level):
    try:
        signature = str(inspect.signature(obj))
    except (TypeError, ValueError):
        signature = ""
    doc = inspect.getdoc(obj) or "(no docstring)"
    return f"{'#' * level} `{title}{signature}`\n\n```text\n{doc}\n```\n"


def _class_members(cls):
    parts = []
    for name, value in vars(cls).items():
        if name.startswith("_"):
            continue
        if isinstance(value, property):
            doc = inspect.getdoc(value) or ""
            parts.append(f"#### `{cls.__name__}.{name}` (property)\n\n{doc}\n")
        elif inspect.isfunction(value):
            parts.append(_entry(f"{cls.__name__}.{name}", value, 4))
    return parts


def build():
    lines = [
        "# API reference",
        "",
        "Generated from the docstrings by `python docs/build_api.py`; do not edit.",
        "",
    ]
    for module_name in MODULES:
        module = importlib.import_module(module_name)
        lines.append(f"## `{module_name}`\n")
        summary = (inspect.getdoc(module) or "").split("\n\n")[0]
        lines.append(f"{summary}\n")
        for name, value in _public(module):
            lines.append(_entry(name, value, 3))
            if inspect.isclass(value):
                lines.extend(_class_members(value))
    return "\n".join(lines).rstrip() + "\n"


def main(argv=None):
    text = build()
    OUTPUT.write_text(text)
    print(f"wrote {OUTPUT} ({len(text.splitlines())} lines)")


if __name__ == "__main__":
    sys.exit(main())
