"""What a first call costs, pinned without a clock (issue 21): each kernel is compiled once
per stepper (no literal-argument specialisations), a method compiles only its own stepper,
the command line answers --help without loading numba, and a warm-up family is what the
workflow's rules ask for."""

import subprocess
import sys

import pytest

from plectrum import warmup

# the kernels whose compile dominated a first call: one compiled version each (per stepper)
BIG_KERNELS = ["plectrum.kernels.exact.exact_kernel", "plectrum.kernels.exact._run_kernel",
               "plectrum.kernels.exact._advance", "plectrum.kernels.exact._sample_phase",
               "plectrum.kernels.exact._close_phase", "plectrum.kernels.exact._phase_max_abs_x"]


# One fresh process with an empty numba cache compiles these families (~70 s CPU; a warm
# cache would hide a specialisation: loading a kernel from it lists only the signatures its
# caller asked for) and reports how many versions of each kernel it compiled.
COLD_FAMILIES = ["rk", "exact", "sweep_exact", "batch_exact"]
COLD = """
import importlib, json, os, sys, tempfile
os.environ.pop("PLECTRUM_NUMBA_CACHE_SET", None)
os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp()
from plectrum import warmup
for family in sys.argv[2:]:
    warmup.warm(family)
out = {}
for dotted in sys.argv[1].split(","):
    module, name = dotted.rsplit(".", 1)
    out[dotted] = [str(s[0]) for s in getattr(importlib.import_module(module), name).signatures]
print(json.dumps(out))
"""
WATCHED = [*BIG_KERNELS, "plectrum.kernels.engine.run_with", "plectrum.kernels.rk.dp_prepare",
           "plectrum.kernels.taylor.taylor_prepare"]


@pytest.fixture(scope="module")
def cold():
    import json

    res = subprocess.run([sys.executable, "-c", COLD, ",".join(WATCHED), *COLD_FAMILIES],
                         capture_output=True, text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def test_big_kernels_are_compiled_once(cold):
    """A literal True/False/0 from a jitted caller compiles a kernel again (~10 s each): every
    driver, sweep and batch path reaches these through one signature."""
    for dotted in BIG_KERNELS:
        assert len(cold[dotted]) == 1, (dotted, cold[dotted])


def test_rk_compiles_no_taylor_stepper(cold):
    """The loop is compiled per stepper (its number a literal), so a user of rk pays for
    Dormand-Prince only; the loop used to dispatch at run time and compiled both."""
    from plectrum.kernels import steppers

    assert cold["plectrum.kernels.engine.run_with"] == [f"Literal[int]({steppers.DP5})"]
    assert len(cold["plectrum.kernels.rk.dp_prepare"]) == 1
    assert cold["plectrum.kernels.taylor.taylor_prepare"] == []


def test_a_run_time_stepper_number_is_refused_at_compile_time():
    from numba import types

    from plectrum.kernels import steppers

    with pytest.raises(TypeError, match="compile-time constant"):
        steppers.pair(types.int64)
    assert steppers.pair(types.IntegerLiteral(steppers.TAYLOR))[1].__name__ == \
        "taylor_stepper_step"


def test_help_does_not_load_numba_or_pandas():
    code = ("import sys; from plectrum.cli import build_parser; build_parser().format_help(); "
            "print(sorted(m for m in ('numba', 'pandas', 'matplotlib', 'scipy') "
            "if m in sys.modules))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert res.stdout.strip() == "[]"


def test_lazy_package_attributes():
    import plectrum

    assert plectrum.single_pluck.__module__ == "plectrum.simulate"
    assert plectrum.SinglePluck.__name__ == "SinglePluck"
    assert callable(plectrum.simulate.pluck_sweep)  # a submodule as an attribute
    with pytest.raises(AttributeError, match="no attribute"):
        plectrum.no_such_thing  # noqa: B018


def test_unknown_family_is_refused_with_the_list():
    with pytest.raises(KeyError, match="one of rk, taylor"):
        warmup.warm("rkk")


def test_warmup_command_line():
    res = subprocess.run([sys.executable, "-m", "plectrum.warmup", "rk"], capture_output=True,
                         text=True, check=True)
    assert res.stdout.startswith("numba warm-up rk: ")
