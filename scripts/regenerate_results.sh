#!/usr/bin/env bash
# Regenerates every committed result under results/, each into a fresh directory, with one
# binary (a new version's results are all of that version; results/README.md). Steps run
# in the order their inputs need (D's gait before the runs that follow it, the four-pipe
# tunings before the held-out runs of their answers); name steps to run only those.
# About 65 min on the idle 2-core machine at --jobs 2 (0.12.0: 62 min; the algorithms step 25).
#   scripts/regenerate_results.sh [--wormtune PATH] [--jobs N] [STEP ...]
#   steps: reproduce gait extended sweep fourpipe follower_tune robust seeds heldout
#          follower algorithms compare claims
set -euo pipefail
cd "$(dirname "$0")/.."
W=build/cli/wormtune
jobs=2
steps=()
while [ $# -gt 0 ]; do
  case "$1" in
    --wormtune) W="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -*) echo "usage: scripts/regenerate_results.sh [--wormtune PATH] [--jobs N] [STEP ...]" >&2; exit 2 ;;
    *) steps+=("$1"); shift ;;
  esac
done
[ -x "$W" ] || { echo "regenerate_results.sh: no $W; build it with scripts/build.sh wormtune" >&2; exit 2; }
PY=/usr/bin/python3  # the plot scripts need Debian's matplotlib
say() { echo "== $* $(date +%T)" >&2; }
fresh() { rm -rf "$@"; }

reproduce() { say reproduce; fresh results/reproduce; "$W" reproduce --jobs "$jobs" --quiet; }
gait() {
  for g in configs/gait/*.yaml; do
    say "gait $g"; fresh "results/gait/$(basename "$g" .yaml)"; "$W" gait "$g" --quiet
  done
}
extended() {
  say reproduce_extended; fresh results/reproduce_extended
  "$W" reproduce configs/paper_reproduce_extended.yaml --out results/reproduce_extended --jobs "$jobs" --quiet
}
sweep() {
  for s in configs/sweep/*.yaml; do
    say "sweep $s"; fresh "results/sweep/$(basename "$s" .yaml)"; "$W" sweep "$s" --jobs "$jobs" --quiet
  done
}
fourpipe() {
  for x in sine_a shc_b shc_c; do say "tune $x"; fresh "results/tune/$x"; "$W" tune "configs/tune/$x.yaml" --jobs "$jobs" --quiet; done
}
follower_tune() {
  say "tune gait_follower"; fresh results/tune/gait_follower
  "$W" tune configs/tune/gait_follower.yaml --jobs "$jobs" --quiet
}
robust() {
  for x in shc_c shc_b sine_a gait_follower; do
    say "tune robust_$x"; fresh "results/tune/robust_$x"; "$W" tune "configs/tune/robust_$x.yaml" --jobs "$jobs" --quiet
  done
}
seeds() {  # the robust jobs' spread over the optimiser's seed
  for k in 2 3; do for x in sine_a shc_c shc_b; do
    say "tune robust_$x seed $k"; fresh "results/tune/robust_seeds/${x}_seed$k"
    "$W" tune "configs/tune/robust_$x.yaml" --set "algorithm.seed=$k" --out "results/tune/robust_seeds/${x}_seed$k" \
      --jobs "$jobs" --no-plots --quiet
  done; done
}
heldout() {  # the four-pipe answers (and D's tuned one) on the robust jobs' held-out draws
  for x in shc_c shc_b sine_a; do
    say "heldout $x"; fresh "results/tune/heldout/$x"
    $PY scripts/heldout.py "configs/tune/robust_$x.yaml" "$x" --config "results/tune/$x/best_config.yaml" \
      --jobs "$jobs" --wormtune "$W"
  done
  say "heldout gait_follower"; fresh results/tune/heldout/gait_follower
  $PY scripts/heldout.py configs/tune/robust_shc_c.yaml gait_follower \
    --config results/tune/gait_follower/best_config.yaml --jobs "$jobs" --wormtune "$W"
}
follower() {  # docs/follower.md: D against A, B, C, tuned C and the replay on 33 held-out pipes
  say follower
  $PY scripts/make_follower_heldout.py
  local tmp; tmp=$(mktemp -d)
  for p in follower_heldout follower_heldout_mu_minus20 follower_heldout_mu_plus20; do
    "$W" reproduce "configs/$p.yaml" --out "$tmp/$p" --no-plots --quiet --jobs "$jobs"
  done
  fresh results/follower
  $PY scripts/follower_table.py results/follower "$tmp"/follower_heldout*
  for c in D replay; do  # the kymographs of the paper's pipe (seed 301)
    $PY scripts/plot_run.py "$tmp/follower_heldout/${c}_seed301_narrowing" >/dev/null
    cp "$tmp/follower_heldout/${c}_seed301_narrowing/plots/kymograph.png" "results/follower/plots/kymograph_${c}_paper_narrowing.png"
  done
  rm -rf "$tmp"
}
algorithms() {
  say algorithms; fresh results/tune/algorithms
  scripts/compare_algorithms.sh --job shc_c --jobs "$jobs" --wormtune "$W"
  scripts/compare_algorithms.sh --job sine_a --jobs "$jobs" --seeds 1 --wormtune "$W"
}
compare() {
  say compare
  "$W" compare results/reproduce results/gait/paper_095Hz results/gait/paper_095Hz_margins \
    results/gait/paper_free_margins results/gait/paper_min_work_C_speed_margins \
    results/tune/sine_a results/tune/shc_b results/tune/shc_c
}
claims() {  # the tables of claim.md and robust_claim.md, to check against them (their prose is by hand)
  say claims
  $PY scripts/tune_claim.py results/tune
  $PY scripts/robust_claim.py results/tune
}

all=(reproduce gait extended sweep fourpipe follower_tune robust seeds heldout follower algorithms compare claims)
[ ${#steps[@]} -gt 0 ] || steps=("${all[@]}")
for step in "${steps[@]}"; do
  case " ${all[*]} " in *" $step "*) "$step" ;; *) echo "regenerate_results.sh: no step '$step' (${all[*]})" >&2; exit 2 ;; esac
done
say done
