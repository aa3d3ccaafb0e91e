# Running the workflow on a SLURM cluster (docs/cluster.md):
#   pip install -e ".[workflow]"        # includes snakemake-executor-plugin-slurm
#   snakemake --profile profiles/slurm   # on the login node, from the checkout
# Snakemake stays on the login node and submits one sbatch job per rule job or group job;
# each job re-enters this checkout, so the checkout, results/ and .numba_cache/ must be on a
# file system the compute nodes share (the usual home or project directory).
# What each rule asks for (runtime, mem_mb, cpus_per_task) and which group it belongs to are
# declared on the rules (workflow/rules/resources.smk); this file says how to use the cluster.
# tests/test_slurm.py runs this profile on a single-node SLURM (.ci/run), overriding only the
# partition, the account and the first status check on the command line.
executor: slurm

# --- change these two for your cluster -------------------------------------------------------
default-resources:
  slurm_partition: "CHANGE-ME"   # your partition: `sinfo -s` lists them
  slurm_account: "CHANGE-ME"     # your account: `sacctmgr show assoc user=$USER format=account`
  # a rule without its own resources (a new rule) still gets a sane request
  runtime: 10                    # minutes
  mem_mb: 1000
  cpus_per_task: 1
# ----------------------------------------------------------------------------------------------

# at most this many jobs queued or running at once
jobs: 50
# a job that fails (node trouble, time or memory limit) is resubmitted twice; the rules'
# runtime and mem_mb grow with each attempt
retries: 2
# outputs written on a compute node may show up late on the login node's view of the file
# system
latency-wait: 60
rerun-triggers: [mtime, params, input, code]
show-failed-logs: true

# The small jobs are grouped (the `group:` of each rule): every job of the group
# `simulations` (single plucks, periodic runs, error study, errata, parameter tables) goes into
# one cluster job, the group `summary` (figures, scorecard, report) is one job by itself, and
# each numba_warmup job (one per kernel family the run needs) and each sweep are jobs of their
# own: the warm-ups, then simulations and the two sweeps side by side, then the summary.
group-components:
  simulations: 100

# The design maps are split into design.chunks jobs each (2 in config/config.yaml, one per
# local core); a cluster runs more side by side: add a config file with
#   design: {chunks: 16}
# (`--configfile my-cluster.yaml`, merged over config/config.yaml; a number given with
# --config arrives as a string, which the config schema refuses).

# The numba cache: the numba_warmup jobs (one per kernel family) compile into .numba_cache/
# (NUMBA_CACHE_DIR, set in workflow/rules/common.smk and passed to each job, which
# sbatch --export=ALL does), and every later job only loads it. numba keys its cache by CPU model: on a cluster whose
# nodes differ, either keep to one node type (slurm_extra: "'--constraint=...'" in
# default-resources) or export NUMBA_CPU_NAME=generic before `snakemake` (a portable cache;
# the generic code may differ from a local run in the last bits).

# The first status check comes this many seconds after a submission (plugin default 40);
# later checks back off on their own. Job status comes from sacct (the default when the
# cluster keeps accounting); without slurmdbd add `slurm-status-command: squeue`.
slurm-init-seconds-before-status-checks: 20
