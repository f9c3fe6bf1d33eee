#!/bin/sh
# A Monte Carlo campaign as a Slurm job array: task T runs the shard of runs T*SHARD ... T*SHARD+SHARD-1
# (each of seed + r, as one process would) and writes shards/shard_T.bin; merge them after the array:
#     adcs-sim --merge --out out/campaign shards/shard_*.bin
# Submit (100,000 runs in 200 shards of 500, at most 50 at a time):
#     mkdir -p shards && sbatch --array=0-199%50 tools/campaign.slurm
# Every node must run the same build of adcs-sim (a shard names its build's layout; --merge refuses
# another). SCENARIO, SHARD and ADCS_SIM may be set in the environment (sbatch --export=...).
#SBATCH --job-name=adcs-mc
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=shards/slurm_%A_%a.log
set -eu
SCENARIO=${SCENARIO:-monte_carlo}
SHARD=${SHARD:-500}
ADCS_SIM=${ADCS_SIM:-build/bin/adcs-sim}
task=${SLURM_ARRAY_TASK_ID:?run this through sbatch --array}
exec "$ADCS_SIM" --scenario "$SCENARIO" --runs "$SHARD" --first-run $((task * SHARD)) \
    --shard "shards/shard_$task.bin"
