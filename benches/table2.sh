#!/usr/bin/env bash
# Benchmark and reproduction run: the paper's Table 2, by default at its resolution (grain
# scale 1, ~23,400 disks), two single-threaded cases at a time on the machine's two cores.
#
#   benches/table2.sh [rate-scale] [grain-scale] [extra rockcut-cut flags]
#        (defaults 12.5 and 1; writes results/table2-r<R>/, or results/table2-r<R>-g<G>/
#         for a grain scale other than 1, and the extra flags in the folder's name, e.g.
#         results/table2-r1-edge-radius-mm-1/ for `benches/table2.sh 1 1 --edge-radius-mm 1`;
#         `benches/table2.sh 1 2`: the real disc speed on the coarser block, about 1.5 h on
#         two cores)
#
# Each case writes cut.json (with wall_time_s and steps), the force curves, the pictures and
# final_state.bin. Particle-steps per second = particles × steps / wall_time_s. Cases save a
# checkpoint every 10 minutes: run the script again after a stop and each unfinished case goes
# on from its checkpoint (rate scale 1 takes hours per case). wall_time_s is then the last
# leg's. A finished case is skipped: the folder's name holds every setting the script is given,
# as written (`--edge-radius-mm 1` and `--edge-radius-mm=1` are two folders; a `/` in a value
# becomes `_`). The first case, which makes the block, runs alone on two threads; the other
# seven run two at a time on one thread each (threads do not change the numbers).
set -euo pipefail
cd "$(dirname "$0")/.."
R=${1:-12.5}
G=${2:-1}
extra=("${@:3}")
cargo build --release --quiet
bin=target/release/rockcut
out=results/table2-r$R
[[ $G == 1 ]] || out=$out-g$G
for flag in "${extra[@]}"; do
  flag=${flag#--}
  out=$out-${flag//\//_}
done
mkdir -p "$out"
run() { # penetration-mm spacing-mm [threads]
  local dir=$out/p$1-s$2 threads=${3:-1}
  [[ -f $dir/cut.json ]] && return
  local resume=()
  [[ -f $dir/checkpoint.bin ]] && resume=(--resume)
  "$bin" cut --grain-scale "$G" --rate-scale "$R" --threads "$threads" --penetration-mm "$1" \
    --spacing-mm "$2" --specimen-cache specimens --out "$dir" "${extra[@]}" "${resume[@]}" \
    >> "$dir.log" 2>&1
}
# The block is generated once (by the first case) and then read from specimens/.
run 4 40 2
queue_a() { run 4 30; run 5 40; run 5 55; }
queue_b() { run 4 50; run 4 63.5; run 5 50; run 5 61; }
queue_a & queue_b & wait
for f in "$out"/*/cut.json; do
  python3 - "$f" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
rate = d["particles"] * d["steps"] / d["wall_time_s"]
main = d["main_chip_area_m2"]
over_main = f', work / main chip {d["total_work_j_per_m"] / main:.3e} J/m³' if main else ''
print(f'{sys.argv[1]}: {d["total_work_j_per_m"]:.0f} J/m, chips {d["chip_area_m2"]:.3e} m², '
      f'{d["chipping"]}{over_main}, {d["wall_time_s"]:.0f} s, {rate:.3e} particle-steps/s')
PY
done
