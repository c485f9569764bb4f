#!/usr/bin/env bash
# Builds the benchmark programs, runs them all and regenerates bench/results/REPORT.md.
#
#   bench/run_benchmarks.sh            # the full run: full-scale parts (about 12 minutes on 2 cores)
#   QUICK=1 bench/run_benchmarks.sh    # the same pipeline at scale 0.02, for checking the driver
#
# Environment (defaults in brackets):
#   BUILD_DIR     build folder, configured Release if new [build-bench]
#   RESULTS_DIR   where the outputs go [bench/results]
#   WORK_DIR      meshes and points handed to the VTK peer; removed at the end [BUILD_DIR/bench-work]
#   PYTHON        a Python with numpy and vtk [.venv/bin/python]
#   SCALE         pump scale of the tables and the full-size peers [1, QUICK: 0.02]
#   PEER_POINTS   points per part for the peers [as many as the tables: the same samples]
#   LAMBDA2       λ2 sweep [1,2,4,8,16; 1,2,4,8 when less than 14 GiB memory is available]
#   STEPS         sampling-distance sweep, multiples of the paper's step [0.5,1,2,4]
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build-bench}
RESULTS_DIR=${RESULTS_DIR:-$ROOT/bench/results}
WORK_DIR=${WORK_DIR:-$BUILD_DIR/bench-work}
PYTHON=${PYTHON:-$ROOT/.venv/bin/python}
if [[ -n "${QUICK:-}" ]]; then
  SCALE=${SCALE:-0.02}
  MIN_SAMPLES=${MIN_SAMPLES:-100000}
  SWEEP_SAMPLES=${SWEEP_SAMPLES:-30000}
  PEER_POINTS=${PEER_POINTS:-20000}
else
  SCALE=${SCALE:-1}
  MIN_SAMPLES=${MIN_SAMPLES:-1000000}
  SWEEP_SAMPLES=${SWEEP_SAMPLES:-250000}
  PEER_POINTS=${PEER_POINTS:-$MIN_SAMPLES}  # the same stride, hence the very samples of the tables
fi
STEPS=${STEPS:-0.5,1,2,4}
available_kib=$(awk '/MemAvailable/ {print $2}' /proc/meminfo)
if [[ -z "${LAMBDA2:-}" ]]; then
  # λ2 = 16 on the full-scale diffuser holds some 8 GiB of grid at once.
  if (( available_kib > 14 * 1024 * 1024 )); then LAMBDA2=1,2,4,8,16; else LAMBDA2=1,2,4,8; fi
fi
SMALL_SCALE=0.01
CALLGRIND_SAMPLES=20000

mkdir -p "$RESULTS_DIR" "$WORK_DIR"
: > "$RESULTS_DIR/notes.txt"
note() { echo "$*" >> "$RESULTS_DIR/notes.txt"; }
declare -A STEP_SECONDS
step_names=()
timed() {  # timed NAME command...: runs it, records its wall time
  local name=$1; shift
  local t0=$SECONDS
  echo "== $name" >&2
  "$@"
  STEP_SECONDS[$name]=$((SECONDS - t0))
  step_names+=("$name")
}

started=$(date -u +%Y-%m-%dT%H:%M:%SZ)
load_start=$(cut -d' ' -f1-3 /proc/loadavg)
t_start=$SECONDS
command_line="bench/run_benchmarks.sh"
if [[ -n "${QUICK:-}" ]]; then command_line="QUICK=1 $command_line"; fi
echo "load average at start: $load_start; MemAvailable $((available_kib / 1024)) MiB" >&2

# ---- Build.
build() {
  if [[ ! -f "$BUILD_DIR/build.ninja" ]]; then
    cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCYLACC_BUILD_TESTS=OFF > /dev/null
  fi
  ninja -C "$BUILD_DIR" -j2 paper_tables_bench locate_peers_bench
}
timed build build
BIN=$BUILD_DIR/bench

# ---- Tables 2 and 3, Figures 9 and 10.
tables() {
  "$BIN/paper_tables_bench" --scale "$SCALE" --min-samples "$MIN_SAMPLES" \
    --sweep-min-samples "$SWEEP_SAMPLES" --lambda2-sweep "$LAMBDA2" --step-sweep "$STEPS" \
    --json "$RESULTS_DIR/paper_tables.json" | tee "$RESULTS_DIR/paper_tables.txt"
}
timed paper_tables tables
[[ "$LAMBDA2" == *16* ]] || note "λ2 = 16 was left out of the λ2 sweep: less than 14 GiB memory was available."

# ---- Peers: the full-size parts (one at a time inside each program), then a small part.
peers() {  # peers TAG SCALE PARTS POINTS
  local tag=$1 scale=$2 parts=$3 points=$4
  rm -rf "$WORK_DIR/$tag"
  "$BIN/locate_peers_bench" --scale "$scale" --parts "$parts" --points "$points" --work-dir "$WORK_DIR/$tag" \
    --json "$RESULTS_DIR/locate_peers_$tag.json" | tee "$RESULTS_DIR/locate_peers_$tag.txt"
  "$PYTHON" -W ignore::DeprecationWarning "$ROOT/bench/peers/vtk_locators.py" --work-dir "$WORK_DIR/$tag" \
    --parts "$parts" --threads 1,2 --repeats 3 --json "$RESULTS_DIR/vtk_$tag.json" | tee "$RESULTS_DIR/vtk_$tag.txt"
  rm -rf "$WORK_DIR/$tag"
}
timed peers_full peers full "$SCALE" diffuser,inlet,rotor "$PEER_POINTS"
timed peers_small peers small "$SMALL_SCALE" rotor 20000

# ---- Instruction counts of the query loop alone, per structure.
callgrind() {
  local out="$RESULTS_DIR/callgrind.txt"
  : > "$out"
  local json="{\"part\": \"rotor\", \"scale\": $SMALL_SCALE, \"samples\": $CALLGRIND_SAMPLES, \"structures\": ["
  local sep=""
  for s in cartesian_grid cylindrical_grid cartesian_bvh cylindrical_bvh; do
    local cg="$WORK_DIR/callgrind.$s.out"
    local printed
    printed=$(valgrind --tool=callgrind --collect-atstart=no '--toggle-collect=*callgrind_queries*' \
      --callgrind-out-file="$cg" "$BIN/paper_tables_bench" --callgrind-workload "$s" --parts rotor \
      --scale "$SMALL_SCALE" --callgrind-samples "$CALLGRIND_SAMPLES" 2>/dev/null)
    local ir
    ir=$(awk '/^summary:/ {print $2}' "$cg")
    echo "$printed" >> "$out"
    echo "$s: $ir instructions in callgrind_queries" >> "$out"
    local found cells
    found=$(echo "$printed" | awk '/^queries/ {print $4}')
    cells=$(echo "$printed" | awk '/^queries/ {print $6}')
    json+="$sep{\"name\": \"$s\", \"ir\": $ir, \"found\": $found, \"cells_tested\": $cells}"
    sep=", "
    rm -f "$cg"
  done
  echo "$json]}" > "$RESULTS_DIR/callgrind.json"
  cat "$out"
}
if command -v valgrind > /dev/null; then
  timed callgrind callgrind
else
  note "valgrind is not installed: no instruction counts."
fi

# ---- The report.
{
  steps_json=""
  for n in "${step_names[@]}"; do steps_json+="${steps_json:+, }\"$n\": ${STEP_SECONDS[$n]}"; done
  cpu=$(awk -F': ' '/model name/ {print $2; exit}' /proc/cpuinfo)
  mem=$(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)
  compiler=$(awk -F= '/^CMAKE_CXX_COMPILER:/ {print $2}' "$BUILD_DIR/CMakeCache.txt")
  compiler="$compiler $("$compiler" -dumpfullversion 2>/dev/null || true), $(awk -F= '/^CMAKE_BUILD_TYPE:/ {print $2}' "$BUILD_DIR/CMakeCache.txt")"
  "$PYTHON" - "$RESULTS_DIR/run.json" <<EOF
import json, sys
json.dump({"command": """$command_line""", "cpu": """$cpu""", "nproc": $(nproc), "memory": "$mem",
           "load_start": "$load_start", "load_end": "$(cut -d' ' -f1-3 /proc/loadavg)",
           "kernel": "$(uname -srm)", "compiler": "$compiler", "started": "$started",
           "seconds": $((SECONDS - t_start)), "steps": {$steps_json}},
          open(sys.argv[1], "w"), indent=1)
EOF
}
"$PYTHON" "$ROOT/bench/make_report.py" "$RESULTS_DIR"
echo "wrote $RESULTS_DIR/REPORT.md in $((SECONDS - t_start)) s" >&2
