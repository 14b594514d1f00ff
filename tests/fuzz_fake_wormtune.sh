#!/bin/sh
# A wormtune that misbehaves as FAKE_WORMTUNE says, to check that tests/fuzz_configs.py
# catches each kind of failure: crash, hang, exit1, nan (in summary.json), unnamed (an
# exit 2 whose message names no file), nofile (exit 0 without summary.json), forgetful (a
# tune whose every run writes another tune.json, as a resume that lost its log would; a
# reproduce whose every run writes another run summary under the same comparison.json, as
# a resume that reused an edited run would).
if [ "$1" = "--help" ]; then
  printf 'Subcommands:\n  simulate    one run\n  reproduce   a plan\n'
  [ "$FAKE_WORMTUNE" = forgetful ] && printf '  tune        a tuning\n'
  exit 0
fi
command=$1 job=$2
while [ $# -gt 0 ]; do [ "$1" = "--out" ] && out=$2; shift; done
case "$FAKE_WORMTUNE" in
  crash) kill -SEGV $$ ;;
  hang) exec sleep 30 ;;
  exit1) exit 1 ;;
  nan) mkdir -p "$out" && echo '{"speed_mps": NaN}' > "$out/summary.json" && echo '{}' > "$out/comparison.json" ;;
  unnamed) echo "error: something is wrong" >&2; exit 2 ;;
  named) echo "error: $job:3: sim.dt_max_s: must be > 0" >&2; exit 2 ;;
  nofile) ;;
  forgetful) if [ "$command" = reproduce ]; then
               mkdir -p "$out/C_seed1" && echo '{}' > "$out/comparison.json" && printf 't_s\n0\n1\n' > "$out/C_seed1/series.csv" &&
                 echo "{\"session\": \"$(date +%s%N)\"}" > "$out/C_seed1/summary.json"
             else
               mkdir -p "$out" && printf 'index,checksum\n0,x\n' > "$out/evaluations.csv" &&
                 echo "{\"session\": \"$(date +%s%N)\"}" > "$out/tune.json"
             fi ;;
esac
