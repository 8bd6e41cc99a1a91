#!/usr/bin/env bash
# A run stopped by SIGINT or SIGTERM, or one that runs out of disk space, leaves no output
# file.
. "$(dirname "$0")/lib.sh"

# Job control, so that the background job does not start with SIGINT ignored.
set -m
for signal in INT TERM; do
    dir="$WORK/interrupted_$signal" && mkdir -p "$dir"
    "$TRACKLAB" render --quiet --profile spike --size 64x64 --samples 100000000 \
        --csv "$dir/out.csv" --exr "$dir/out.exr" --png "$dir/out" 2>"$WORK/stderr" &
    pid=$!
    sleep 2
    kill -"$signal" "$pid"
    wait "$pid"
    status=$?
    if [ "$status" -ge 128 ] && [ -z "$(ls -A "$dir")" ]; then
        pass
    else
        fail "SIG$signal: status $status, files: $(ls -A "$dir")"
    fi
done
set +m

# Full disk: a 16 KiB file system cannot hold the outputs (the mount needs root).
disk="$WORK/disk" && mkdir -p "$disk"
if ! mount -t tmpfs -o size=16k tmpfs "$disk" 2>/dev/null; then
    echo "full-disk case skipped: cannot mount a small tmpfs here (needs root)"
    finish
    exit
fi
"$TRACKLAB" render --quiet --profile bump --size 64x64 --samples 16 --csv "$disk/out.csv" \
    --exr "$disk/out.exr" 2>"$WORK/stderr"
status=$?
files=$(ls -A "$disk")
umount "$disk"
if [ "$status" -eq 1 ] && [ -z "$files" ] && grep -q "No space left on device" "$WORK/stderr"; then
    pass
else
    fail "full disk: status $status, files '$files', stderr: $(cat "$WORK/stderr")"
fi
finish
