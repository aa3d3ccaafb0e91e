"""The exact versions of the packages that produce a result: one list for `plectrum
--version`, the report's provenance table and the benchmarks' machine line.

Read from the installed distributions' metadata (no package is imported), so asking costs
milliseconds; a package that is not installed is left out (heyoka outside the bench lock).
"""

from __future__ import annotations

import platform
from importlib import metadata

__all__ = ["PACKAGES", "version_line", "versions"]

# the numerics (numpy, scipy, numba and its llvmlite), the workflow, the benchmarks' peer
# (heyoka, when installed) and the tables' and figures' libraries
PACKAGES = ("numpy", "scipy", "numba", "llvmlite", "snakemake", "heyoka", "pandas",
            "pyarrow", "matplotlib")


def versions(packages=PACKAGES) -> dict[str, str]:
    """The installed version of each package, in the order given.

    Parameters
    ----------
    packages : sequence of str, default PACKAGES
        Distribution names [ND].

    Returns
    -------
    dict of str to str
        ``python`` first, then each installed package's version [ND]; a package that is not
        installed is absent.
    """
    found = {"python": platform.python_version()}
    for name in packages:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return found


def version_line(packages=PACKAGES) -> str:
    """`versions` as one line: ``python 3.11.7, numpy 2.4.6, ...``.

    Parameters
    ----------
    packages : sequence of str, default PACKAGES
        Distribution names [ND].

    Returns
    -------
    str
        ``name version`` pairs joined by commas [ND].
    """
    return ", ".join(f"{name} {ver}" for name, ver in versions(packages).items())
