"""The workflow on SLURM through profiles/slurm: every job goes through sbatch, and the tables
and figures are the bytes a local run writes.

Needs a reachable SLURM cluster (`.ci/slurm-up` starts a single-node one; `.ci/run` does it for
CI). Without one the tests skip, unless SLURM is expected (CI or PLECTRUM_EXPECT_SLURM set):
then they fail.
"""

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / ".test/config.yaml"
# What the cluster run builds: one list, so a new target (e.g. the design maps) is one entry.
TARGETS = ["all"]
# the partition and account of the test cluster (.ci/slurm-up); any other cluster: set these
PARTITION = os.environ.get("PLECTRUM_SLURM_PARTITION", "debug")
ACCOUNT = os.environ.get("PLECTRUM_SLURM_ACCOUNT", "plectrum-ci")
# The cluster run's time limit follows what the same workflow costs locally, measured beside
# it: a loaded machine slows both alike, so a fixed limit would turn load into a failure. The
# cluster run does the local run's work plus SLURM's scheduling and status polling, every
# job's start-up inside sbatch, and its own cold numba compile (its cache starts empty).
CLUSTER_FACTOR = 4.0  # cluster limit = CLUSTER_FACTOR x local run + CLUSTER_FLOOR
CLUSTER_FLOOR = 600.0  # seconds
LOCAL_LIMIT = 5400.0  # the local run's own limit: CI's whole budget (only a hang reaches it)
COMPARED = ("results/tables", "results/figures")


def _exe(name):
    return shutil.which(name) or str(Path(sys.executable).parent / name)


def _slurm_problem():
    """Why SLURM cannot run the workflow here, or None."""
    try:
        import snakemake_executor_plugin_slurm  # noqa: F401
    except ImportError:
        return "snakemake-executor-plugin-slurm not installed (pip install -e '.[workflow]')"
    for tool in ("sinfo", "sbatch", "squeue", "scontrol"):
        if shutil.which(tool) is None:
            return f"no SLURM here ({tool} not found; .ci/slurm-up starts a test cluster)"
    out = subprocess.run(["sinfo", "-h", "-p", PARTITION, "-o", "%a %t"], capture_output=True,
                         text=True, timeout=30)
    states = out.stdout.split()
    if out.returncode != 0 or not states:
        return f"SLURM partition {PARTITION!r} not reachable: {out.stderr.strip()[-300:]}"
    if "up" not in states or not set(states) & {"idle", "mix", "alloc"}:
        return f"SLURM partition {PARTITION!r} has no usable node: {out.stdout.strip()}"
    return None


def _slurm_jobs():
    """slurmctld's own record of jobs: id -> fields (Name, JobState, WorkDir). From the job
    completion log when the cluster keeps one (permanent), and from squeue (finished jobs stay
    for MinJobAge)."""
    jobs = {}
    config = subprocess.run(["scontrol", "show", "config"], capture_output=True, text=True,
                            timeout=30).stdout
    settings = dict(re.findall(r"^(\w+)\s*=\s*(.*?)\s*$", config, re.M))
    jobcomp = Path(settings.get("JobCompLoc", ""))
    if settings.get("JobCompType") == "jobcomp/filetxt" and jobcomp.is_file():
        for line in jobcomp.read_text().splitlines():
            fields = dict(re.findall(r"(\w+)=(\S*)", line))
            if "JobId" in fields:
                jobs[fields["JobId"]] = fields
    out = subprocess.run(["squeue", "-h", "-t", "all", "-o", "%i|%j|%T|%Z"],
                         capture_output=True, text=True, timeout=30).stdout
    for line in out.splitlines():
        jobid, name, state, workdir = line.split("|", 3)
        jobs.setdefault(jobid, {"Name": name, "JobState": state, "WorkDir": workdir})
    return jobs


def _start(args, env, log):
    """Snakemake in the background (its own process group), its output into `log`."""
    with open(log, "w") as fh:
        return subprocess.Popen([_exe("snakemake"), *args], cwd=ROOT, env=env, stdout=fh,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                start_new_session=True)


def _finish(proc, log, deadline):
    """Wait for the run until ``deadline`` (time.monotonic()); past it, interrupt Snakemake
    (it cancels its SLURM jobs), then kill what is left. Returns (status, log text)."""
    try:
        proc.wait(timeout=max(deadline - time.monotonic(), 1.0))
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    return proc.returncode, Path(log).read_text()


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The .test workflow twice: through SLURM with profiles/slurm, and locally (side by side:
    the local run fills the cores the cluster run leaves idle while it waits on SLURM)."""
    problem = _slurm_problem()
    if problem:
        if os.environ.get("CI") or os.environ.get("PLECTRUM_EXPECT_SLURM"):
            pytest.fail(f"SLURM is expected here (CI / PLECTRUM_EXPECT_SLURM) but {problem}")
        pytest.skip(problem)
    common = [*TARGETS, "--snakefile", str(ROOT / "Snakefile"), "--configfile", str(CONFIG)]
    logs = tmp_path_factory.mktemp("logs")

    local = tmp_path_factory.mktemp("local")
    local_run = _start([*common, "--directory", str(local), "--cores", "2"],
                       dict(os.environ), logs / "local.txt")

    cluster = tmp_path_factory.mktemp("slurm")
    # a cache on the shared file system (here the run's own directory, so this test sees
    # exactly what its jobs wrote): the submitting Snakemake's `import plectrum` picks the
    # source-hash folder below it, every job inherits that, the warm-up job fills it
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", "PLECTRUM_NUMBA_CACHE_SET")}
    env["NUMBA_CACHE_DIR"] = str(cluster / ".numba_cache")
    t0 = time.monotonic()
    cluster_run = _start(
        [*common, "--directory", str(cluster), "--profile", str(ROOT / "profiles/slurm"),
         "--default-resources", f"slurm_partition={PARTITION}", f"slurm_account={ACCOUNT}",
         "--slurm-init-seconds-before-status-checks", "1",
         "--slurm-status-command", "squeue",  # the test cluster has no slurmdbd for sacct
         "--slurm-keep-successful-logs"],
        env, logs / "cluster.txt")
    local_status, local_log = _finish(local_run, logs / "local.txt", t0 + LOCAL_LIMIT)
    local_seconds = time.monotonic() - t0
    if local_status != 0:
        _finish(cluster_run, logs / "cluster.txt", time.monotonic())  # stop it, then fail
    assert local_status == 0, local_log[-3000:]
    limit = CLUSTER_FACTOR * local_seconds + CLUSTER_FLOOR
    status, log = _finish(cluster_run, logs / "cluster.txt", t0 + limit)
    seconds = time.monotonic() - t0
    # a slow run says how slow, so a loaded machine's cost shows in the test output
    print(f"\nSLURM run {seconds:.0f} s, local run {local_seconds:.0f} s (limit {limit:.0f} s)")
    assert status == 0, (f"cluster run failed (status {status}, {seconds:.0f} s; limit "
                         f"{limit:.0f} s = {CLUSTER_FACTOR} x the local run's "
                         f"{local_seconds:.0f} s + {CLUSTER_FLOOR:.0f} s):\n{log[-4000:]}")
    return {"dir": cluster, "log": log, "seconds": seconds, "local": local}


def _submissions(log):
    """SLURM job id -> its log file, for every sbatch of the run."""
    found = re.findall(r"has been submitted with SLURM jobid (\d+) \(log: (.+?)\)\.?$", log,
                       re.M)
    return {jobid: Path(path) for jobid, path in found}


def _written_outside_slurm(work, submitted):
    """Files of results/ that no SLURM job of `submitted` wrote, by their SLURM logs (a CSV
    table's .meta.json sidecar comes with its table)."""
    produced = set()
    for path in submitted.values():
        for line in re.findall(r"^\s*(?:output|log|benchmark): (.*)$", path.read_text(), re.M):
            produced |= {p.strip() for p in line.split(",") if p.strip()}
    written = {p.relative_to(work).as_posix() for p in (work / "results").rglob("*")
               if p.is_file()}
    assert written, "the run wrote no results"
    return sorted(p for p in written - produced if p.removesuffix(".meta.json") not in produced)


def _local_rule_jobs(log):
    """Rule jobs the submitting Snakemake ran itself: `localrule` blocks that write files
    (target rules such as `all` write none)."""
    blocks = re.findall(r"^localrule (\w+):\n((?:    .*\n)*)", log, re.M)
    return [name for name, body in blocks if "output:" in body]


def test_every_job_ran_under_slurm(runs):
    log, work = runs["log"], runs["dir"]
    run_id = re.search(r"SLURM run ID: (\S+)", log).group(1)
    submitted = _submissions(log)
    assert submitted, log[-3000:]

    # slurmctld saw each submission as a job of this run, in this directory, and it completed
    record = _slurm_jobs()
    for jobid, path in submitted.items():
        assert jobid in record, f"SLURM has no record of job {jobid}"
        job = record[jobid]
        assert job["Name"] == run_id, job
        assert job["JobState"] == "COMPLETED", job
        assert Path(job["WorkDir"]).resolve() == work.resolve(), job
        assert "(100%) done" in path.read_text(), f"SLURM job {jobid} did not finish: {path}"

    assert _local_rule_jobs(log) == []
    assert _written_outside_slurm(work, submitted) == []

    # small jobs are grouped: far fewer cluster jobs than rule jobs, the design-map chunks
    # aside (each is a cluster job of its own, so a cluster runs them in parallel)
    steps = int(re.search(r"(\d+) of \d+ steps \(100%\) done", log).group(1))
    def chunk_rules(text):  # "rule design_chunk:" blocks, not the job's own "localrule" echo
        return len(re.findall(r"^rule design_chunk:", text, re.M))

    chunks = [j for j, p in submitted.items() if chunk_rules(p.read_text())]
    assert len(chunks) >= 4, "the test config's design maps run in >= 4 chunk jobs"
    assert all(chunk_rules(submitted[j].read_text()) == 1 for j in chunks), \
        "a chunk job bundled chunks"
    assert len(submitted) - len(chunks) <= (steps - len(chunks)) // 3, (len(submitted), steps)


def test_the_checks_see_a_job_that_ran_outside_slurm(runs):
    """Take away the SLURM job that built the report: its files count as written elsewhere;
    a rule job run by the submitting Snakemake shows as a localrule block with outputs."""
    log, work = runs["log"], runs["dir"]
    submitted = _submissions(log)
    report = [j for j, p in submitted.items() if "results/report/index.html" in p.read_text()]
    assert len(report) == 1
    del submitted[report[0]]
    assert "results/report/index.html" in _written_outside_slurm(work, submitted)
    fake = log + "localrule report:\n    output: results/report/index.html\n    jobid: 1\n"
    assert _local_rule_jobs(fake) == ["report"]


def test_numba_cache_filled_by_the_warmup_jobs(runs):
    """The warm-up jobs (one per kernel family) compile into the shared cache; no later job
    compiles again: every cache file is older than the last warm-up's marker. So the families
    each rule asks for (warm(...) in the rules) cover what its job calls."""
    work = runs["dir"]
    cache = [p for p in (work / ".numba_cache").rglob("*") if p.is_file()]
    assert any(p.suffix == ".nbi" for p in cache), "the warm-up jobs left no numba cache"
    markers = list((work / "results/.numba_warmup").iterdir())
    assert markers, "no warm-up job ran"
    warmed = max(m.stat().st_mtime for m in markers)
    late = sorted(p.name for p in cache if p.stat().st_mtime > warmed)
    assert late == [], f"kernels compiled after the warm-up jobs: {late}"


def test_tables_and_figures_match_a_local_run(runs):
    cluster, local = runs["dir"], runs["local"]
    for sub in COMPARED:
        a = {p.relative_to(cluster / sub) for p in (cluster / sub).rglob("*") if p.is_file()}
        b = {p.relative_to(local / sub) for p in (local / sub).rglob("*") if p.is_file()}
        assert a == b, sorted(a ^ b)
        assert a, f"nothing in {sub}"
        differ = [str(p) for p in sorted(a)
                  if (cluster / sub / p).read_bytes() != (local / sub / p).read_bytes()]
        assert differ == [], f"{sub}: differ from the local run: {differ}"
