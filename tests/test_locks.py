"""The locked environments (requirements/): every pin exact and hashed, every install of the
Makefile from a lock, wheels only, and `make lock-check` failing on each kind of
disagreement between pyproject.toml and the locks."""

import copy
import importlib.util
import re
from importlib import metadata
from pathlib import Path

import pytest

from plectrum import environment

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("locks", ROOT / "requirements" / "locks.py")
locks = importlib.util.module_from_spec(spec)
spec.loader.exec_module(locks)


def test_the_locks_agree_with_pyproject():
    assert locks.check() == []


@pytest.mark.parametrize("lock", list(locks.LOCKS))
def test_every_pin_is_exact_and_hashed(lock):
    text = (ROOT / "requirements" / f"{lock}.txt").read_text()
    pins, options, stray = locks.read_lock(ROOT / "requirements" / f"{lock}.txt")
    assert stray == [] and options == [f"--find-links {locks.FIND_LINKS}"]
    assert len(pins) > 50  # the whole environment, not the direct dependencies alone
    assert all(p["hashes"] for p in pins)
    # nothing but `==` pins: no range, no URL, no editable line
    for line in text.splitlines():
        if line and not line.startswith((" ", "#", "--")):
            assert re.match(r"^[A-Za-z0-9._-]+==[^ ;]+( ;.*)? \\$", line), line
    names = {p["name"] for p in pins}
    for needed in ("numpy", "scipy", "numba", "llvmlite", "snakemake", "setuptools", "pip"):
        assert needed in names, (lock, needed)
    assert ("heyoka" in names) == (lock == "bench")


def _project():
    return copy.deepcopy(locks.pyproject())


def test_lock_check_names_each_disagreement():
    project = _project()
    project["project"]["dependencies"].append("rich>=13")       # added, not locked
    problems = locks.check(project)
    assert any("lacks 'rich>=13'" in p for p in problems)
    project = _project()
    project["project"]["dependencies"] = [d for d in project["project"]["dependencies"]
                                          if not d.startswith("tqdm")]   # dropped, still locked
    assert any("holds tqdm as a direct requirement" in p for p in locks.check(project))
    project = _project()
    project["project"]["dependencies"] = [
        "numba>=999" if d.startswith("numba") else d for d in project["project"]["dependencies"]]
    assert any("outside 'numba>=999'" in p for p in locks.check(project))
    project = _project()
    project["project"]["optional-dependencies"]["newextra"] = ["six"]
    assert any("[newextra] is in no lock" in p for p in locks.check(project))
    project = _project()
    project["build-system"]["requires"].append("flit-core")
    assert any("'flit-core'" in p and "tools.in" in p for p in locks.check(project))


def test_lock_check_reads_a_broken_lock(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("--find-links wheels\nnumpy>=1 \\\n    --hash=sha256:" + "0" * 64 + "\n"
                   "scipy==1.0\n    # via plectrum (../pyproject.toml)\n")
    pins, _options, stray = locks.read_lock(bad)
    assert stray == ["numpy>=1 \\"]
    versions = {}
    problems = locks._check_lock(bad, ["scipy>=1"], versions)
    assert any("'numpy>=1 \\\\' is not a `name==version` pin" in p for p in problems)
    assert any("scipy==1.0 has no sha256 hash" in p for p in problems)


def test_every_install_in_the_makefile_is_locked():
    lines = [ln.strip() for ln in (ROOT / "Makefile").read_text().splitlines()]
    flags = next(ln for ln in lines if ln.startswith("LOCKED_INSTALL :="))
    assert "--require-hashes" in flags and "--only-binary :all:" in flags
    for line in lines:
        if "pip install" in line and not line.startswith(("#", "LOCKED_INSTALL")):
            assert "--no-deps" in line and "--no-build-isolation" in line, line
    assert "$(LOCKED_INSTALL) -r $<" in lines


def test_the_versions_are_the_installed_ones():
    found = environment.versions()
    assert list(found)[0] == "python"
    for pkg in ("numpy", "scipy", "numba", "llvmlite", "pandas"):
        assert found[pkg] == metadata.version(pkg)
    try:
        heyoka = metadata.version("heyoka")
    except metadata.PackageNotFoundError:
        assert "heyoka" not in found   # left out, never "not installed"
    else:
        assert found["heyoka"] == heyoka
    assert environment.version_line().startswith("python ")
