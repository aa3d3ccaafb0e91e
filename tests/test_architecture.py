"""What docs/architecture.md promises about the code, checked mechanically: the layer folders
and their import direction, no import cycles, no private name imported from another module,
no function over 80 lines, ``__all__`` everywhere, and every module named in the doc."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "src" / "plectrum"
MAX_FUNCTION_LINES = 80


def _dotted(path: Path) -> str:
    parts = path.relative_to(PKG).with_suffix("").parts
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts) or "__init__"


MODULES = {_dotted(p): (p, ast.parse(p.read_text())) for p in sorted(PKG.rglob("*.py"))
           if p.stem != "__main__"}

# The layers, lowest first (docs/architecture.md, "The library"): a module imports only from
# its own layer or a lower one.
LAYERS = [
    ("model", {"options", "parameters", "vocabulary", "lazy", "circuits", "environment",
               "modes"}),
    ("kernels", {"kernels"}),
    ("drivers", {"results", "validation", "simulate", "batch", "tables", "physical", "warmup"}),
    ("studies", {"design", "replication"}),
    ("presentation", {"presentation", "cli"}),
]


def _layer(name: str) -> int:
    head = name.split(".")[0]
    for i, (_, members) in enumerate(LAYERS):
        if head in members:
            return i
    raise AssertionError(f"plectrum.{name} is in no layer of tests/test_architecture.py")


def _imports(name: str, path: Path, tree):
    """(module, imported names) for each import of a plectrum module, as dotted names."""
    package = name.split(".") if path.stem == "__init__" else name.split(".")[:-1]
    if name == "__init__":
        package = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level >= 1:
            base = package[: len(package) - (node.level - 1)]
            if node.module:
                yield ".".join([*base, node.module]), [a.name for a in node.names]
            else:
                for a in node.names:
                    yield ".".join([*base, a.name]), []
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("plectrum."):
            yield node.module.removeprefix("plectrum."), [a.name for a in node.names]


def _resolve(target: str) -> str | None:
    """The module an import names (a module, or a package's __init__)."""
    while target and target not in MODULES:
        target = target.rpartition(".")[0]
    return target or None


def test_every_module_sits_in_a_layer_and_imports_downwards():
    bad = []
    for name, (path, tree) in MODULES.items():
        if name == "__init__":
            continue
        for target, _ in _imports(name, path, tree):
            mod = _resolve(target)
            if mod and mod != "__init__" and _layer(mod) > _layer(name):
                bad.append(f"{name} ({LAYERS[_layer(name)][0]}) imports {mod} "
                           f"({LAYERS[_layer(mod)][0]})")
    assert not bad, bad


def test_no_private_name_crosses_a_module():
    bad = [f"{name} imports {n} from {target}" for name, (path, tree) in MODULES.items()
           for target, names in _imports(name, path, tree) for n in names
           if n.startswith("_") and not n.startswith("__")]
    assert not bad, bad


def test_no_import_cycles():
    graph = {name: {m for t, _ in _imports(name, *MODULES[name]) if (m := _resolve(t))
                    and m != name and m != "__init__"} for name in MODULES}
    # a package's __init__ re-exporting its submodules is not a cycle with them
    for name in graph:
        graph[name] = {m for m in graph[name] if not m.startswith(name + ".")}
    state = {}

    def visit(node, path):
        state[node] = "active"
        for dep in graph[node]:
            if state.get(dep) == "active":
                raise AssertionError("import cycle: " + " -> ".join([*path, node, dep]))
            if dep not in state:
                visit(dep, [*path, node])
        state[node] = "done"

    for name in graph:
        if name not in state:
            visit(name, [])


def _code_lines(node):
    """A function's lines without its docstring (a numpydoc docstring is documentation, not
    length)."""
    first = node.body[0]
    doc = (isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)
           and isinstance(first.value.value, str))
    lines = node.end_lineno - node.lineno + 1
    return lines - (first.end_lineno - first.lineno + 1 if doc else 0)


def test_no_function_longer_than_the_limit():
    long = [f"{name}.{node.name} ({_code_lines(node)} lines)"
            for name, (_, tree) in MODULES.items() for node in ast.walk(tree)
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
            and _code_lines(node) > MAX_FUNCTION_LINES]
    assert not long, long


def test_every_module_declares_its_public_surface():
    missing = [name for name, (_, tree) in MODULES.items() if name != "__init__" and not any(
        isinstance(n, ast.Assign | ast.AnnAssign)
        and any(getattr(t, "id", "") == "__all__"
                for t in (n.targets if isinstance(n, ast.Assign) else [n.target]))
        for n in tree.body)]
    assert not missing, missing


def test_architecture_doc_names_every_module_by_its_path():
    doc = (PKG.parents[1] / "docs" / "architecture.md").read_text()
    absent = [name for name in MODULES if name != "__init__" and f"`{name}`" not in doc]
    assert not absent, absent


def test_moved_modules_still_import_as_the_same_module_with_a_warning():
    import importlib
    import sys
    import warnings

    import plectrum

    for old, new in plectrum.MOVED.items():
        sys.modules.pop(f"plectrum.{old}", None)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            module = importlib.import_module(f"plectrum.{old}")
        assert module is importlib.import_module(f"plectrum.{new}"), old
        assert module.__spec__.name == f"plectrum.{new}", old  # not clobbered by the alias
        assert any(issubclass(w.category, DeprecationWarning) and f"plectrum.{new}" in
                   str(w.message) for w in caught), old
        assert (PKG / f"{new.replace('.', '/')}.py").exists(), new


def test_the_circuit_capability_table_in_the_doc_is_the_code_s():
    """docs/architecture.md's table of which method runs which circuit is
    options.CIRCUIT_SUPPORT, row by row."""
    from plectrum.options import CIRCUIT_SUPPORT

    doc = (PKG.parents[1] / "docs" / "architecture.md").read_text()
    head = next(ln for ln in doc.splitlines() if ln.startswith("| entry point |"))
    methods = [c.strip() for c in head.strip("|").split("|")][1:]
    rows = {}
    for line in doc.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if line.startswith("| ") and cells[0] in CIRCUIT_SUPPORT:
            rows[cells[0]] = {m: v for m, v in zip(methods, cells[1:], strict=True)
                              if v != "–"}
    assert rows == CIRCUIT_SUPPORT


def test_one_place_asks_whether_a_circuit_is_the_resistor():
    """The circuit objects say it (Circuit.is_resistor), the kernels ask
    kernels.circuit.is_resistor: no other comparison with the resistor."""
    import re

    pattern = re.compile(r'name [!=]= "resistor"|isinstance\([^)]*Resistor\)|[!=]= RESISTOR'
                         r'|circ\[0\] [!=]=|c\[C_KIND\] [!=]= 0')
    hits = [f"{name}: {line.strip()}" for name, (path, _) in MODULES.items()
            for line in path.read_text().splitlines() if pattern.search(line)]
    assert hits == ["kernels.circuit: return c[C_KIND] == RESISTOR"], hits
