# Example profile for a SLURM cluster (pip install snakemake-executor-plugin-slurm):
#   snakemake --profile profiles/slurm
# Each sweep (Figs. 3b-c, 5b-c: hundreds of plucks) is already one job; the single plucks
# S1..S4 of Figs. 3-6 and the periodic runs are grouped, and the figure jobs too, so the
# cluster sees a handful of jobs, not one per pluck.
executor: slurm
jobs: 20
latency-wait: 30
rerun-triggers: [mtime, params, input, code]
default-resources:
  slurm_partition: "standard"   # set to your partition
  slurm_account: "myaccount"    # set to your account
  runtime: 20                   # minutes
  mem_mb: 2000
  cpus_per_task: 1
groups:
  pluck_point: points
  fig2_pluck: points
  periodic: points
  plot_fig2: figures
  plot_fig3: figures
  plot_fig4: figures
  plot_fig5: figures
  plot_fig6: figures
  plot_fig7: figures
  plot_fig8: figures
group-components:
  points: 16
  figures: 7
