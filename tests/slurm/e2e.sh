#!/usr/bin/env bash
# End-to-end test of `hgsim experiment --slurm` on a real one-node Slurm cluster
# (scripts/slurm-local.sh, in a fresh state directory): a sweep as a 4-task job array with its
# merge job must end with results byte for byte those of a local unsharded run, also when
#   1. nothing goes wrong;
#   2. a running task is requeued (`scontrol requeue`, as on preemption or a lost node): it
#      runs again and resumes its shard from its journal; the merge job's afterok waits;
#   3. a running task is cancelled (`scancel`), then requeued by hand: the merge job's
#      dependency has failed by then (Slurm latches that), so it is re-armed with the tasks'
#      ids (`scontrol update JobId=M Dependency=afterok:A_0:…`), as hgsim tells users to.
# Slurm delays a requeued job by about two minutes; `scontrol update … StartTime=now` skips
# that. The cluster is brought down on exit, also on failure (its logs are printed then).
#
#   bash tests/slurm/e2e.sh            # uses target/release/hgsim (HGSIM=… for another)
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
HGSIM=${HGSIM:-$ROOT/target/release/hgsim}
SCENARIO=$ROOT/tests/experiments/slurm.hgs
TASKS=4
TIMEOUT=${HGSIM_E2E_TIMEOUT:-120}

if [ ! -x "$HGSIM" ]; then
  echo "e2e: $HGSIM is missing: cargo build --release --bin hgsim" >&2
  exit 1
fi

WORK=$(mktemp -d /tmp/hgsim-slurm-e2e.XXXXXX)
export HGSIM_SLURM_DIR=$WORK/cluster
export SLURM_CONF=$HGSIM_SLURM_DIR/slurm.conf
passed=0
JOBS=()

cleanup() {
  local rc=$?
  trap - EXIT
  if [ ${#JOBS[@]} -gt 0 ]; then scancel "${JOBS[@]}" 2>/dev/null || true; fi
  if [ $rc -ne 0 ]; then
    echo "e2e: FAILED; the cluster's logs:" >&2
    scripts/slurm-local.sh logs || true
    for f in "$WORK"/runs/*/slurm/*.out; do
      [ -f "$f" ] && { echo "---- $f" >&2; cat "$f" >&2; }
    done
  fi
  scripts/slurm-local.sh down || true
  if [ $rc -eq 0 ]; then rm -rf "$WORK"; else echo "e2e: files kept in $WORK" >&2; fi
  echo "slurm-e2e: $passed passed, $((rc == 0 ? 0 : 1)) failed"
  exit $rc
}
trap cleanup EXIT

fail() { echo "e2e: FAIL: $*" >&2; exit 1; }
log() { echo "e2e: $*" >&2; }

# The state of a job (or array task A_K): PENDING, RUNNING, COMPLETED, CANCELLED, …
state() { scontrol show job "$1" -o 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
reason() { scontrol show job "$1" -o 2>/dev/null | sed -n 's/.* Reason=\([^ ]*\).*/\1/p' | head -n 1; }

# Submits the sweep into $1; sets ARRAY and MERGE.
submit() {
  local out
  out=$("$HGSIM" experiment "$SCENARIO" --slurm --array $TASKS --out "$1" 2>&1)  # its messages are on stderr
  echo "$out" | sed 's/^/  | /' >&2
  ARRAY=$(echo "$out" | sed -n 's/^submitted job array \([0-9]*\) .*/\1/p')
  MERGE=$(echo "$out" | sed -n 's/^submitted job array .* and merge job \([0-9]*\) .*/\1/p')
  [ -n "$ARRAY" ] && [ -n "$MERGE" ] || fail "no job ids in hgsim's output"
  JOBS+=("$ARRAY" "$MERGE")
  grep -q -- "--shard \"\$shard/$TASKS\" --resume" "$1/slurm/task.sbatch" || fail "task script"
  [ -f "$1/manifest.json" ] || fail "the manifest is written before the tasks start"
}

# Waits for job $1 to complete; fails if it fails or cannot run.
wait_completed() {
  local job=$1 deadline=$((SECONDS + TIMEOUT)) s
  while [ $SECONDS -lt $deadline ]; do
    s=$(state "$job")
    case "$s" in
      COMPLETED) return 0 ;;
      FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE)
        fail "job $job ended $s" ;;
    esac
    sleep 0.5
  done
  fail "job $job did not complete within ${TIMEOUT}s (state ${s:-unknown}, reason $(reason "$job"))"
}

# Waits until array task $1 runs and its journal $2 holds at least $3 rows; prints the rows.
wait_running_with_rows() {
  local task=$1 journal=$2 rows=$3 deadline=$((SECONDS + TIMEOUT)) n=0
  while [ $SECONDS -lt $deadline ]; do
    n=$( (wc -l <"$journal") 2>/dev/null || echo 0)
    if [ "$(state "$task")" = RUNNING ] && [ "$n" -ge "$rows" ]; then echo "$n"; return 0; fi
    [ "$(state "$task")" = COMPLETED ] && fail "task $task finished before it could be interrupted"
    sleep 0.1
  done
  fail "task $task did not run with $rows rows within ${TIMEOUT}s ($n rows)"
}

# Retries a command that Slurm refuses while a job changes state.
retry() {
  local i
  for i in $(seq 50); do
    if "$@" 2>/dev/null; then return 0; fi
    sleep 0.2
  done
  "$@"
}

# Starts requeued task $1 now instead of after Slurm's requeue delay, and returns once its
# second run has begun (its log $2 says "restart 1"). Until the requeue is done the task still
# shows as running or completing, and an update sent then is overwritten by the requeue, so
# it is sent while the task is pending for its begin time.
start_now() {
  local task=$1 logfile=$2 deadline=$((SECONDS + 60))
  until grep -q "restart 1" "$logfile" 2>/dev/null; do
    [ $SECONDS -lt $deadline ] ||
      fail "requeued task $task did not start again within 60s (state $(state "$task"), reason $(reason "$task"))"
    if [ "$(state "$task")" = PENDING ] && [ "$(reason "$task")" = BeginTime ]; then
      scontrol update JobId="$task" StartTime=now 2>/dev/null || true
    fi
    sleep 0.2
  done
}

# The merged results in $1 must be the local run's, byte for byte.
same_results() {
  local dir=$1 f
  [ -f "$dir/runs.csv" ] || fail "$dir has no runs.csv"
  diff <(cd "$WORK/local" && ls plots) <(cd "$dir" && ls plots) >/dev/null || fail "plots differ"
  for f in runs.csv summary.json $(cd "$WORK/local" && ls plots/*); do
    cmp "$WORK/local/$f" "$dir/$f" || fail "$dir/$f differs from the unsharded run's"
  done
}

# The log of task $2 of job array $1 says it resumed with at least $3 rows done.
resumed() {
  local logfile="$4/slurm/task-$1_$2.out" done
  done=$(sed -n "s/^resuming shard $(($2 + 1))\/$TASKS: \([0-9]*\) of .*/\1/p" "$logfile" | tail -n 1)
  [ -n "$done" ] || fail "task $1_$2 did not resume (log $logfile)"
  [ "$done" -ge "$3" ] || fail "task $1_$2 resumed with $done rows, fewer than the $3 before"
  grep -q "restart 1" "$logfile" || fail "task $1_$2 did not run a second time"
  log "task $1_$2 resumed its shard with $done runs done (it had $3 when interrupted)"
}

log "cluster up (state in $HGSIM_SLURM_DIR)"
scripts/slurm-local.sh up
sinfo >&2

log "the unsharded reference run"
"$HGSIM" experiment "$SCENARIO" --out "$WORK/local" -q >/dev/null

log "1. a clean job array and its merge"
submit "$WORK/runs/clean"
wait_completed "$MERGE"
same_results "$WORK/runs/clean"
passed=$((passed + 1))
log "1. ok: merged = unsharded, byte for byte"

log "2. a running task requeued mid-way"
dir=$WORK/runs/requeue
submit "$dir"
before=$(wait_running_with_rows "${ARRAY}_1" "$dir/shards/2-of-$TASKS.jsonl" 20)
scontrol requeue "${ARRAY}_1"
start_now "${ARRAY}_1" "$dir/slurm/task-${ARRAY}_1.out"
wait_completed "$MERGE"
resumed "$ARRAY" 1 "$before" "$dir"
same_results "$dir"
passed=$((passed + 1))
log "2. ok: merged = unsharded, byte for byte"

log "3. a running task cancelled, requeued by hand, and the merge re-armed"
dir=$WORK/runs/cancel
submit "$dir"
before=$(wait_running_with_rows "${ARRAY}_1" "$dir/shards/2-of-$TASKS.jsonl" 20)
scancel "${ARRAY}_1"
deadline=$((SECONDS + 30))
until [ "$(state "${ARRAY}_1")" = CANCELLED ]; do
  [ $SECONDS -lt $deadline ] || fail "task ${ARRAY}_1 was not cancelled"
  sleep 0.2
done
# The merge job's afterok has failed now and stays failed, even once the task succeeds.
deadline=$((SECONDS + 30))
until [ "$(reason "$MERGE")" = DependencyNeverSatisfied ]; do
  [ $SECONDS -lt $deadline ] || fail "merge job $MERGE: reason $(reason "$MERGE"), not DependencyNeverSatisfied"
  sleep 0.2
done
log "merge job $MERGE is DependencyNeverSatisfied after the cancel, as expected"
retry scontrol requeue "${ARRAY}_1"
deps=$(for k in $(seq 0 $((TASKS - 1))); do printf '%s_%s:' "$ARRAY" "$k"; done)
scontrol update JobId="$MERGE" Dependency="afterok:${deps%:}"
start_now "${ARRAY}_1" "$dir/slurm/task-${ARRAY}_1.out"
wait_completed "$MERGE"
resumed "$ARRAY" 1 "$before" "$dir"
same_results "$dir"
passed=$((passed + 1))
log "3. ok: merged = unsharded, byte for byte"
