# What each rule asks a cluster for (profiles/slurm); local runs ignore it. runtime is in
# minutes; runtime and mem_mb grow with the attempt, so a job killed for its time or memory
# limit comes back (the profile's `retries`) with more. Measured on the full config: every job
# takes 2-9 s (half of it Python start-up) and stays under 350 MB resident; the warm-up
# compiles for 10-30 s. The margins are for slow nodes, busy file systems and larger grids.
# Every kernel is single-threaded, so one CPU per job.
#
# Groups (the `group:` on each rule) bundle the small jobs, because a cluster job costs
# seconds of scheduling and start-up: `simulations` (the single plucks, periodic runs, error
# study, errata, parameter tables; independent, bundled by the profile's group-components)
# and `summary` (figures, scorecard, report; one connected piece). Each numba_warmup (one per
# kernel family) and each sweep are jobs of their own (the sweep rule's group `sweeps` is
# bundled one component per job): a warm-up must finish before anything loads its cache, and
# a sweep's cost grows with its grid.


def _scaled(runtime, mem_mb, cpus=1):
    return {
        "runtime": lambda wildcards, attempt: runtime * attempt,
        "mem_mb": lambda wildcards, attempt: mem_mb * attempt,
        "cpus_per_task": cpus,
    }


_SMALL = _scaled(5, 1000)
RESOURCES = {
    "numba_warmup": _scaled(15, 2000),
    "sweep": _scaled(30, 2000),
    "fig2_pluck": _SMALL,
    "pluck_point": _SMALL,
    "periodic": _SMALL,
    "appendix_b": _SMALL,
    "error_study": _SMALL,
    "errata": _scaled(10, 1000),
    "parameters": _SMALL,
    "plot": _SMALL,
    "errata_rms_window": _SMALL,
    "scorecard": _SMALL,
    "report": _SMALL,
    # the design maps (workflow/rules/design.smk, when it lands): each chunk a job of its own
    # (no group; 10-160 s each on the 2-core machine), the studies and the merge beside them,
    # figures and report section in `summary`
    "design_chunk": _scaled(60, 2000),
    "design_gather": _scaled(10, 2000),
    "design_studies": _scaled(30, 2000),
    "design_sensitivity": _scaled(30, 2000),
    "design_optimum": _scaled(30, 2000),
    "design_figures": _SMALL,
    "design_section": _SMALL,
}
