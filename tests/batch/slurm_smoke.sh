#!/usr/bin/env bash
# slurm_smoke.sh -- prove the single-node Slurm fixture (slurm_cluster.sh):
#   1. start a cluster in a temp dir;
#   2. a 4-task job array (--array=0-3%2) whose tasks record
#      SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT; at most 2 run at once;
#   3. TERM handling: `scancel --signal=TERM` alone never reaches a batch
#      script; `scancel --full --signal=TERM` does; `--requeue` alone does not
#      requeue a TERM'd job; a job that runs `scontrol requeue` on itself from
#      its TERM trap comes back with SLURM_RESTART_COUNT=1 and its checkpoint;
#   4. stop the cluster. Prints PASS and the phase timings.
# Needs root and Debian's slurm-wlm (exits 77 without them).
# Usage: slurm_smoke.sh [--keep]   (--keep leaves the temp dir for a look)
set -euo pipefail

HERE=$(cd "$(dirname "$0")" && pwd)
CLUSTER=$HERE/slurm_cluster.sh
KEEP=0
[ "${1:-}" = --keep ] && KEEP=1

now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
fail() {
    echo "FAIL: $*" >&2
    "$CLUSTER" status "$DIR" >&2 || true
    for f in "$DIR"/out/*.log; do [ -f "$f" ] && { echo "== $f" >&2; cat "$f" >&2; }; done
    tail -n 30 "$DIR"/log/slurmctld.log >&2 || true
    exit 1
}

# Exit 77 (ctest SKIP_RETURN_CODE) where the fixture cannot run at all.
skip() { echo "SKIP: $*"; exit 77; }
[ "$(id -u)" = 0 ] || skip "needs root (SlurmUser=root)"
for b in /usr/sbin/slurmctld /usr/sbin/slurmd; do
    [ -x "$b" ] || skip "$b missing: apt-get install --no-install-recommends slurm-wlm"
done
command -v sbatch >/dev/null || skip "sbatch missing: apt-get install slurm-client"

T_ALL=$(now)
DIR=$(mktemp -d /tmp/aniclipart-slurm.XXXXXX)
cleanup() {
    "$CLUSTER" stop "$DIR" || true
    if [ "$KEEP" = 1 ]; then echo "kept $DIR" >&2; else rm -rf "$DIR"; fi
}
trap cleanup EXIT
mkdir -p "$DIR/out"
OUT=$DIR/out

# --- 1. start --------------------------------------------------------------------
T=$(now)
eval "$("$CLUSTER" start "$DIR" | tail -n 1)"
T_START=$(since "$T")
[ "$SLURM_CONF" = "$DIR/slurm.conf" ] || fail "start did not export SLURM_CONF"
echo "cluster up in ${T_START}s: $(sinfo -h -N -o '%N %T %C')"

# state ID: the job's (or array task's) state, empty once it left the queue.
state() { squeue -h -j "$1" -o '%T' 2>/dev/null | head -n 1 || true; }
reason() { squeue -h -j "$1" -o '%r' 2>/dev/null | head -n 1 || true; }
# wait_until SECONDS CMD...: poll CMD every 0.2 s.
wait_until() {
    local limit=$1 t0
    shift
    t0=$(date +%s)
    until "$@"; do
        [ $(($(date +%s) - t0)) -lt "$limit" ] || return 1
        sleep 0.2
    done
}
queue_empty_for() { [ -z "$(squeue -h -r -j "$1" -o %i 2>/dev/null || true)" ]; }
is_running() { [ "$(state "$1")" = RUNNING ]; }
file_has() { grep -q "$2" "$1" 2>/dev/null; }

# --- 2. array of 4, at most 2 at a time ------------------------------------------
cat >"$DIR/array.sh" <<EOF
#!/bin/bash
f=$OUT/task_\$SLURM_ARRAY_TASK_ID
echo "\$SLURM_ARRAY_TASK_ID \$SLURM_ARRAY_TASK_COUNT \${SLURM_RESTART_COUNT:-0}" > \$f.tmp
echo "start \$(date +%s.%N)" >> \$f.tmp
sleep 2
echo "end \$(date +%s.%N)" >> \$f.tmp
mv \$f.tmp \$f
EOF
T=$(now)
AJ=$(sbatch --parsable --array=0-3%2 --requeue --signal=B:TERM@5 \
    -J smoke-array -o "$OUT/array-%A_%a.out" "$DIR/array.sh")
echo "array job $AJ submitted"
wait_until 60 queue_empty_for "$AJ" || fail "array $AJ not done in 60s"
four_files() { [ "$(find "$OUT" -name 'task_?' | wc -l)" = 4 ]; }
wait_until 5 four_files ||
    fail "array: $(ls "$OUT")"
T_ARRAY=$(since "$T")
for i in 0 1 2 3; do
    read -r id count restarts <"$OUT/task_$i"
    [ "$id $count $restarts" = "$i 4 0" ] || fail "task_$i says '$id $count $restarts'"
done
# At most 2 tasks overlapped (%2).
maxpar=$(for i in 0 1 2 3; do
    awk '/^start/ { s = $2 } /^end/ { print s, "+1"; print $2, "-1" }' "$OUT/task_$i"
done | sort -n | awk '{ c += $2; if (c > m) m = c } END { print m }')
[ "$maxpar" -le 2 ] || fail "array ran $maxpar tasks at once (limit %2)"
echo "array of 4 done in ${T_ARRAY}s (max $maxpar at once)"

# --- 3a. TERM delivery without requeue ------------------------------------------
# The script traps TERM, keeps a checkpoint counter and exits 0.
cat >"$DIR/term.sh" <<EOF
#!/bin/bash
log=$OUT/term_\$SLURM_JOB_ID.log
echo "start restart=\${SLURM_RESTART_COUNT:-0}" >> \$log
on_term() {
    echo "got TERM" >> \$log
    echo \$(( \$(cat $OUT/ckpt_\$SLURM_JOB_ID 2>/dev/null || echo 0) + 1 )) > $OUT/ckpt_\$SLURM_JOB_ID
    exit 0
}
trap on_term TERM
sleep 300 &     # a child in the background + wait: the trap runs at once
wait \$!
echo "slept to the end" >> \$log
EOF
T=$(now)
J1=$(sbatch --parsable --requeue -J smoke-term -o "$OUT/term-%j.out" "$DIR/term.sh")
wait_until 30 file_has "$OUT/term_$J1.log" start || fail "job $J1 did not start"
# (i) plain `scancel --signal=TERM` signals job *steps* only: a batch script
#     with no srun steps never sees it.
scancel --signal=TERM "$J1"
sleep 2
is_running "$J1" || fail "job $J1 stopped after a plain scancel --signal=TERM"
! file_has "$OUT/term_$J1.log" "got TERM" || fail "plain scancel --signal=TERM reached the batch shell"
echo "plain 'scancel --signal=TERM': not delivered to the batch script (job still running)"
# (ii) --full delivers it to the batch shell and all its children.
scancel --full --signal=TERM "$J1"
wait_until 20 queue_empty_for "$J1" || fail "job $J1 still queued after TERM: $(state "$J1")"
sleep 1
[ "$(grep -c '^start' "$OUT/term_$J1.log")" = 1 ] || fail "job $J1 ran again"
file_has "$OUT/term_$J1.log" "got TERM" || fail "job $J1 never got TERM"
[ "$(cat "$OUT/ckpt_$J1")" = 1 ] || fail "job $J1 checkpoint"
echo "'scancel --full --signal=TERM': trap ran, job ended, --requeue alone did NOT requeue it"

# --- 3b. self-requeue from the TERM trap, in a job array --------------------------
# In an array, SLURM_JOB_ID of one task equals SLURM_ARRAY_JOB_ID, and
# `scontrol requeue <ARRAY_JOB_ID>` means the WHOLE array: always name the
# task as ARRAYID_TASKID.
cat >"$DIR/requeue.sh" <<EOF
#!/bin/bash
me=\${SLURM_ARRAY_JOB_ID}_\${SLURM_ARRAY_TASK_ID}
log=$OUT/rq_\$SLURM_ARRAY_TASK_ID.log
ckpt=$OUT/rq_ckpt_\$SLURM_ARRAY_TASK_ID
n=\$(cat \$ckpt 2>/dev/null || echo 0)
echo "start \$me job=\$SLURM_JOB_ID restart=\${SLURM_RESTART_COUNT:-unset} ckpt=\$n" >> \$log
on_term() {
    # Requeueing a running job makes Slurm TERM it (then KILL after KillWait):
    # ignore that second TERM, or this trap runs again in the middle.
    trap '' TERM
    echo "got TERM" >> \$log
    echo \$((n + 1)) > \$ckpt       # checkpoint first, then requeue
    scontrol requeue "\$me" >> \$log 2>&1 && echo "requeued \$me" >> \$log
    exit 0
}
trap on_term TERM
if [ "\$n" -gt 0 ]; then echo "resumed from ckpt=\$n" >> \$log; exit 0; fi
if [ "\$SLURM_ARRAY_TASK_ID" = 0 ]; then sleep 4; echo "done" >> \$log; exit 0; fi
sleep 300 &
wait \$!
EOF
J2=$(sbatch --parsable --array=0-1 --requeue -J smoke-requeue -o "$OUT/rq-%A_%a.out" "$DIR/requeue.sh")
wait_until 30 file_has "$OUT/rq_1.log" start || fail "array $J2 task 1 did not start"
scancel --full --signal=TERM "${J2}_1"
# After a requeue Slurm holds the job back: BeginTime = now + ~120 s.
held_on_begin() { [ "$(reason "$1")" = BeginTime ]; }
wait_until 20 held_on_begin "${J2}_1" ||
    fail "task ${J2}_1 not pending on BeginTime: $(state "${J2}_1") $(reason "${J2}_1")"
echo "requeued task ${J2}_1 pending, StartTime=$(squeue -h -j "${J2}_1" -o %S); moving it to now+2s"
# Not StartTime=now: slurmd revoked the job's old credential at the requeue
# (1 s resolution); a relaunch within that same second is killed with "Job
# credential revoked" (exit 1, and the task is lost, not requeued again).
scontrol update JobId="${J2}_1" StartTime=now+2
wait_until 60 queue_empty_for "$J2" || fail "array $J2 not done"
sleep 0.5
T_TERM=$(since "$T")
grep -q "^start ${J2}_1 .*restart=unset ckpt=0" "$OUT/rq_1.log" || fail "task 1 first run"
grep -q "^requeued ${J2}_1" "$OUT/rq_1.log" || fail "task 1 did not requeue itself"
[ "$(grep -c '^got TERM' "$OUT/rq_1.log")" = 1 ] || fail "task 1 trap ran more than once"
grep -q "^start ${J2}_1 .*restart=1 ckpt=1" "$OUT/rq_1.log" || fail "task 1 rerun (SLURM_RESTART_COUNT=1)"
file_has "$OUT/rq_1.log" "resumed from ckpt=1" || fail "task 1 did not resume"
[ "$(grep -c '^start' "$OUT/rq_0.log")" = 1 ] || fail "task 0 was disturbed"
! file_has "$OUT/rq_0.log" "got TERM" || fail "task 0 got TERM"
file_has "$OUT/rq_0.log" '^done$' || fail "task 0 did not finish"
echo "self-requeue from TERM trap: task reran with SLURM_RESTART_COUNT=1 and resumed from its checkpoint; sibling untouched"

# --- 4. stop -----------------------------------------------------------------------
T=$(now)
"$CLUSTER" stop "$DIR"
T_STOP=$(since "$T")
for f in slurmctld slurmd; do [ ! -e "$DIR/$f.pid" ] || fail "$f pid file left"; done
echo "timings: start ${T_START}s, array-of-4 ${T_ARRAY}s, TERM/requeue ${T_TERM}s, stop ${T_STOP}s, total $(since "$T_ALL")s"
echo PASS
