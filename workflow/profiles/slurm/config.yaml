# Run the study on a SLURM cluster:
#   pip install -e '.[slurm]'     (snakemake-executor-plugin-slurm; not in the default env)
#   snakemake --workflow-profile workflow/profiles/slurm
# Written for snakemake-executor-plugin-slurm >= 2.x on a cluster without accounting
# (no slurmdbd): jobs are submitted without an account and their status is read with
# squeue, which needs slurm.conf's MinJobAge long enough (>= a few minutes) for finished
# jobs to stay visible.  Only `simulate` is submitted; the rules listed in `localrules`
# (analysis, tables, figures, force curves) run on the submitting host with local-cores.
executor: slurm
jobs: 100
local-cores: 2
latency-wait: 60
rerun-incomplete: true
# A killed or preempted simulation resumes from its checkpoint on the next attempt.
retries: 1
printshellcmds: true

slurm-no-account: true
slurm-status-command: squeue
# First status check after this many seconds (the plugin's default is 40).
slurm-init-seconds-before-status-checks: 20

# Partition and resources: edit for your cluster.  runtime in minutes, mem_mb in MB.
# simulate's threads, mem_mb and runtime come from the study config (resources.simulate:
# config/config.yaml, config/presets/large.yaml), so they are not set here; a value set
# here would override every preset's.
default-resources:
  slurm_partition: main
  mem_mb: 1000
  runtime: 60
set-resources:
  simulate:
    slurm_partition: main
