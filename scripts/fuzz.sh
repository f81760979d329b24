#!/usr/bin/env bash
# Runs each libFuzzer target (tests/fuzz/, built into BUILD by `make fuzz`) for SECONDS on a working
# copy of its seed corpus, after replaying its regression inputs (tests/fuzz/regressions/<target>/,
# crashes found earlier and fixed). Prints executions and coverage per target; exits 1 on a finding,
# which is left in BUILD/findings/<target>/ (crash-*, leak-*, timeout-*, oom-*).
#
#   scripts/fuzz.sh BUILD SECONDS TARGET...     e.g. scripts/fuzz.sh build-fuzz 30 lrc srt npz
#
# For long runs keep the machine otherwise idle: -timeout=10 takes a stall of the whole machine (seen
# during a relink of the main binary) for a hang in the target (docs/RELIABILITY.md).
set -uo pipefail
build="${1:?usage: fuzz.sh BUILD SECONDS TARGET...}"
seconds="${2:?usage: fuzz.sh BUILD SECONDS TARGET...}"
shift 2
root="$(cd "$(dirname "$0")/.." && pwd)"
status=0
printf '%-14s %8s %12s %8s %6s %s\n' target seconds execs exec/s cov result >&2
for t in "$@"; do
  bin="$build/$t-fuzz"
  seeds="$root/tests/fuzz/corpus/$t"
  work="$build/corpus/$t"
  findings="$build/findings/$t"
  mkdir -p "$work" "$findings"
  regressions=("$root/tests/fuzz/regressions/$t"/*)
  if [ -e "${regressions[0]}" ]; then
    "$bin" "${regressions[@]}" >"$build/$t-regressions.log" 2>&1 &
    pid=$!
    wait "$pid"
    replay=$?
    rm -f "/dev/shm/t2s-fuzz-$pid".*
    if [ "$replay" -ne 0 ]; then
      echo "fuzz: $t: a regression input fails again; see $build/$t-regressions.log" >&2
      status=1
      continue
    fi
  fi
  log="$build/$t.log"
  # -rss_limit_mb: a parser that needs more than 2 GiB for an input of at most 64 KiB is a finding.
  # -seed: a fixed seed (FUZZ_SEED, default 1) makes CI's short runs repeat what was run before a
  # commit; set FUZZ_SEED=0 for libFuzzer's random seed (long exploratory runs).
  "$bin" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$findings/" "$work" "$seeds" >"$log" 2>&1 &
  pid=$!
  wait "$pid"
  rc=$?
  rm -f "/dev/shm/t2s-fuzz-$pid".*  # the scratch files of targets that read a path (fuzz-support.h)
  execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
  rate=$(awk '/stat::average_exec_per_sec/ {print $2}' "$log")
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  result=ok
  if [ "$rc" -ne 0 ]; then
    result="FINDING (see $log and $findings/)"
    status=1
  fi
  printf '%-14s %8s %12s %8s %6s %s\n' "$t" "$seconds" "${execs:-?}" "${rate:-?}" "${cov:-?}" "$result" >&2
done
exit "$status"
