# Picked up automatically by `snakemake`: Snakemake 9 searches profiles/default/ beside the
# Snakefile (older releases looked in workflow/profiles/default/). The 2-core default machine.
cores: 2
rerun-triggers: [mtime, params, input, code]
show-failed-logs: true
