#!/usr/bin/env bash
# `aniclipart batch --slurm --submit` on a real single-node Slurm (slurm_cluster.sh, started and stopped here):
#   1. a 4-item job array with the tiny model (one item bad): every good item done, each anim.json identical
#      to the same item run by `batch` without Slurm; the bad one failed alone, shown by `batch status`;
#   2. `scancel --full --signal=TERM` of a running task: it checkpoints, requeues itself, comes back and
#      finishes with the same anim.json as an uninterrupted run (status: 2 attempts).
# Usage: slurm_batch_test.sh ANICLIPART_CLI SHARED_DIR SOURCE_DIR. Needs root and slurm-wlm (exit 77 without).
set -euo pipefail
CLI=$1 SHARED=$2 SRC=$3
HERE=$(cd "$(dirname "$0")" && pwd)
CLUSTER=$HERE/slurm_cluster.sh
skip() { echo "SKIP: $*"; exit 77; }
[ "$(id -u)" = 0 ] || skip "needs root (a throw-away cluster with SlurmUser=root)"
for b in /usr/sbin/slurmctld /usr/sbin/slurmd; do [ -x "$b" ] || skip "$b missing (scripts/setup.sh installs slurm-wlm)"; done
command -v sbatch > /dev/null || skip "sbatch missing"

DIR=$(mktemp -d /tmp/aniclipart-sbt.XXXXXX)   # short: slurmstepd's socket paths are limited to 108 bytes
cleanup() { "$CLUSTER" stop "$DIR/cluster" > /dev/null 2>&1 || true; rm -rf "$DIR"; }
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$DIR"/runs*/slurm/*.out; do [ -f "$f" ] && { echo "== $f" >&2; tail -n 40 "$f" >&2; }; done
  "$CLUSTER" status "$DIR/cluster" >&2 || true
  exit 1
}
mkdir -p "$DIR/cluster" "$DIR/w"
eval "$("$CLUSTER" start "$DIR/cluster" | tail -n 1)"   # exports SLURM_CONF
cp "$SRC/examples/clipart/dancer.svg" "$SRC/tests/data/rig/dog.svg" "$DIR/w/"
echo "<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'/>" > "$DIR/w/blank.svg"
OPTS=(--model "$SHARED/fixtures/tiny-t2v" --frames 4 --loop-count 1 --render-size 64 --inter-dim 16 --formats gif
      --checkpoint-every 1)
cat > "$DIR/w/jobs.jsonl" <<JOBS
{"id": "dancer", "input": "dancer.svg", "prompt": "a person dancing", "steps": 3}
{"id": "dog", "input": "dog.svg", "prompt": "a dog", "steps": 3, "template": "none"}
{"id": "blank", "input": "blank.svg", "prompt": "nothing", "steps": 3}
{"id": "dog2", "input": "dog.svg", "prompt": "a dog jumping", "steps": 2, "template": "none", "seed": 7}
JOBS

# Waits (up to $2 s) until `$1` succeeds.
wait_for() { local t=0; until eval "$1"; do sleep 0.5; t=$((t + 1)); [ $t -lt $(($2 * 2)) ] || return 1; done; }
state() { sed -n 's/.*"state": "\([a-z]*\)".*/\1/p' "$1/status.json" 2>/dev/null; }

# ---- 1. the array ----------------------------------------------------------------------------------------
"$CLI" batch "$DIR/w/jobs.jsonl" -o "$DIR/local" "${OPTS[@]}" -q || true   # the reference, without Slurm
out=$("$CLI" batch "$DIR/w/jobs.jsonl" -o "$DIR/runs" "${OPTS[@]}" --slurm --submit --gpus-per-task 0 \
      --max-parallel 2 --time 00:10:00 --job-name aniclipart-test)
echo "$out"
job=$(echo "$out" | sed -n 's/.*submitted job \([0-9]*\).*/\1/p')
[ -n "$job" ] || fail "no job id from --submit"
grep -q -- '--gres' "$DIR/runs/slurm/batch.sbatch" && fail "CPU-only script asks for GRES"
wait_for '[ "$(state "$DIR/runs/dancer")" = done ] && [ "$(state "$DIR/runs/dog")" = done ] &&
          [ "$(state "$DIR/runs/dog2")" = done ] && [ "$(state "$DIR/runs/blank")" = failed ]' 180 ||
  fail "the array did not finish: $("$CLI" batch status "$DIR/runs")"
for id in dancer dog dog2; do
  cmp -s "$DIR/runs/$id/anim.json" "$DIR/local/$id/anim.json" || fail "$id: anim.json differs from the run without Slurm"
done
"$CLI" batch status "$DIR/runs" | tee "$DIR/status.txt"
grep -q "4 item(s): 3 done, 0 running, 1 failed" "$DIR/status.txt" || fail "batch status does not show 3 done, 1 failed"
echo "array: ok"

# ---- 2. TERM → checkpoint → requeue → resume ---------------------------------------------------------------
echo '{"id": "long", "input": "dancer.svg", "prompt": "a person dancing", "steps": 40}' > "$DIR/w/long.jsonl"
"$CLI" batch "$DIR/w/long.jsonl" -o "$DIR/local2" "${OPTS[@]}" -q
out=$("$CLI" batch "$DIR/w/long.jsonl" -o "$DIR/runs2" "${OPTS[@]}" --slurm --submit --gpus-per-task 0 --time 00:10:00)
job=$(echo "$out" | sed -n 's/.*submitted job \([0-9]*\).*/\1/p')
item="$DIR/runs2/long"
wait_for '[ "$(state "$item")" = running ] && [ -f "$item/checkpoint.json" ]' 120 || fail "the long item never ran"
scancel --full --signal=TERM "${job}_0"
wait_for '[ "$(state "$item")" = interrupted ]' 60 || fail "TERM did not checkpoint the item ($(state "$item"))"
# A requeued job waits ~120 s (BeginTime); start it sooner (not at once: a relaunch in the same second fails).
wait_for 'squeue -h -r -j "${job}_0" -o "%T %r" 2>/dev/null | grep -q "PENDING BeginTime"' 60 ||
  fail "the task was not requeued: $(squeue -h -r -j "$job" -o '%i %T %r' 2>&1)"
scontrol update JobId="${job}_0" StartTime=now+2
wait_for '[ "$(state "$item")" = done ]' 180 || fail "the requeued task did not finish ($(state "$item"))"
grep -q '"attempts": 2' "$item/status.json" || fail "expected 2 attempts: $(cat "$item/status.json")"
cmp -s "$item/anim.json" "$DIR/local2/long/anim.json" || fail "the resumed anim.json differs from an uninterrupted run"
echo "requeue: ok"
echo PASS
