#!/usr/bin/env bash
# Wall time of one sweep on this machine's threads against the same sweep over MPI ranks
# (docs/mpi.md, "Measured"), interleaved so that the host's drift hits both alike, with the
# load average before each run; then the cost of one task over MPI, from a sweep of tasks
# that do almost nothing (4 simulated steps of 2 loops).
#   bench/mpi_sweep.sh BUILD_DIR [ROUNDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ncsmac=${1:?usage: bench/mpi_sweep.sh BUILD_DIR [ROUNDS]}/apps/ncsmac/ncsmac
rounds=${2:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
mpi=(mpirun -np 2 --oversubscribe)

# The paper's contention-free sweep into a store: 4 protocols x N = 2..15, 20 repetitions of
# 30 s (1120 tasks).
sweep=("$root/experiments/paper/contention_free.toml" --quiet)
# 4002 tasks of 4 simulated steps each, without a store (its transaction per repetition would
# hide the rest): the time is the machinery's per task, not simulation. "start, end": the same
# with 6 tasks, what starting and ending the processes costs.
tiny=("$root/tests/apps/data/small_sweep.toml" --set run.duration_s=0.04 --set run.evaluation_first_step=1
      --set run.evaluation_last_step=3 --set 'run.trace_loops=[]' --quiet)

timed() {  # label, command...: prints label, load average, seconds
  local label=$1 load start end
  shift
  load=$(cut -d' ' -f1 /proc/loadavg)
  rm -f "$work/store.sqlite"
  start=$(date +%s.%N)
  "$@" > /dev/null
  end=$(date +%s.%N)
  printf '%-40s load %5s  %7.3f s\n' "$label" "$load" "$(echo "$end - $start" | bc)"
}

for round in $(seq 1 "$rounds"); do
  echo "round $round"
  timed "sweep: 1 process, 2 threads" "$ncsmac" run "${sweep[@]}" --db "$work/store.sqlite" --threads 2
  timed "sweep: mpirun -np 2, 1 thread each" "${mpi[@]}" "$ncsmac" run "${sweep[@]}" --db "$work/store.sqlite" --threads 1
  timed "sweep: 1 process, 1 thread" "$ncsmac" run "${sweep[@]}" --db "$work/store.sqlite" --threads 1
  for reps in 667 1; do
    timed "tiny x$((6 * reps)): 1 process, 2 threads" "$ncsmac" run "${tiny[@]}" --set run.repetitions=$reps --threads 2
    timed "tiny x$((6 * reps)): mpirun -np 2, 1 thread each" "${mpi[@]}" "$ncsmac" run "${tiny[@]}" --set run.repetitions=$reps --threads 1
  done
done
