#!/usr/bin/env bash
# Runs every experiment behind docs/REPRODUCTION.md: the paper's Figures 5, 6 (coarse grids),
# 8, 9 (eg against the benchmark at 16 pairs of its margins), 10 and 11, the single-team
# missions of Section 4.5, the readings (footprint and ties, the authors' platform preset,
# the platform's sensing on Figures 5, 6, 8, 9, 10 and 11) and the sparse map's density
# sweep, into OUT (default results/).
# Each experiment writes OUT/<name>/{runs.csv,summary.json,plots/}; a second call resumes
# what an interrupted one left (--resume) and skips what is complete.
# Usage: scripts/reproduce.sh [OUT] [extra hgsim experiment flags, e.g. --jobs 2]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results}
shift || true
extra=("$@")
extra_runs=no
for flag in ${extra[@]+"${extra[@]}"}; do
  case $flag in --runs | --runs=* | -n | -n*) extra_runs=yes ;; esac
done
cargo build --release --quiet --bin hgsim
hgsim=./target/release/hgsim
mkdir -p "$out"

experiment() { # NAME FILE [hgsim experiment flags for this one]
  local name=$1 file=$2
  shift 2
  local own=()
  while [ $# -gt 0 ]; do # a --runs given on this script's command line wins over the file's own
    if [ "$1" = --runs ] && [ "$extra_runs" = yes ]; then shift 2; continue; fi
    own+=("$1")
    shift
  done
  if [ -f "$out/$name/summary.json" ]; then
    echo "== $name: done"
    return
  fi
  local resume=()
  [ -d "$out/$name" ] && resume=(--resume)
  echo "== $name: $file"
  local start=$SECONDS
  "$hgsim" experiment "$file" --out "$out/$name" -q ${resume[@]+"${resume[@]}"} ${own[@]+"${own[@]}"} ${extra[@]+"${extra[@]}"}  # its summary is on stderr
  echo "   ($((SECONDS - start)) s)"
}

for map in simple sparse confined; do
  experiment "fig8-$map" "scenarios/paper/$map.hgs"
  experiment "fig8-$map-mu-test" "scenarios/paper/figures/fig8-$map-mu-test.hgs"
  experiment "fig9-$map" "scenarios/paper/figures/fig9-$map.hgs"
  experiment "fig11-$map" "scenarios/paper/figures/fig11-$map.hgs"
  experiment "fig11-generalists-$map" "scenarios/paper/figures/fig11-generalists-$map.hgs"
  if [ ! -f "$out/generalist-$map.json" ]; then
    echo "== generalist-$map"
    "$hgsim" run "scenarios/paper/generalist-$map.hgs" --format json --out "$out/generalist-$map.json"
  fi
done
experiment fig5-fairness scenarios/paper/figures/fig5-fairness.hgs
experiment fig10-exploration scenarios/paper/figures/fig10-exploration.hgs
experiment fig6a scenarios/paper/figures/fig6a-hunter-margins.hgs
experiment fig6b scenarios/paper/figures/fig6b-gatherer-margins.hgs
experiment authors-map1 scenarios/paper/authors-map1.hgs
experiment lanes-simple scenarios/paper/readings/lanes-simple.hgs
experiment authors-platform scenarios/paper/authors-platform.hgs
experiment sparse-density scenarios/paper/sparse-density.hgs
for density in 5% 15% 25%; do # Figure 8b's and Figure 9's tests on the sparse family
  experiment "density-tests-$density" scenarios/paper/readings/density-tests.hgs --set "map.density=$density"
done
for map in simple sparse confined; do # the benchmark beyond the platform's margins
  experiment "benchmark-margins-$map" "scenarios/paper/readings/benchmark-margins-$map.hgs"
done
for map in simple sparse confined; do # the μ tests with the gatherers' R_u = 110 ("Why μ has no effect")
  experiment "ru110-fig8-$map-mu-test" "scenarios/paper/figures/fig8-$map-mu-test.hgs" --set gatherers.margins.uncertain=110
done
# The platform's sensing (hunters d < 3 without line of sight, gatherers their own cell) on
# the paper's maps: the μ tests at 200 runs, Figure 9 at 100 runs per variant.
platform=(--set hunters.footprint=platform --set gatherers.sensor=1 --set gatherers.footprint=platform)
for map in simple sparse confined; do
  experiment "platform-fig8-$map-mu-test" "scenarios/paper/figures/fig8-$map-mu-test.hgs" "${platform[@]}"
  experiment "platform-fig9-$map" "scenarios/paper/figures/fig9-$map.hgs" --runs 100 "${platform[@]}"
  experiment "platform-fig11-$map" "scenarios/paper/figures/fig11-$map.hgs" "${platform[@]}"
  if [ ! -f "$out/platform-generalist-$map.json" ]; then # the generalists with the same footprint
    echo "== platform-generalist-$map"
    "$hgsim" run "scenarios/paper/generalist-$map.hgs" --set generalists.footprint=platform \
      --format json --out "$out/platform-generalist-$map.json"
  fi
done
experiment platform-fig5-fairness scenarios/paper/figures/fig5-fairness.hgs "${platform[@]}"
experiment platform-fig10-exploration scenarios/paper/figures/fig10-exploration.hgs "${platform[@]}"
experiment platform-fig6a scenarios/paper/figures/fig6a-hunter-margins.hgs "${platform[@]}"
experiment platform-fig6b scenarios/paper/figures/fig6b-gatherer-margins.hgs "${platform[@]}"
