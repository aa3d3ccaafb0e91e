"""Copy the tables of a ``make bench`` run into docs/bench/, where the documentation site's
benchmark page (docs/hooks/bench.py) and the README's speed paragraph (rewritten here,
compared by tests/test_readme.py) read them: the site and the README quote one run, never
hand-copied numbers.

    python benchmarks/publish.py [results/benchmarks]
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TABLES = ("targets", "b1_equal_error", "b2", "b3", "b4", "b5", "b6", "b7", "b8", "compile",
          "startup")


def update_readme():
    """Rewrite the README's speed paragraph (between the bench markers) from docs/bench/."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("bench_hook", ROOT / "docs/hooks/bench.py")
    hook = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hook)
    readme = ROOT / "README.md"
    text = readme.read_text()
    a, b = text.index(hook.README_START), text.index(hook.README_END) + len(hook.README_END)
    readme.write_text(text[:a] + hook.readme_speed() + text[b:])
    print(f"{readme}: speed paragraph from {hook.BENCH}")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    src = Path(argv[0]) if argv else ROOT / "results/benchmarks"
    dst = ROOT / "docs/bench"
    dst.mkdir(exist_ok=True)
    for name in (*(f"{t}.csv" for t in TABLES), "machine.txt"):
        if (src / name).exists():
            shutil.copy(src / name, dst / name)
            print(f"{src / name} -> {dst / name}")
    update_readme()


if __name__ == "__main__":
    main()

