"""The public API's docstrings are numpydoc with units (docs/architecture.md, "Docstrings"):
every name in ``__all__`` of the documented modules that is a function or a class has a
summary line, a Parameters section (a class: Parameters or Attributes) naming every argument
of its signature, each with a type and a unit in square brackets ([ND] for counts, flags, names
and objects), and a Returns section (a function) whose entries carry units too. The API
reference of the docs site is generated from these docstrings (mkdocs.yml)."""

from __future__ import annotations

import importlib
import inspect
import re

import pytest
from numpydoc.docscrape import ClassDoc, FunctionDoc

import plectrum

# the modules whose __all__ is the documented API (docs/reference/): every module of the
# package with a non-empty __all__ (test_every_module_with_an_api_is_documented)
DOCUMENTED = [
    "plectrum", "plectrum.batch", "plectrum.circuits", "plectrum.cli", "plectrum.design",
    "plectrum.design.circuit_study", "plectrum.design.devices", "plectrum.design.maps",
    "plectrum.design.modes_study", "plectrum.presentation.modes_plots",
    "plectrum.presentation.modes_report",
    "plectrum.design.optimum", "plectrum.design.sensitivity", "plectrum.environment",
    "plectrum.kernels.circuit",
    "plectrum.kernels.closedform", "plectrum.kernels.columns", "plectrum.kernels.contact",
    "plectrum.kernels.engine", "plectrum.kernels.exact", "plectrum.kernels.exact_circuit",
    "plectrum.kernels.mdtm", "plectrum.kernels.metrics", "plectrum.kernels.model",
    "plectrum.kernels.pade", "plectrum.kernels.passes", "plectrum.kernels.rk",
    "plectrum.kernels.roots", "plectrum.kernels.steppers", "plectrum.kernels.taylor",
    "plectrum.kernels.trajectory", "plectrum.kernels.workspace", "plectrum.lazy",
    "plectrum.modes", "plectrum.options", "plectrum.parameters", "plectrum.physical",
    "plectrum.physical.beam", "plectrum.physical.files", "plectrum.physical.harvester",
    "plectrum.physical.scales", "plectrum.physical.si",
    "plectrum.presentation.analysis", "plectrum.presentation.circuit_plots",
    "plectrum.presentation.circuit_report", "plectrum.presentation.design_plots",
    "plectrum.presentation.design_report", "plectrum.presentation.numbers",
    "plectrum.presentation.plotting", "plectrum.presentation.report",
    "plectrum.presentation.scorecard", "plectrum.replication.accuracy",
    "plectrum.replication.errata", "plectrum.results", "plectrum.simulate", "plectrum.tables",
    "plectrum.validation", "plectrum.vocabulary", "plectrum.warmup"]
UNIT = re.compile(r"\[[^\]]+\]")


def _public(module_name):
    module = importlib.import_module(module_name)
    for name in module.__all__:
        obj = getattr(module, name)
        if module_name != "plectrum" and getattr(obj, "__module__", "") != module_name:
            continue  # a re-export, documented at its own home (the package's API is all
            # re-exports, so it is walked whole)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            if inspect.isclass(obj) and issubclass(obj, BaseException):
                continue  # exceptions: a summary is their documentation
            yield f"{module_name}.{name}", obj


API = [item for m in DOCUMENTED for item in _public(m)]


def _arguments(obj):
    target = obj.__init__ if inspect.isclass(obj) else obj
    sig = inspect.signature(target)
    return [p.name for p in sig.parameters.values()
            if p.name not in ("self", "cls") and p.kind not in (p.VAR_POSITIONAL,
                                                                 p.VAR_KEYWORD)]


@pytest.mark.parametrize("name,obj", API, ids=[n for n, _ in API])
def test_public_api_has_numpydoc_with_units(name, obj):
    doc = ClassDoc(obj) if inspect.isclass(obj) else FunctionDoc(obj)
    assert doc["Summary"], f"{name}: no summary line"
    documented = {}
    entries = doc["Parameters"] + doc["Other Parameters"]
    if inspect.isclass(obj):  # a result or parameter record: its fields are its attributes
        entries = entries + doc["Attributes"]
    for p in entries:
        for n in p.name.split(","):
            documented[n.strip().lstrip("*")] = p
    missing = [a for a in _arguments(obj) if a not in documented]
    assert not missing, f"{name}: arguments not in its Parameters section: {missing}"
    for n, p in documented.items():
        assert p.type or p.name.startswith("*"), f"{name}: parameter {n} has no type"
        assert UNIT.search(" ".join(p.desc) + " " + p.type), \
            f"{name}: parameter {n} states no unit ([...])"
    if inspect.isfunction(obj):
        assert doc["Returns"] or doc["Yields"], f"{name}: no Returns section"
        for r in doc["Returns"]:
            assert UNIT.search(" ".join(r.desc) + " " + r.type), \
                f"{name}: a return value states no unit ([...])"


def test_every_module_with_an_api_is_documented():
    """A module of the package with a non-empty __all__ is public API: it is walked here."""
    import pkgutil

    public = {m.name for m in pkgutil.walk_packages(plectrum.__path__, "plectrum.")
              if getattr(importlib.import_module(m.name), "__all__", None)}
    assert public <= set(DOCUMENTED), sorted(public - set(DOCUMENTED))


def test_the_documented_modules_are_the_reference_pages():
    """Each documented module that defines API of its own (not only re-exports) has its
    page in the site's API reference."""
    from pathlib import Path

    pages = " ".join(p.read_text() for p in
                     (Path(__file__).resolve().parents[1] / "docs/reference").glob("*.md"))
    own = {name.rsplit(".", 1)[0] for name, _ in API}
    for m in DOCUMENTED[1:]:
        if m in own:
            assert f"::: {m}" in pages, m
    assert len(API) >= 100 and plectrum.single_pluck in [o for _, o in API]
