#!/usr/bin/env bash
# GUI frame rate under Xvfb (software GL, llvmpipe) with N grains: the median
# frame time while the engine runs as fast as it can on its own thread.
#   tests/bench/bench_gui.sh [BUILD_DIR] [N,N,...] [CSV]
set -euo pipefail
build=${1:-build/release}
sizes=${2:-2000,10000}
csv=${3:-bench_gui.csv}
bin="$build/app/granular"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "grains,frames,median_frame_ms,fps,engine_steps_per_second" > "$csv"
for n in ${sizes//,/ }; do
  # The teaching scene's density at N grains: width grows as sqrt(N).
  width=$(awk -v n="$n" 'BEGIN { printf "%.1f", 50 * sqrt(n / 2000) }')
  printf 'wait 3\nframes 150\nfps %s/fps.csv\nquit\n' "$tmp" > "$tmp/script"
  XDG_CONFIG_HOME="$tmp/config" xvfb-run -a -s '-screen 0 1600x900x24' "$bin" gui teaching \
    --set grains.count="$n" --set box.width="$width" --script "$tmp/script" > "$tmp/log" 2>&1
  tail -n 1 "$tmp/fps.csv" >> "$csv"
  echo "N = $n: $(tail -n 1 "$tmp/fps.csv")"
done
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; CSV in $csv"
