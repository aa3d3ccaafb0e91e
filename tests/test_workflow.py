"""The Snakemake workflow: the dry run knows every figure target."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ["fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8"]

pytestmark = pytest.mark.skipif(shutil.which("snakemake") is None and
                                not (Path(sys.executable).parent / "snakemake").exists(),
                                reason="snakemake not installed (pip install -e '.[workflow]')")


def _snakemake(*args, cwd=ROOT):
    exe = shutil.which("snakemake") or str(Path(sys.executable).parent / "snakemake")
    return subprocess.run([exe, *args], cwd=cwd, capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("target", FIGURES)
def test_dry_run_lists_figure_target(target, tmp_path):
    out = _snakemake(target, "-n", "--directory", str(tmp_path), "--snakefile",
                     str(ROOT / "Snakefile"), "--configfile", str(ROOT / "config/config.yaml"))
    assert out.returncode == 0, out.stderr[-2000:]
    assert f"results/figures/{target}.png" in out.stdout


def test_config_override_is_validated(tmp_path):
    out = _snakemake("fig8", "-n", "--directory", str(tmp_path), "--snakefile",
                     str(ROOT / "Snakefile"), "--configfile", str(ROOT / "config/config.yaml"),
                     "--config", "periodic={zone: sideways}")
    assert out.returncode != 0
    assert "sideways" in out.stdout + out.stderr
