#!/usr/bin/env bash
# A checkpointed run stopped by SIGINT, SIGTERM or killed outright (SIGKILL) and resumed
# from its checkpoint alone (or with the run's options) reaches the run's samples and takes
# its remaining snapshots, with the same data rows as an uninterrupted run; a finished run resumed with more samples equals a
# run of that many; snapshots equal the runs they are prefixes of; a checkpoint never gets
# overwritten by a run it does not belong to, and a full disk keeps the previous checkpoint
# whole. Every render's status is checked and no row set compared is empty.
. "$(dirname "$0")/lib.sh"
run=(render --quiet --profile bump --transmittance 0.05 --size 16x16 --seed 4)
# 40 rounds of one chunk (1024 samples), each followed, in checkpointed runs, by a pause of
# 0.05 s (the test hook TRACKLAB_TEST_ROUND_PAUSE): some 2 s in all, so the run is still
# going when its first checkpoint (after 0.1 s) is seen, polled every 0.1 s, and the signal
# sent; runs without checkpoints take a fraction of a second.
samples=40000
long=("${run[@]}" --samples $samples --batch 1 --snapshots pow2) # 7 snapshots, most taken after a resume
export TRACKLAB_TEST_ROUND_PAUSE=0.05

# same_rows A B: both CSVs have data rows (more than the header), and the same ones.
same_rows() {
    [ "$(csv_rows "$1" | wc -l)" -gt 1 ] && cmp -s <(csv_rows "$1") <(csv_rows "$2")
}

"$TRACKLAB" "${long[@]}" --csv "$WORK/whole.csv" || fail "the uninterrupted run"

# stop_midway SIGNAL CHECKPOINT: starts the long run with checkpoints every 0.1 s and sends
# SIGNAL as soon as the first is there; the run must die of it.
stop_midway() {
    local signal=$1 checkpoint=$2
    "$TRACKLAB" "${long[@]}" --checkpoint "$checkpoint" --checkpoint-every 0.1 \
        --csv "$WORK/never.csv" 2>/dev/null &
    local pid=$! waited=0
    until [ -s "$checkpoint" ] || [ $waited -ge 300 ]; do
        sleep 0.1
        waited=$((waited + 1))
    done
    kill -"$signal" "$pid"
    wait "$pid"
    local status=$?
    [ "$status" -eq $((128 + $(kill -l "$signal"))) ] ||
        fail "SIG$signal: the stopped run exited $status"
}

# resumed SIGNAL ARGS...: resumes with ARGS and compares with the uninterrupted run: the
# rows, and the metadata of the whole run (samples, no partial sample range).
resumed() {
    local signal=$1 csv="$WORK/resumed_$1.csv"
    shift
    if ! "$TRACKLAB" "$@" --csv "$csv"; then
        fail "SIG$signal: resuming with $* failed"
    elif ! same_rows "$csv" "$WORK/whole.csv"; then
        fail "SIG$signal: resumed with $*, the rows differ from the uninterrupted run's"
    elif [ "$(csv_meta "$csv" samples)" != "$samples" ] || [ -n "$(csv_meta "$csv" sample_range)" ]; then
        fail "SIG$signal: resumed with $*, the metadata says samples $(csv_meta "$csv" samples)," \
            "sample_range $(csv_meta "$csv" sample_range)"
    else
        pass
    fi
}

set -m
for signal in INT TERM KILL; do
    checkpoint="$WORK/$signal.tlp"
    stop_midway "$signal" "$checkpoint"
    [ -e "$WORK/never.csv" ] && fail "SIG$signal: the stopped run wrote its CSV"
    held=$(grep -ao '"sample_end": *[0-9]*' "$checkpoint" | tr -dc 0-9)
    [ -n "$held" ] && [ "$held" -lt "$samples" ] || fail "SIG$signal: the checkpoint holds '$held' samples"
    cp "$checkpoint" "$WORK/copy.tlp"
    # The README's usage: the checkpoint alone; then --samples as the run's (consistent).
    resumed "$signal" render --quiet --resume "$checkpoint"
    [ "$signal" = INT ] && resumed "$signal" render --quiet --resume "$WORK/copy.tlp" --samples "$samples"
    [ "$signal" = KILL ] && resumed "$signal" "${long[@]}" --resume "$WORK/copy.tlp" \
        --checkpoint "$WORK/copy.tlp"
done
set +m

# Progressive refinement: 4096 samples, then on to 9000.
"$TRACKLAB" "${run[@]}" --samples 4096 --partial "$WORK/first.tlp" || fail "the first run"
if "$TRACKLAB" "${run[@]}" --samples 9000 --resume "$WORK/first.tlp" --csv "$WORK/refined.csv" &&
    "$TRACKLAB" "${run[@]}" --samples 9000 --csv "$WORK/direct.csv" &&
    same_rows "$WORK/refined.csv" "$WORK/direct.csv"; then
    pass
else
    fail "refined to 9000 differs from a run of 9000"
fi

# Snapshots are prefixes: the rows at 4096 equal a 4096-sample run's.
rows=$((16 * 16)) # 1024, 2048, 4096 and 8192, then the final 9000
if "$TRACKLAB" "${run[@]}" --samples 9000 --snapshots pow2 --csv "$WORK/snapshots.csv" &&
    "$TRACKLAB" "${run[@]}" --samples 4096 --csv "$WORK/n4096.csv" &&
    [ "$(csv_rows "$WORK/snapshots.csv" | wc -l)" -eq $((1 + 5 * rows)) ] &&
    cmp -s <(csv_rows "$WORK/snapshots.csv" | sed -n "$((2 + 2 * rows)),$((1 + 3 * rows))p") \
        <(csv_rows "$WORK/n4096.csv" | tail -n "$rows"); then
    pass
else
    fail "the snapshot at 4096 samples differs from a 4096-sample run"
fi

# Refusals: another run's checkpoint, an existing checkpoint without --resume, a path that
# cannot be written; the existing checkpoint stays as it was.
cp "$WORK/first.tlp" "$WORK/kept.tlp"
expect_status 2 "belongs to another run: another seed (4, not 5)" -- "${run[@]}" --seed 5 \
    --samples 9000 --resume "$WORK/first.tlp" --csv out.csv
expect_status 2 "already exists: continue it with --resume" -- "${run[@]}" --samples 4096 \
    --checkpoint "$WORK/first.tlp" --csv out.csv
expect_status 2 "directory does not exist" -- "${run[@]}" --samples 4096 \
    --checkpoint "$WORK/missing/ck.tlp" --csv out.csv
if cmp -s "$WORK/first.tlp" "$WORK/kept.tlp"; then pass; else fail "a refused run changed the checkpoint"; fi

# --resume alone takes the run from the file: the same data rows as one run, further with
# --samples; an option that would define another run is refused.
if "$TRACKLAB" render --quiet --estimator weighted-delta --profile spike --transmittance 0.05 \
    --size 8x6 --samples 4096 --seed 3 --partial "$WORK/half.tlp" &&
    "$TRACKLAB" render --quiet --resume "$WORK/half.tlp" --samples 8192 --csv "$WORK/resumed.csv" &&
    "$TRACKLAB" render --quiet --estimator weighted-delta --profile spike --transmittance 0.05 \
        --size 8x6 --samples 8192 --seed 3 --csv "$WORK/whole.csv" &&
    same_rows "$WORK/resumed.csv" "$WORK/whole.csv"; then
    pass
else
    fail "--resume without the run's options differs from one run"
fi
expect_status 2 "takes the run from the file: drop --seed" -- render --resume "$WORK/half.tlp" \
    --seed 4 --csv out.csv

# A full disk while checkpointing keeps the previous checkpoint: once the first checkpoint
# is written, the rest of a small tmpfs is filled (mounting needs root). The last checkpoint
# cannot be written either, which fails the run (exit 1, no outputs): it is the run's result.
disk="$WORK/disk" && mkdir -p "$disk"
if mount -t tmpfs -o size=4m tmpfs "$disk" 2>/dev/null; then
    "$TRACKLAB" "${long[@]}" --checkpoint "$disk/ck.tlp" --checkpoint-every 0.2 \
        --partial "$WORK/full_disk_final.tlp" 2>"$WORK/disk.err" &
    pid=$! waited=0
    until [ -s "$disk/ck.tlp" ] || [ $waited -ge 300 ]; do
        sleep 0.1
        waited=$((waited + 1))
    done
    cp "$disk/ck.tlp" "$WORK/first_checkpoint.tlp"
    dd if=/dev/zero of="$disk/filler" bs=4k 2>/dev/null
    wait "$pid"
    status=$?
    rm -f "$disk/filler"
    if [ "$status" -eq 1 ] && grep -q "cannot write the checkpoint" "$WORK/disk.err" &&
        [ "$(tail -n 1 "$WORK/disk.err")" = "tracklab: cannot write the checkpoint $disk/ck.tlp: No space left on device; it holds an earlier state of the run" ] &&
        cmp -s "$disk/ck.tlp" "$WORK/first_checkpoint.tlp" && [ ! -e "$WORK/full_disk_final.tlp" ] &&
        "$TRACKLAB" merge --quiet "$disk/ck.tlp" --csv "$WORK/from_checkpoint.csv"; then
        pass
    else
        fail "full disk: status $status, $(head -n 3 "$WORK/disk.err"), last: $(tail -n 1 "$WORK/disk.err"); the checkpoint $(ls -la "$disk")"
    fi
    umount "$disk"
else
    echo "full-disk case skipped: cannot mount a small tmpfs here (needs root)"
fi
finish
