"""Submodules that load on first attribute access (PEP 562), for the package and its layer
folders: ``import plectrum`` and ``plectrum --help`` stay free of numba and pandas until a
module that needs them is used."""

from __future__ import annotations

import importlib
from pathlib import Path

__all__ = ["submodule_getattr"]


def submodule_getattr(package: str, init_file: str):
    """A module ``__getattr__`` for ``package`` (whose ``__init__.py`` is ``init_file``): an
    attribute named after a module or subpackage beside it imports and returns it.

    Parameters
    ----------
    package : str
        The package's dotted name [ND], e.g. ``__name__`` in its ``__init__.py``.
    init_file : str
        Path of its ``__init__.py`` [ND], e.g. ``__file__``.

    Returns
    -------
    callable
        ``__getattr__(name)`` [ND]: imports ``package.name`` if ``name.py`` or
        ``name/__init__.py`` sits beside ``init_file`` (names starting with ``_`` never);
        else raises AttributeError.
    """
    here = Path(init_file).parent

    def __getattr__(name):
        if not name.startswith("_") and ((here / f"{name}.py").exists()
                                         or (here / name / "__init__.py").exists()):
            return importlib.import_module(f".{name}", package)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    return __getattr__
