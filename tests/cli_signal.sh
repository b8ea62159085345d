#!/usr/bin/env bash
# SIGINT and SIGTERM stop a run after the current step with exit code 130 or 143, and
# leave a complete frame series behind: every frame the .pvd lists exists and is whole.
set -u
isph=$1
work=$2
rm -rf "$work" && mkdir -p "$work"
for sig in INT TERM; do
  out="$work/$sig"
  "$isph" run revolving-tank --quiet --set output.frame_interval=0.01 --out "$out" 2> "$work/$sig.err" &
  pid=$!
  # Wait for the first frames, then signal.
  for _ in $(seq 1 100); do [ -f "$out/frames/00002.vtp" ] && break; sleep 0.1; done
  kill -s "$sig" "$pid"
  wait "$pid"
  rc=$?
  want=$([ "$sig" = INT ] && echo 130 || echo 143)
  [ "$rc" = "$want" ] || { echo "SIG$sig: exit code $rc, expected $want"; cat "$work/$sig.err"; exit 1; }
  grep -q "stopped by signal" "$work/$sig.err" || { echo "SIG$sig: no message"; exit 1; }
  grep -q "</VTKFile>" "$out/frames.pvd" || { echo "SIG$sig: frames.pvd is not complete"; exit 1; }
  for f in $(grep -o 'file="[^"]*"' "$out/frames.pvd" | cut -d'"' -f2); do
    [ -f "$out/$f" ] || { echo "SIG$sig: $f listed but missing"; exit 1; }
    tail -c 20 "$out/$f" | grep -q "</VTKFile>" || { echo "SIG$sig: $f is truncated"; exit 1; }
  done
  ls "$out/frames" | grep -q tmp && { echo "SIG$sig: a temporary file was left"; exit 1; }
  echo "SIG$sig: exit $rc, $(grep -c 'file=' "$out/frames.pvd") frames listed, all complete"
done
