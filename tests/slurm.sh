#!/usr/bin/env bash
# scripts/slurm/submit and scripts/parallel-render against a real Slurm:
#   slurm.sh TRACKLAB_BINARY SLURM_SCRIPTS_DIR
# Starts a single-node Slurm (munged, slurmctld, slurmd) with every file in a temporary
# directory and free ports, submits a plane split into 2x2 tiles x 2 sample ranges as a
# 4-task array and its afterok merge, and checks that the merged CSV's data rows and the
# EXR's channels and attributes (less provenance) equal the one-piece run's; then that a
# failing part cancels the merge. Before that, without Slurm: submit's usage errors, its
# --dry-run, and parallel-render on the same split, of the plane and of an image run. Every daemon is stopped at the end.
# Exit 77 (skipped), with one line, where Slurm cannot start: not root, or slurm-wlm and
# munge missing and not installable.
set -euo pipefail
TRACKLAB=${1:?usage: slurm.sh TRACKLAB_BINARY SLURM_SCRIPTS_DIR}
SCRIPTS=$(cd "${2:?usage: slurm.sh TRACKLAB_BINARY SLURM_SCRIPTS_DIR}" && pwd)
SUBMIT=$SCRIPTS/submit
PARALLEL=$SCRIPTS/../parallel-render
started=$(date +%s.%N)
timings=""
# phase NAME: the seconds since the last phase (or the start), for the closing line.
phase() {
    local now
    now=$(date +%s.%N)
    timings+=$(awk -v a="${phase_at:-$started}" -v b="$now" -v n="$1" 'BEGIN { printf " %s %.1f s,", n, b - a }')
    phase_at=$now
}

. "$(dirname "${BASH_SOURCE[0]}")/skip.sh" # skip: a failure under CI

# ---------------------------------------------------------------- can Slurm start here?

daemons=(munged slurmctld slurmd sbatch squeue sinfo scontrol)
missing_commands() {
    local c missing=()
    for c in "${daemons[@]}"; do
        PATH=$PATH:/usr/sbin:/sbin command -v "$c" >/dev/null || missing+=("$c")
    done
    echo "${missing[*]}"
}
# slurmd starts jobs as their user and slurmctld runs as SlurmUser: both need root here.
[ "$(id -u)" -eq 0 ] || skip_unavailable "a single-node Slurm needs root (slurmd runs jobs as their user)"
if [ -n "$(missing_commands)" ]; then
    command -v apt-get >/dev/null || skip "no $(missing_commands) and no apt-get to install slurm-wlm and munge"
    DEBIAN_FRONTEND=noninteractive timeout 300 apt-get install -y -qq slurm-wlm munge >/dev/null 2>&1 ||
        skip "installing slurm-wlm and munge failed (apt-get install -y slurm-wlm munge)"
    [ -z "$(missing_commands)" ] || skip "still missing after installing slurm-wlm and munge: $(missing_commands)"
fi
export PATH=$PATH:/usr/sbin:/sbin
[ -x "$TRACKLAB" ] || skip "no tracklab program at $TRACKLAB"
[ -x "$SUBMIT" ] || skip "no submit script at $SUBMIT"

WORK=$(mktemp -d /tmp/tracklab-slurm.XXXXXX) # short: the munge socket path is limited
chmod 755 "$WORK"
passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() {
    failed=$((failed + 1))
    echo "FAIL: $*" >&2
}
check() { # MESSAGE COMMAND...: passes if the command succeeds
    local message=$1
    shift
    if "$@"; then pass; else fail "$message"; fi
}

# stop_daemons PIDFILE...: TERM to each, then KILL to any still there after 5 s.
stop_daemons() {
    local file pid alive pids=()
    for file; do
        [ -s "$file" ] || continue
        pid=$(cat "$file")
        kill -TERM "$pid" 2>/dev/null && pids+=("$pid")
    done
    for _ in $(seq 50); do
        alive=0
        for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
        [ "$alive" -eq 1 ] || return 0
        sleep 0.1
    done
    for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null; done
    return 0
}
cleanup() {
    set +e # every step, whatever the one before did
    [ -z "${watchdog:-}" ] || kill "$watchdog" 2>/dev/null || true
    # Jobs first (nothing should be left), then the daemons in the reverse order of start.
    if [ -s "$WORK/slurm/slurmctld.pid" ]; then
        scancel --quiet --user=root 2>/dev/null || true
    fi
    stop_daemons "$WORK/slurm/slurmd.pid" "$WORK/slurm/slurmctld.pid"
    stop_daemons "$WORK/munge/munged.pid" # last: the others authenticate through it
    rm -rf "$WORK"
    [ -z "${stop_from:-}" ] || awk -v a="$stop_from" -v b="$(date +%s.%N)" \
        'BEGIN { printf "slurm: daemons stopped in %.1f s\n", b - a }'
}
trap cleanup EXIT
trap 'exit 130' INT TERM

export POCL_CACHE_DIR=${POCL_CACHE_DIR:-$WORK/pocl}
mkdir -p "$POCL_CACHE_DIR"
# csv_rows FILE: the data rows (without the '#' metadata lines).
csv_rows() { grep -v '^#' "$1"; }
# exr_header FILE: oiiotool's attribute listing of every part, less what says when, how
# long and which command (and the file name).
exr_header() {
    oiiotool -a --info -v "$1" | sed 1,2d | grep -vE \
        '^ *(tracklab\.(command|date|seconds|merged_parts|device|platform|driver)|DateTime|capDate):'
}
# exr_pixels FILE OUT: the pixels alone, bit for bit, in an uncompressed EXR whose every
# attribute is fixed, so that two such files are equal exactly when the channels are
# (-a: every part, the data part's channels included).
exr_pixels() {
    oiiotool -a --nosoftwareattrib "$1" --eraseattrib '.*' --attrib DateTime '2000:01:01 00:00:00' \
        --compression none -o "$2"
}
have_oiiotool=0
command -v oiiotool >/dev/null && have_oiiotool=1

# ---------------------------------------------------------------- the one-piece run

RUN=(--profile spike --transmittance 0.05 --size 13x11 --samples 5000 --seed 7)
mkdir -p "$WORK/one"
"$TRACKLAB" render "${RUN[@]}" -q --csv "$WORK/one/plane.csv" --exr "$WORK/one/plane.exr" ||
    { echo "slurm: the one-piece render failed"; exit 1; }
# The control: another seed must differ, or the comparisons below prove nothing.
"$TRACKLAB" render "${RUN[@]}" --seed 8 -q --exr "$WORK/one/seed8.exr" --csv "$WORK/one/seed8.csv" ||
    { echo "slurm: the one-piece render with seed 8 failed"; exit 1; }

# An image run (a view of a volume, one ray per pixel, on a majorant grid): parallel-render
# splits it as it splits a plane.
IMAGE=(--volume cloud --size 12x10 --majorant-grid 4 --samples 5000 --seed 7)
"$TRACKLAB" render "${IMAGE[@]}" -q --csv "$WORK/one/image.csv" --exr "$WORK/one/image.exr" ||
    { echo "slurm: the one-piece image render failed"; exit 1; }

# compare_outputs DIR STEM LABEL [ONE]: DIR/STEM.csv and .exr equal the one-piece run's
# ($WORK/one/ONE.*, default plane).
compare_outputs() {
    local dir=$1 stem=$2 label=$3 one=$WORK/one/${4:-plane}
    if [ -f "$dir/$stem.csv" ] && cmp -s <(csv_rows "$one.csv") <(csv_rows "$dir/$stem.csv"); then
        pass
    else
        fail "$label: the merged CSV's data rows differ from the one-piece run's (or it is missing)"
    fi
    if [ "$have_oiiotool" -eq 1 ] && [ -f "$dir/$stem.exr" ]; then
        if cmp -s <(exr_header "$one.exr") <(exr_header "$dir/$stem.exr"); then
            pass
        else
            fail "$label: EXR attributes differ: $(diff <(exr_header "$one.exr") <(exr_header "$dir/$stem.exr") | head -n 6 | tr '\n' ' ')"
        fi
        mkdir -p "$WORK/px/$label"
        if exr_pixels "$one.exr" "$WORK/px/$label/a.exr" &&
            exr_pixels "$dir/$stem.exr" "$WORK/px/$label/b.exr" &&
            cmp -s "$WORK/px/$label/a.exr" "$WORK/px/$label/b.exr"; then
            pass
        else
            fail "$label: the merged EXR's channels differ from the one-piece run's"
        fi
    elif [ "$have_oiiotool" -eq 1 ]; then
        fail "$label: no merged EXR $dir/$stem.exr"
    fi
    for f in "$stem.mean.png" "$stem.log10_variance.png"; do
        check "$label: no $f" test -s "$dir/$f"
    done
}

if [ "$have_oiiotool" -eq 1 ]; then
    mkdir -p "$WORK/px/control"
    if ! exr_pixels "$WORK/one/plane.exr" "$WORK/px/control/a.exr" ||
        ! exr_pixels "$WORK/one/seed8.exr" "$WORK/px/control/b.exr"; then
        fail "control: oiiotool cannot rewrite the EXRs"
    elif cmp -s "$WORK/px/control/a.exr" "$WORK/px/control/b.exr"; then
        fail "control: seeds 7 and 8 give the same normalised EXR: the pixel comparison is blind"
    else
        pass
    fi
else
    echo "slurm: oiiotool not found: EXRs not compared, CSVs only"
fi
if cmp -s <(csv_rows "$WORK/one/plane.csv") <(csv_rows "$WORK/one/seed8.csv"); then
    fail "control: seeds 7 and 8 give the same CSV rows"
else
    pass
fi

phase "one-piece runs"
# ---------------------------------------------------------------- submit without Slurm

# expect_usage_error MESSAGE_PART ARGS...: submit exits 2 with one line containing it.
expect_usage_error() {
    local part=$1 status=0 lines
    shift
    "$SUBMIT" "$@" >"$WORK/out" 2>"$WORK/err" || status=$?
    lines=$(wc -l <"$WORK/err")
    if [ "$status" -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -qF -- "$part" "$WORK/err"; then
        fail "submit $*: want status 2 and one line with '$part', got $status: $(cat "$WORK/err")"
    else
        pass
    fi
}
T=(--tracklab "$TRACKLAB" --gres '')
"$SUBMIT" --help >"$WORK/help" 2>&1 || true
check "submit --help: no usage" grep -q '^usage: submit render' "$WORK/help"
expect_usage_error "no mode"
expect_usage_error "unknown mode" plot --out "$WORK/x"
expect_usage_error "needs --out" render "${T[@]}" -- "${RUN[@]}"
expect_usage_error "must be NXxNY" render "${T[@]}" --out "$WORK/x" --tiles 2 -- "${RUN[@]}"
expect_usage_error "the plane is only 13x11" render "${T[@]}" --out "$WORK/x" --tiles 14x1 -- "${RUN[@]}"
expect_usage_error "only 5 chunk(s)" render "${T[@]}" --out "$WORK/x" --sample-splits 6 -- "${RUN[@]}"
expect_usage_error "--csv" render "${T[@]}" --out "$WORK/x" -- "${RUN[@]}" --csv a.csv
expect_usage_error "unknown profile" render "${T[@]}" --out "$WORK/x" -- --profile nope
expect_usage_error "not an option of 'tracklab figure'" figure "${T[@]}" --out "$WORK/x" -- --profile spike
check "a refused submission leaves no parts" test ! -e "$WORK/x/parts"

# --dry-run: the scripts, the two sbatch commands, nothing submitted.
if "$SUBMIT" render "${T[@]}" --tiles 2x2 --sample-splits 2 --tasks 4 --out "$WORK/dry" --dry-run \
    -- "${RUN[@]}" >"$WORK/dry.out" 2>&1; then
    check "dry run: no tasks.sh/merge.sh" test -x "$WORK/dry/tasks.sh" -a -x "$WORK/dry/merge.sh"
    check "dry run: not two sbatch commands" test "$(grep -c '^  sbatch ' "$WORK/dry.out")" -eq 2
    check "dry run: the merge is not afterok" grep -q -- '--dependency=afterok:' "$WORK/dry.out"
    check "dry run: not an array of 4" grep -qx '#SBATCH --array=0-3' "$WORK/dry/tasks.sh"
    if grep -q -- --gres "$WORK/dry/tasks.sh"; then fail "dry run: a GPU asked for despite --gres ''"; else pass; fi
    check "dry run: not 8 parts" test "$(grep -c ') file=parts/' "$WORK/dry/tasks.sh")" -eq 8
else
    fail "submit --dry-run failed: $(cat "$WORK/dry.out")"
fi

# parallel-render: the same split on this machine.
if [ -x "$PARALLEL" ]; then
    if "$PARALLEL" render --tracklab "$TRACKLAB" --tiles 2x2 --sample-splits 2 --jobs 2 \
        --out "$WORK/local" --name plane -- "${RUN[@]}" -q >"$WORK/local.out" 2>&1; then
        pass
        compare_outputs "$WORK/local" plane parallel-render
    else
        fail "parallel-render failed: $(tail -n 5 "$WORK/local.out")"
    fi
    if "$PARALLEL" render --tracklab "$TRACKLAB" --tiles 2x2 --sample-splits 2 --jobs 2 \
        --out "$WORK/local_image" --name image -- "${IMAGE[@]}" -q >"$WORK/local_image.out" 2>&1; then
        pass
        compare_outputs "$WORK/local_image" image parallel-render-image image
    else
        fail "parallel-render of an image failed: $(tail -n 5 "$WORK/local_image.out")"
    fi
fi

phase "checks without Slurm"
# ---------------------------------------------------------------- a single-node Slurm

S=$WORK/slurm
M=$WORK/munge
mkdir -p "$S/state" "$S/spool" "$M"
chmod 700 "$M"
dd if=/dev/urandom bs=1 count=1024 of="$M/munge.key" 2>/dev/null
chmod 0400 "$M/munge.key"
munge_args=(--key-file="$M/munge.key" --socket="$M/munge.socket" --pid-file="$M/munged.pid"
    --log-file="$M/munged.log" --seed-file="$M/munged.seed")
# munged refuses directories it finds insecure (a world-writable /tmp above them): -f.
munged "${munge_args[@]}" 2>/dev/null || munged -f "${munge_args[@]}" 2>"$WORK/munged.err" ||
    skip "munged does not start: $(head -n 1 "$WORK/munged.err")"

# free_port: a TCP port nothing listens on.
free_port() {
    local port
    for _ in $(seq 100); do
        port=$((20000 + RANDOM % 40000))
        if ! ss -Htln "sport = :$port" | grep -q .; then
            echo "$port"
            return 0
        fi
    done
    return 1
}
ctld_port=$(free_port)
slurmd_port=$(free_port)
while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
host=$(hostname -s)
# batch_sched_delay=0: Slurm otherwise waits up to 3 s before each round of batch scheduling,
# which here is most of the test's time. MinJobAge keeps the finished jobs for scontrol.
cat >"$S/slurm.conf" <<EOF
ClusterName=tracklab-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$M/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/slurmctld.log
SlurmdLogFile=$S/slurmd.log
PlugStackConfig=$S/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
MinJobAge=600
SchedulerParameters=batch_sched_delay=0
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
: >"$S/plugstack.conf"
# Every Slurm command below, and submit's sbatch, read this configuration.
export SLURM_CONF=$S/slurm.conf
slurmctld -c || skip "slurmctld does not start: $(tail -n 1 "$S/slurmctld.log" 2>/dev/null)"
slurmd || skip "slurmd does not start: $(tail -n 1 "$S/slurmd.log" 2>/dev/null)"
state=""
for _ in $(seq 100); do
    state=$(sinfo -h -o %t 2>/dev/null | head -n 1 || true)
    [ "$state" = idle ] && break
    sleep 0.2
done
[ "$state" = idle ] || skip "the Slurm node did not come up (state '$state'; see slurmd.log)"
# The daemons detach from this script, so a test killed outright (a ctest timeout: SIGKILL,
# no trap) would leave them running: a detached watchdog stops them once this shell is gone.
# shellcheck disable=SC2016 # expanded by the watchdog's own shell
setsid bash -c 'while kill -0 "$1" 2>/dev/null; do sleep 1; done
    for f in "$2/slurm/slurmd.pid" "$2/slurm/slurmctld.pid" "$2/munge/munged.pid"; do
        [ -s "$f" ] && kill -TERM "$(cat "$f")" 2>/dev/null
    done
    sleep 5
    for f in "$2/slurm/slurmd.pid" "$2/slurm/slurmctld.pid" "$2/munge/munged.pid"; do
        [ -s "$f" ] && kill -KILL "$(cat "$f")" 2>/dev/null
    done
    # The job steps (slurmstepd and what it runs) outlive slurmd: they carry its SLURM_CONF.
    for p in /proc/[0-9]*; do
        [ "${p#/proc/}" != "$$" ] && grep -qzx "SLURM_CONF=$2/slurm/slurm.conf" "$p/environ" 2>/dev/null &&
            kill -KILL "${p#/proc/}" 2>/dev/null
    done
    rm -rf "$2"' _ "$$" "$WORK" </dev/null >/dev/null 2>&1 &
watchdog=$!
phase "Slurm start"

# wait_jobs ID...: until squeue lists none of them (at most 40 s).
wait_jobs() {
    local ids
    ids=$(
        IFS=,
        echo "$*"
    )
    for _ in $(seq 200); do
        [ -z "$(squeue -h -j "$ids" -o %i 2>/dev/null)" ] && return 0
        sleep 0.2
    done
    return 1
}
# job_states ID: the states of a job (every task of an array), sorted, unique.
job_states() {
    scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sed 's/JobState=//' | sort -u | tr '\n' ' '
}

# The plane in 2x2 tiles x 2 sample ranges, 8 parts in 4 array tasks, then the merge.
if "$SUBMIT" render "${T[@]}" --tiles 2x2 --sample-splits 2 --tasks 4 --out "$WORK/run" \
    --name plane --job-name tl-test -- "${RUN[@]}" -q >"$WORK/submit.out" 2>&1; then
    pass
else
    fail "submit render failed: $(cat "$WORK/submit.out")"
fi
array_id=$(sed -n 's/^array job \([0-9]*\):.*/\1/p' "$WORK/submit.out")
merge_id=$(sed -n 's/^merge job \([0-9]*\):.*/\1/p' "$WORK/submit.out")
if [ -n "$array_id" ] && [ -n "$merge_id" ]; then
    pass
    if wait_jobs "$array_id" "$merge_id"; then pass; else fail "the jobs still run after 40 s"; fi
    check "array tasks: $(job_states "$array_id"), want COMPLETED" test "$(job_states "$array_id")" = "COMPLETED "
    check "merge job: $(job_states "$merge_id"), want COMPLETED" test "$(job_states "$merge_id")" = "COMPLETED "
    # afterok: the merge started no earlier than the last array task ended.
    last_end=$(scontrol show job "$array_id" | grep -o 'EndTime=[0-9T:-]*' | sed 's/EndTime=//' | sort | tail -n 1 || true)
    merge_start=$(scontrol show job "$merge_id" | grep -o 'StartTime=[0-9T:-]*' | sed 's/StartTime=//' || true)
    check "the merge started ($merge_start) before the array ended ($last_end)" \
        test -n "$last_end" -a -n "$merge_start" -a ! "$merge_start" \< "$last_end"
    check "not 4 task logs" test "$(find "$WORK/run/logs" -name "parts-${array_id}_*.out" | wc -l)" -eq 4
    check "no merge log" test -s "$WORK/run/logs/merge-$merge_id.out"
    check "not 8 parts" test "$(find "$WORK/run/parts" -name '*.tlp' | wc -l)" -eq 8
    check "no merged partial plane.tlp" test -s "$WORK/run/plane.tlp"
    compare_outputs "$WORK/run" plane slurm
else
    fail "submit printed no job ids: $(cat "$WORK/submit.out")"
fi

phase "split run"
# A part that fails: the array fails, so the afterok merge is cancelled and writes nothing.
cat >"$WORK/failing-tracklab" <<EOF
#!/bin/sh
# tracklab, except that the part with samples 2048:5000 of the first tile fails.
case "\$*" in *"--tile 0:6,0:5 --sample-range 2048:5000 --partial"*) echo "injected failure" >&2; exit 1 ;; esac
exec $(printf %q "$TRACKLAB") "\$@"
EOF
chmod +x "$WORK/failing-tracklab"
if "$SUBMIT" render --tracklab "$WORK/failing-tracklab" --gres '' --tiles 2x2 --sample-splits 2 \
    --out "$WORK/fail" --name plane -- "${RUN[@]}" -q >"$WORK/submit2.out" 2>&1; then
    array_id=$(sed -n 's/^array job \([0-9]*\):.*/\1/p' "$WORK/submit2.out")
    merge_id=$(sed -n 's/^merge job \([0-9]*\):.*/\1/p' "$WORK/submit2.out")
    if wait_jobs "$array_id" "$merge_id"; then pass; else fail "the failing run still runs after 40 s"; fi
    check "failing run: array $(job_states "$array_id"), want COMPLETED and FAILED" \
        test "$(job_states "$array_id")" = "COMPLETED FAILED "
    check "failing run: merge $(job_states "$merge_id"), want CANCELLED" \
        test "$(job_states "$merge_id")" = "CANCELLED "
    check "failing run: a merged CSV was written" test ! -e "$WORK/fail/plane.csv"
    check "failing run: not 7 parts" test "$(find "$WORK/fail/parts" -name '*.tlp' | wc -l)" -eq 7
else
    fail "submit (failing run) failed: $(cat "$WORK/submit2.out")"
fi

phase "failing run"
awk -v s="$started" -v e="$(date +%s.%N)" -v t="${timings%,}" 'BEGIN { printf "slurm: %.1f s:%s\n", e - s, t }'
stop_from=$(date +%s.%N)
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
