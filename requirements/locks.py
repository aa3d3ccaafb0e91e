"""The locked environments: what each lock holds, how `make lock` writes the locks and how
`make lock-check` checks them against pyproject.toml.

    python requirements/locks.py write    # make lock: resolve every lock anew (needs uv)
    python requirements/locks.py check    # make lock-check: fails when pyproject.toml and
                                          # the locks disagree
    python requirements/locks.py targets  # the check, and every lock on every supported
                                          # Python and platform from wheels alone (needs uv)
    python requirements/locks.py wheels   # rebuild wheels/ from the pinned sdists

Each lock pins every package `==` with its sha256 hashes, resolved by uv for every CPython
from pyproject.toml's `requires-python` on (one resolution for all of them where the
packages allow it: `--fork-strategy fewest`). The Makefile installs a lock with
`--require-hashes --only-binary :all:`, then the project with `--no-deps
--no-build-isolation` (its build backend, pyproject.toml's [build-system], is in the lock).
The smaller locks are resolved under the largest one's pins, so a package has one version in
every lock. docs/testing.md, "Locked environments", says how to update and override them.

Only this file and pyproject.toml say what is in a lock; the locks themselves are generated.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tarfile
import tempfile
import tomllib
import urllib.request
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

# lock name -> the extras of pyproject.toml it holds beside the project's own dependencies.
# The first is resolved first; the others are resolved under its pins.
LOCKS = {
    "bench": ("workflow", "test", "docs", "bench"),
    "test": ("workflow", "test", "docs"),
    "replicate": ("workflow",),
}

# Packages published only as an sdist: a wheel is built here once from the sdist whose hash
# is pinned below (deterministic: SOURCE_DATE_EPOCH, the lock's own setuptools), committed in
# wheels/, and locked by its hash, so an install never builds from source.
SDIST_ONLY = {
    # snakemake's connection_pool (MIT; pure Python; PyPI has no wheel of it)
    "connection-pool": ("0.0.3", "connection_pool-0.0.3.tar.gz",
                        "bf429e7aef65921c69b4ed48f3d48d3eac1383b05d2df91884705842d974d0dc"),
}
SOURCE_DATE_EPOCH = "1577836800"  # 2020-01-01: the built wheels' file times

# Where each lock must install from wheels alone; `make lock` checks every target (uv resolves
# the lock for it with --only-binary :all:). CPython 3.14 is not among them: snakemake's
# immutables (0.21) has no cp314 wheel yet. heyoka publishes wheels for Linux only.
PYTHONS = ("3.11", "3.12", "3.13")
_LINUX = ("x86_64-manylinux_2_28", "aarch64-manylinux_2_28")
PLATFORMS = {"bench": _LINUX,
             "test": (*_LINUX, "aarch64-apple-darwin", "x86_64-pc-windows-msvc"),
             "replicate": (*_LINUX, "aarch64-apple-darwin", "x86_64-pc-windows-msvc")}

FIND_LINKS = "wheels"  # relative: pip reads it relative to the lock file's folder


def pyproject() -> dict:
    with open(ROOT / "pyproject.toml", "rb") as fh:
        return tomllib.load(fh)


def python_min(project: dict) -> str:
    """The lowest Python the locks are resolved for: pyproject.toml's requires-python."""
    spec = project["project"]["requires-python"]
    match = re.fullmatch(r"\s*>=\s*(\d+\.\d+)\s*", spec)
    if not match:
        sys.exit(f"locks.py: requires-python must read '>=X.Y' (it reads {spec!r})")
    return match.group(1)


def canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


# --- reading a lock ---------------------------------------------------------------------------

_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;\\]+)\s*(?:;\s*([^\\]+?))?\s*\\?$")


def read_lock(path: Path) -> tuple[list[dict], list[str], list[str]]:
    """The pins of a lock (name, version, marker, hashes, via), its option lines and the lines
    that are neither (each a defect)."""
    pins, options, stray = [], [], []
    current = None
    in_via = False
    for raw in path.read_text().splitlines():
        line = raw.strip()
        if not line:
            continue
        if raw.startswith("    --hash=") and current is not None:
            current["hashes"].append(line.rstrip(" \\").split("=", 1)[1])
            continue
        if line.startswith("#"):
            text = line[1:].strip()
            if current is not None and text.startswith("via"):
                rest = text[3:].strip()
                in_via = True
                if rest:
                    current["via"].append(rest)
            elif current is not None and in_via and raw.startswith("    #   "):
                current["via"].append(text)
            continue
        in_via = False
        if line.startswith("--"):
            options.append(line)
            current = None
            continue
        match = _PIN.match(line)
        if not match:
            stray.append(line)
            current = None
            continue
        current = {"name": canonical(match.group(1)), "version": match.group(2),
                   "marker": (match.group(3) or "").strip(), "hashes": [], "via": []}
        pins.append(current)
    return pins, options, stray


def expected(project: dict, extras) -> list[str]:
    """The direct requirements of a lock: the project's dependencies, its extras' and the
    tools the Makefile runs (tools.in)."""
    reqs = list(project["project"]["dependencies"])
    for extra in extras:
        reqs += project["project"]["optional-dependencies"][extra]
    reqs += tools()
    return reqs


def tools() -> list[str]:
    return [ln.split("#", 1)[0].strip() for ln in (HERE / "tools.in").read_text().splitlines()
            if ln.split("#", 1)[0].strip()]


# --- check ------------------------------------------------------------------------------------

def check(project: dict | None = None) -> list[str]:
    """Every disagreement between pyproject.toml (or ``project``, its parsed form), tools.in,
    this file and the locks."""
    from packaging.requirements import Requirement

    project = pyproject() if project is None else project
    problems = []
    extras = project["project"].get("optional-dependencies", {})
    for extra in extras:
        if not any(extra in held for held in LOCKS.values()):
            problems.append(f"pyproject.toml's extra [{extra}] is in no lock: add it to "
                            "LOCKS in requirements/locks.py, then `make lock`")
    for held in LOCKS.values():
        for extra in held:
            if extra not in extras:
                problems.append(f"LOCKS names the extra [{extra}], which pyproject.toml "
                                "does not define")
    tool_names = {canonical(Requirement(r).name) for r in tools()}
    for req in project["build-system"]["requires"]:
        if canonical(Requirement(req).name) not in tool_names:
            problems.append(f"the build requirement {req!r} of pyproject.toml's "
                            "[build-system] is not in requirements/tools.in")
    versions: dict[tuple[str, str], tuple[str, str]] = {}
    for lock, held in LOCKS.items():
        path = HERE / f"{lock}.txt"
        if not path.exists():
            problems.append(f"requirements/{lock}.txt is missing: `make lock`")
            continue
        problems += _check_lock(path, expected(project, [e for e in held if e in extras]),
                                versions)
    wheels = {p.name for p in (HERE / FIND_LINKS).glob("*.whl")}
    wanted = {_wheel_name(name, pin[0]) for name, pin in SDIST_ONLY.items()}
    for name in sorted(wheels - wanted):
        problems.append(f"requirements/{FIND_LINKS}/{name} is not one of SDIST_ONLY's wheels")
    for name in sorted(wanted - wheels):
        problems.append(f"requirements/{FIND_LINKS}/{name} is missing: "
                        "`python requirements/locks.py wheels`")
    return problems


def _check_lock(path: Path, direct: list[str], versions: dict) -> list[str]:
    from packaging.requirements import Requirement

    where = f"requirements/{path.name}"
    pins, options, stray = read_lock(path)
    problems = [f"{where}: {line!r} is not a `name==version` pin" for line in stray]
    if options != [f"--find-links {FIND_LINKS}"]:
        problems.append(f"{where}: options {options} (a lock has one line of options, "
                        f"`--find-links {FIND_LINKS}`)")
    by_name: dict[str, list[dict]] = {}
    for pin in pins:
        by_name.setdefault(pin["name"], []).append(pin)
        if not pin["hashes"] or not all(re.fullmatch(r"sha256:[0-9a-f]{64}", h)
                                        for h in pin["hashes"]):
            problems.append(f"{where}: {pin['name']}=={pin['version']} has no sha256 hash")
        seen = versions.setdefault((pin["name"], pin["marker"]), (pin["version"], where))
        if seen[0] != pin["version"]:
            problems.append(f"{where} pins {pin['name']}=={pin['version']} where {seen[1]} "
                            f"pins {seen[0]} (the locks must agree: `make lock`)")
    wanted = set()
    for text in direct:
        req = Requirement(text)
        name = canonical(req.name)
        wanted.add(name)
        if name not in by_name:
            problems.append(f"{where} lacks {text!r}, which pyproject.toml (or tools.in) "
                            "requires: `make lock`")
            continue
        for pin in by_name[name]:
            if not req.specifier.contains(pin["version"], prereleases=True):
                problems.append(f"{where} pins {name}=={pin['version']}, outside {text!r}: "
                                "`make lock`")
    for pin in pins:
        direct_here = any(v.startswith("plectrum (") or v.startswith("-r tools.in")
                          for v in pin["via"])
        if direct_here and pin["name"] not in wanted:
            problems.append(f"{where} holds {pin['name']} as a direct requirement, which "
                            "pyproject.toml no longer asks for: `make lock`")
    for name, (version, _sdist, _sha) in SDIST_ONLY.items():
        for pin in by_name.get(name, []):
            if pin["version"] != version:
                problems.append(f"{where} pins {name}=={pin['version']}, SDIST_ONLY builds "
                                f"{version}: update SDIST_ONLY, then `locks.py wheels`")
    return problems


# --- wheels of sdist-only packages ------------------------------------------------------------

def _wheel_name(name: str, version: str) -> str:
    return f"{name.replace('-', '_')}-{version}-py3-none-any.whl"


def build_wheels(index: str = "https://files.pythonhosted.org/packages/source") -> None:
    """Build SDIST_ONLY's wheels into wheels/ from their hash-checked sdists, reproducibly."""
    out = HERE / FIND_LINKS
    out.mkdir(exist_ok=True)
    for name, (version, sdist, sha) in SDIST_ONLY.items():
        with tempfile.TemporaryDirectory() as tmp:
            url = f"{index}/{name.replace('-', '_')[0]}/{name.replace('-', '_')}/{sdist}"
            archive = Path(tmp) / sdist
            with urllib.request.urlopen(url) as src, open(archive, "wb") as dst:
                shutil.copyfileobj(src, dst)
            digest = hashlib.sha256(archive.read_bytes()).hexdigest()
            if digest != sha:
                sys.exit(f"locks.py: {sdist} has sha256 {digest}, SDIST_ONLY pins {sha}")
            with tarfile.open(archive) as tar:
                tar.extractall(tmp, filter="data")
            env = dict(os.environ, SOURCE_DATE_EPOCH=SOURCE_DATE_EPOCH)
            subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                            "--no-build-isolation", "-w", str(out),
                            str(Path(tmp) / sdist.removesuffix(".tar.gz"))],
                           check=True, env=env)
        print(f"built requirements/{FIND_LINKS}/{_wheel_name(name, version)}")


# --- write ------------------------------------------------------------------------------------

def write(uv: str) -> None:
    """Resolve every lock anew with uv (the newest versions the index serves today)."""
    project = pyproject()
    first, *rest = LOCKS
    _compile(uv, project, first, [])
    for lock in rest:  # under the first lock's pins: one version of a package in every lock
        _compile(uv, project, lock, [f"{first}.txt"])
    problems = check() + targets(uv)
    if problems:
        sys.exit("\n".join(["locks.py: the new locks fail their check:", *problems]))


def targets(uv: str) -> list[str]:
    """The targets (PYTHONS x PLATFORMS) where a lock would not install from wheels alone."""
    problems = []
    for lock, platforms in PLATFORMS.items():
        for python in PYTHONS:
            for plat in platforms:
                run = subprocess.run(
                    [uv, "pip", "compile", "--quiet", f"{lock}.txt", "--python-version", python,
                     "--python-platform", plat, "--only-binary", ":all:", "--find-links",
                     FIND_LINKS, "-o", os.devnull], cwd=HERE, capture_output=True, text=True)
                if run.returncode:
                    why = next((ln.strip() for ln in run.stderr.splitlines()
                                if "cause:" in ln), run.stderr.strip()[:200])
                    problems.append(f"requirements/{lock}.txt does not install from wheels on "
                                    f"CPython {python}, {plat}: {why}")
    print(f"checked every lock on CPython {', '.join(PYTHONS)} for its platforms")
    return problems


def _compile(uv: str, project: dict, lock: str, constraints: list[str]) -> None:
    cmd = [uv, "pip", "compile", "--quiet", "../pyproject.toml", "tools.in",
           "--universal", "--python-version", python_min(project),
           "--fork-strategy", "fewest", "--generate-hashes", "--only-binary", ":all:",
           "--find-links", FIND_LINKS, "--emit-find-links", "--constraint", "constraints.txt",
           "--custom-compile-command", "make lock", "-o", f"{lock}.txt"]
    for extra in LOCKS[lock]:
        cmd += ["--extra", extra]
    for path in constraints:
        cmd += ["--constraint", path]
    subprocess.run(cmd, cwd=HERE, check=True)
    # uv repeats the option once more from the constraining lock: keep the first
    path = HERE / f"{lock}.txt"
    lines, seen = [], set()
    for line in path.read_text().splitlines(keepends=True):
        if line.startswith("--") and line in seen:
            continue
        seen.add(line)
        lines.append(line)
    path.write_text("".join(lines))
    print(f"wrote requirements/{lock}.txt")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("action", choices=("write", "check", "targets", "wheels"))
    ap.add_argument("--uv", default=shutil.which("uv") or "uv", help="the uv executable")
    args = ap.parse_args(argv)
    if args.action == "wheels":
        build_wheels()
        return 0
    if args.action == "write":
        write(args.uv)
    problems = check() + (targets(args.uv) if args.action == "targets" else [])
    for problem in problems:
        print(problem, file=sys.stderr)
    if problems:
        print(f"lock-check: {len(problems)} problem(s)", file=sys.stderr)
        return 1
    print(f"lock-check: {', '.join(f'requirements/{k}.txt' for k in LOCKS)} agree with "
          "pyproject.toml")
    return 0


if __name__ == "__main__":
    sys.exit(main())
