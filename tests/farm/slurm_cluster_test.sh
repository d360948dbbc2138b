#!/usr/bin/env bash
# `primshade submit slurm` on a real one-node Slurm cluster on localhost (docs/farm.md):
# munged, slurmctld and slurmd of Debian's munge and slurm-wlm, started here with a
# generated slurm.conf and munge key in a temporary folder (free ports, nothing of the
# system's /etc/slurm or /etc/munge used) and torn down at the end.
#
#   1. 24 frames in 4 tasks of 6 (one at a time: --sbatch-arg=--exclusive) as a video:
#      the frames are byte-identical to a one-machine `render --frames`, the encode job
#      runs after every task, the logs are named by frame range; prints the overhead of
#      a task against the one-machine run.
#   2. A task cancelled mid-frame (scancel: SIGTERM) and one killed mid-frame (SIGKILL of
#      its process, as a node failure) leave no partial frame; the same command with --skip-existing renders only the
#      missing frames (the others keep their files), identical to a one-machine run.
#   3. The cluster starts and stops in under a minute.
#
# Needs root (slurmd runs jobs as their user). Exit 77 (CTest: skipped) only where
# Slurm or munge is not installed; CI installs them (scripts/install-deps.sh) and fails
# on a skip.
#
#   tests/farm/slurm_cluster_test.sh PRIMSHADE
set -euo pipefail
primshade=$(readlink -f "$1")
mesh=/usr/share/assimp/models/PLY/Wuson.ply

missing=()
for program in munged slurmctld slurmd sbatch squeue scancel scontrol sinfo ffmpeg ffprobe python3; do
    command -v "$program" >/dev/null || missing+=("$program")
done
if ((${#missing[@]} > 0)); then
    echo "SKIPPED: Slurm is not installed here (missing ${missing[*]}): scripts/install-deps.sh installs" \
        "slurm-wlm, munge and ffmpeg" >&2
    exit 77
fi
if [[ $(id -u) != 0 ]]; then
    echo "FAIL: the one-node Slurm cluster needs root (slurmd runs each job as its user); CI runs as root" >&2
    exit 1
fi
[[ -r $mesh ]] || { echo "FAIL: $mesh missing (assimp-testmodels)" >&2; exit 1; }

fail() {
    echo "FAIL: $*" >&2
    exit 1
}
now() { date +%s.%N; }
seconds() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.2f}')" "$1" "$2"; }

# The cluster lives here; a job's environment must not point at any other one.
while read -r var; do unset "$var"; done < <(env | sed -n 's/^\(SLURM_[A-Z_]*\)=.*/\1/p')
work=$(mktemp -d /tmp/primshade-slurm.XXXXXX)
chmod 755 "$work"  # munged: every user may reach its socket
mkdir -p "$work"/{key,munge,state,spool,log}
chmod 700 "$work/key"
export SLURM_CONF=$work/slurm.conf

cluster_up=0
stop_cluster() {
    ((cluster_up)) || return 0
    scontrol shutdown >/dev/null 2>&1 || true
    local pid
    for pidfile in "$work/slurmctld.pid" "$work/slurmd.pid"; do
        pid=$(cat "$pidfile" 2>/dev/null || true)
        for _ in $(seq 200); do
            [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null || break
            sleep 0.05
        done
        if [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null; then kill -9 "$pid" 2>/dev/null || true; fi
    done
    munged --socket="$work/munge/munge.socket" --stop >/dev/null 2>&1 || true
    cluster_up=0
}
on_exit() {
    local rc=$?
    stop_cluster
    if ((rc != 0)); then
        echo "--- logs (kept in $work)" >&2
        tail -n 20 "$work"/log/*.log "$work"/*/slurm/*.log "$work"/*/slurm/*.out 2>/dev/null >&2 || true
    else
        rm -rf "$work"
    fi
}
trap on_exit EXIT

start=$(now)
dd if=/dev/urandom of="$work/key/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/key/munge.key"
munged --key-file="$work/key/munge.key" --socket="$work/munge/munge.socket" --pid-file="$work/munge/munged.pid" \
    --log-file="$work/log/munged.log" --seed-file="$work/munge/seed" || fail "munged did not start"
cluster_up=1
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
: >"$work/plugstack.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=primshade-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
PlugStackConfig=$work/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
KillWait=10
MinJobAge=3600
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
NodeName=node0 NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=node0 Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" -i || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N node0 || fail "slurmd did not start"
for _ in $(seq 300); do
    [[ $(sinfo -h -n node0 -o %T 2>/dev/null) == idle ]] && break
    sleep 0.1
done
[[ $(sinfo -h -n node0 -o %T) == idle ]] || fail "node0 is not idle: $(sinfo -h -n node0 -o '%T %E')"
started=$(now)
echo "cluster: started in $(seconds "$start" "$started") s ($(sinfo -h -o '%P %D node %c CPUs %T'))"

# Waits until none of the jobs ($1: comma-separated ids) is pending or running (at most $2 s).
wait_jobs() {
    local deadline=$(($(date +%s) + $2))
    while [[ -n $(squeue -h -j "$1" -o %i 2>/dev/null) ]]; do
        (($(date +%s) < deadline)) || fail "jobs $1 still queued after $2 s: $(squeue -j "$1")"
        sleep 0.2
    done
}
# Each task's (or job's) state, one line each: ID STATE START END.
job_states() {
    scontrol show job -o "$1" | awk '{
        for (i = 1; i <= NF; i++) { k = $i; sub(/=.*/, "", k); val = $i; sub(/^[^=]*=/, "", val); v[k] = val }
        id = ("ArrayTaskId" in v) ? v["ArrayJobId"] "_" v["ArrayTaskId"] : v["JobId"]
        print id, v["JobState"], v["StartTime"], v["EndTime"]
        delete v
    }'
}
submitted_ids() { sed -n 's/^submitted job \([0-9]*\).*/\1/p' "$1"; }
is_whole_png() { [[ $(tail -c 8 "$1" | head -c 4) == IEND ]]; }
log_time() { date -d "$1" +%s.%N; }

render=(render "$mesh" -s builtin:comic --turntable 2 --light-orbit 3)

# --- 1. 24 frames, 4 tasks, a video after them.
one=$work/one
mkdir -p "$one" "$work/film"
t0=$(now)
"$primshade" "${render[@]}" --size 160x120 --frames 0:23 -q -o "$one/f_####.png"
t1=$(now)
one_machine=$(seconds "$t0" "$t1")
echo "one machine: 24 frames in $one_machine s"

"$primshade" submit slurm --chunk 6 --time 10 --sbatch-arg=--exclusive -- "${render[@]}" --size 160x120 \
    --frames 0:23 -o "$work/film/film.mp4" >"$work/submit1.txt" 2>"$work/submit1.err" ||
    fail "submit: $(cat "$work/submit1.err")"
cat "$work/submit1.txt"
mapfile -t ids < <(submitted_ids "$work/submit1.txt")
((${#ids[@]} == 2)) || fail "expected a render and an encode job id: $(cat "$work/submit1.txt")"
grep -q "squeue -j ${ids[0]},${ids[1]}" "$work/submit1.txt" || fail "no squeue hint"
grep -q "sacct -j ${ids[0]},${ids[1]}" "$work/submit1.txt" || fail "no sacct hint"
wait_jobs "${ids[0]},${ids[1]}" 240
t2=$(now)
job_states "${ids[0]}" >"$work/states1.txt"
job_states "${ids[1]}" >>"$work/states1.txt"
cat "$work/states1.txt"
(($(grep -c ' COMPLETED ' "$work/states1.txt") == 5)) || fail "not every job COMPLETED"
frames=$work/film/film.frames
for f in $(seq 0 23); do
    name=$(printf 'film_%04d.png' "$f")
    cmp -s "$frames/$name" "$one/$(printf 'f_%04d.png' "$f")" || fail "$name differs from the one-machine frame"
done
echo "frames: 24 byte-identical to the one-machine run"
for range in 0000-0005 0006-0011 0012-0017 0018-0023; do
    [[ -s $frames/slurm/frames_$range.log ]] || fail "no log frames_$range.log"
done
count=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
    -of default=nokey=1:noprint_wrappers=1 "$work/film/film.mp4")
[[ $count == 24 ]] || fail "the video has $count frames, not 24"
# The encode job started once the last task had ended (second resolution), and the video
# is newer than every frame.
last_end=$(awk '$1 ~ /_/ {print $4}' "$work/states1.txt" | sort | tail -n 1)
encode_start=$(awk '$1 !~ /_/ {print $3}' "$work/states1.txt")
[[ ! $encode_start < $last_end ]] || fail "the encode job started at $encode_start, before the last task ended ($last_end)"
for f in "$frames"/film_*.png; do
    [[ ! $f -nt $work/film/film.mp4 ]] || fail "$f is newer than the video"
done
echo "video: 24 frames, encoded at $encode_start after the last task ended at $last_end"
# The overhead of a task: the tasks ran one at a time (--exclusive), each a fresh process
# (start, GL context, mesh, programs) for 6 of the 24 frames.
task_sum=0
for range in 0000-0005 0006-0011 0012-0017 0018-0023; do
    log=$frames/slurm/frames_$range.log
    begin=$(sed -n 's/^== \(\S*\) job .*attempt 1$/\1/p' "$log" | head -n 1)
    end=$(sed -n 's/^== \(\S*\) frames .* done$/\1/p' "$log" | head -n 1)
    [[ -n $begin && -n $end ]] || fail "$log lacks its start and end lines"
    d=$(seconds "$(log_time "$begin")" "$(log_time "$end")")
    task_sum=$(python3 -c "print(f'{$task_sum + $d:.2f}')")
done
overhead=$(python3 -c "print(f'{($task_sum - $one_machine) / 3:.2f}')")
echo "farm: 4 tasks took $task_sum s together against $one_machine s on one machine: $overhead s overhead per" \
    "task; submit to video $(seconds "$t1" "$t2") s"

# --- 2. Tasks cancelled mid-frame, then resumed with --skip-existing.
cut=$work/cut
mkdir -p "$cut" "$work/one2"
# Heavy enough that a task is still rendering when the cancel reaches it (Slurm's signal
# takes a few tenths of a second): about 0.25 s a frame on the 2-core VM, 1.3 s left of a
# task after its first frame.
heavy=(--size 640x480 --samples 16 --frames 0:11)
"$primshade" submit slurm --chunk 6 -- "${render[@]}" "${heavy[@]}" -o "$cut/c_####.png" >"$work/submit2.txt" 2>/dev/null ||
    fail "submit 2"
job=$(submitted_ids "$work/submit2.txt")
# Once a task has written its first frame it is rendering the next: stop it then, task 0
# hard (SIGKILL), task 1 as scancel does (SIGTERM: it finishes the frame being written).
wait_file() {
    local deadline=$(($(date +%s) + 120))
    until [[ -e $1 ]]; do
        (($(date +%s) < deadline)) || fail "no $1 in 120 s"
        sleep 0.02
    done
}
tool=$(dirname "$(readlink -f "$primshade")")/primshade-cli
# SIGKILL to a task's primshade, as when its node dies (Slurm's own cancel is SIGTERM first).
hard_kill() {
    local id pid killed=0
    id=$(squeue -h -j "$1" -o %A)
    for pid in $(scontrol listpids "$id" | awk 'NR > 1 {print $1}'); do
        # `primshade` starts the tool, primshade-cli beside it, in its place (exec).
        if [[ $(readlink -f "/proc/$pid/exe" 2>/dev/null) == "$tool" ]]; then
            kill -9 "$pid" && killed=1
        fi
    done
    ((killed)) || fail "no primshade process of task $1 to kill"
}
wait_file "$cut/c_0000.png"
hard_kill "${job}_0"
wait_file "$cut/c_0006.png"
scancel "${job}_1"
wait_jobs "$job" 60
# SIGTERM reaches the task's shell too, which ends at once: Slurm's proctrack/linuxproc then
# loses the tool (reparented) while it finishes its frame. Wait for it to have written it.
deadline=$(($(date +%s) + 60))
while pgrep -f -- "-o $cut/c_####.png" >/dev/null; do
    (($(date +%s) < deadline)) || fail "a stopped task's primshade still runs after 60 s"
    sleep 0.1
done
job_states "$job" | tee "$work/states2.txt"
grep -q ' COMPLETED ' "$work/states2.txt" && fail "a task completed before it was stopped: make the frames heavier"
before=()
for f in "$cut"/c_*.png; do
    is_whole_png "$f" || fail "$f is a partial frame"
    before+=("$(basename "$f") $(stat -c %.9Y "$f")")
done
((${#before[@]} < 12)) || fail "every frame was there after the cancel"
leftover=$(find "$cut" -maxdepth 1 -name '.*.tmp' | wc -l)
echo "cancelled: ${#before[@]} whole frames of 12 ($(cd "$cut" && echo c_*.png)), $leftover hidden temporaries"
# What a kill during a frame's write leaves (a hidden temporary, never the frame's name)
# whether or not this kill hit a write: the resume removes it.
for f in $(seq 0 11); do
    name=$(printf 'c_%04d.png' "$f")
    if [[ ! -e $cut/$name ]]; then
        head -c 100 "$work/one/f_0000.png" >"$cut/.$name.primshade-999999-0.tmp"
        break
    fi
done
"$primshade" submit slurm --chunk 6 -- "${render[@]}" "${heavy[@]}" -o "$cut/c_####.png" --skip-existing \
    >"$work/submit3.txt" 2>/dev/null || fail "submit 3"
job3=$(submitted_ids "$work/submit3.txt")
wait_jobs "$job3" 240
(($(job_states "$job3" | grep -c ' COMPLETED ') == 2)) || fail "the resumed tasks did not complete"
"$primshade" "${render[@]}" "${heavy[@]}" -q -o "$work/one2/c_####.png"
for f in $(seq 0 11); do
    name=$(printf 'c_%04d.png' "$f")
    cmp -s "$cut/$name" "$work/one2/$name" || fail "$name differs from the one-machine frame"
done
for entry in "${before[@]}"; do
    read -r name mtime <<<"$entry"
    [[ $(stat -c %.9Y "$cut/$name") == "$mtime" ]] || fail "$name was rendered again"
done
[[ -z $(find "$cut" -maxdepth 1 -name '.*.tmp') ]] || fail "temporaries left after the resume"
rendered=$(($(grep -h '^wrote ' "$cut"/slurm/frames_*.log | sed -n 's/.*(\([0-9]*\) frames\{0,1\} at .*/\1/p' |
    paste -sd+)))
((rendered == 12 - ${#before[@]})) || fail "the resume rendered $rendered frames, not the $((12 - ${#before[@]})) missing"
echo "resumed: $rendered missing frames rendered, ${#before[@]} kept; all 12 identical to one machine"

# --- 3. Teardown, and the cluster's own time.
t3=$(now)
stop_cluster
t4=$(now)
total=$(seconds "$start" "$started")
echo "cluster: stopped in $(seconds "$t3" "$t4") s"
python3 -c "import sys; sys.exit(0 if $total + $(seconds "$t3" "$t4") < 60 else 1)" ||
    fail "starting and stopping the cluster took a minute or more"
echo "slurm cluster test: ok"
