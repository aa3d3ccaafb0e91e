"""What docs/architecture.md promises about the code, checked mechanically."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "src" / "plectrum"
MODULES = {p.stem: ast.parse(p.read_text()) for p in PKG.glob("*.py") if p.stem != "__main__"}
MAX_FUNCTION_LINES = 80


def _imports(tree):
    """plectrum modules a module imports (relative imports: from . import x / from .x import)."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module:
                out.add(node.module.split(".")[0])
            else:
                out.update(a.name for a in node.names)
    return out


def test_no_import_cycles():
    graph = {name: _imports(tree) & set(MODULES) for name, tree in MODULES.items()}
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


def test_no_function_longer_than_the_limit():
    long = [f"{name}.{node.name} ({node.end_lineno - node.lineno + 1} lines)"
            for name, tree in MODULES.items() for node in ast.walk(tree)
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
            and node.end_lineno - node.lineno + 1 > MAX_FUNCTION_LINES]
    assert not long, long


def test_every_module_declares_its_public_surface():
    missing = [name for name, tree in MODULES.items() if name != "__init__" and not any(
        isinstance(n, ast.Assign) and any(getattr(t, "id", "") == "__all__" for t in n.targets)
        for n in tree.body)]
    assert not missing, missing


def test_architecture_doc_names_every_module():
    doc = (PKG.parents[1] / "docs" / "architecture.md").read_text()
    absent = [name for name in MODULES if name not in ("__init__", "__main__")
              and f"`{name}`" not in doc]
    assert not absent, absent
