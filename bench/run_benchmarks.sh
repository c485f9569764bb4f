#!/usr/bin/env bash
# Builds the benchmark programs, runs them all and regenerates bench/results/REPORT.md.
#
#   bench/run_benchmarks.sh            # the full run: full-scale parts (20-45 minutes on 2 cores)
#   QUICK=1 RESULTS_DIR=/tmp/quick bench/run_benchmarks.sh   # scale 0.02, small images: checks the driver
#
# Environment (defaults in brackets):
#   BUILD_DIR     build folder, configured Release if new [build-bench]
#   RESULTS_DIR   where the outputs go [bench/results]
#   WORK_DIR      meshes and points handed to the VTK peer; removed at the end [BUILD_DIR/bench-work]
#   PYTHON        a Python with numpy and vtk [.venv/bin/python]
#   SCALE         pump scale of the tables and the full-size peers [1, QUICK: 0.02]
#   PEER_POINTS   points per part for the peers [as many as the tables: the same samples]
#   REAL_POINTS   points for the peers on the real-world mesh and on each of bench/meshes/ [500000, QUICK: 20000]
#   LAMBDA2       λ2 sweep [1,2,4,8,16; 1,2,4,8 when less than 14 GiB memory is available]
#   STEPS         sampling-distance sweep, multiples of the paper's step [0.5,1,2,4]
#   FRAME_SIZE    side of the Vulkan frames per part and structure [768, QUICK: 128]
#   SWEEP_SIZE    side of the images of the Vulkan error-against-time sweep [256, QUICK: 64]
#   VULKAN        0 leaves the Vulkan frames and the sweep out [1]
#   ONLY          comma-separated steps to run (paper_tables, peers_full, peers_small, peers_real, peers_meshes,
#                 peers_full_uniform, peers_meshes_uniform, callgrind, vulkan); the results of the others
#                 stay as the last run left them in RESULTS_DIR, and the report says so [all]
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
  REAL_POINTS=${REAL_POINTS:-20000}
  FRAME_SIZE=${FRAME_SIZE:-128}
  SWEEP_SIZE=${SWEEP_SIZE:-64}
else
  SCALE=${SCALE:-1}
  MIN_SAMPLES=${MIN_SAMPLES:-1000000}
  SWEEP_SAMPLES=${SWEEP_SAMPLES:-250000}
  PEER_POINTS=${PEER_POINTS:-$MIN_SAMPLES}  # the same stride, hence the very samples of the tables
  REAL_POINTS=${REAL_POINTS:-500000}
  FRAME_SIZE=${FRAME_SIZE:-768}
  SWEEP_SIZE=${SWEEP_SIZE:-256}
fi
VULKAN=${VULKAN:-1}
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
timed() {  # timed NAME command...: runs it, records its wall time (not when ONLY leaves it out)
  local name=$1; shift
  if [[ -n "${ONLY:-}" && "$name" != build && ",$ONLY," != *",$name,"* ]]; then
    echo "== $name: left out (ONLY=$ONLY)" >&2
    return 0
  fi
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
if [[ -n "${ONLY:-}" ]]; then command_line="ONLY=$ONLY $command_line"; fi
echo "load average at start: $load_start; MemAvailable $((available_kib / 1024)) MiB" >&2

# ---- Build.
build() {
  if [[ ! -f "$BUILD_DIR/build.ninja" ]]; then
    cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCYLACC_BUILD_TESTS=OFF > /dev/null
  fi
  ninja -C "$BUILD_DIR" -j2 paper_tables_bench locate_peers_bench cylacc-bake cylacc-render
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

# ---- Peers: the full-size parts (one at a time inside each program), a small part, the
# real-world mesh the tests use (OpenFOAM's mixer tutorial, tests/mesh/data/make_openfoam_mixer.sh)
# and the third-party meshes of bench/meshes/ (README.md there), along the view's rays and, where
# coherence does not help, uniform in the bounding box.
REAL_MESH=$ROOT/tests/mesh/data/openfoam_mixer.vtu
BENCH_MESHES=(openfoam_rotor2d openfoam_pitzdaily3d openfoam_wind_buildings gmsh_annulus gmsh_blade_passage)
bench_mesh_args=()
for m in "${BENCH_MESHES[@]}"; do bench_mesh_args+=(--mesh "$ROOT/bench/meshes/$m.vtu"); done
bench_mesh_names=$(IFS=,; echo "${BENCH_MESHES[*]}")
peers() {  # peers TAG SCALE PARTS POINTS VTK_PARTS [locate_peers_bench options: --mesh FILE, ...]
  local tag=$1 scale=$2 parts=$3 points=$4 vtk_parts=$5
  shift 5
  rm -rf "$WORK_DIR/$tag"
  "$BIN/locate_peers_bench" --scale "$scale" --parts "$parts" "$@" --points "$points" \
    --work-dir "$WORK_DIR/$tag" --json "$RESULTS_DIR/locate_peers_$tag.json" | tee "$RESULTS_DIR/locate_peers_$tag.txt"
  "$PYTHON" -W ignore::DeprecationWarning "$ROOT/bench/peers/vtk_locators.py" --work-dir "$WORK_DIR/$tag" \
    --parts "$vtk_parts" --threads 1,2 --repeats 3 --json "$RESULTS_DIR/vtk_$tag.json" | tee "$RESULTS_DIR/vtk_$tag.txt"
  rm -rf "$WORK_DIR/$tag"
}
timed peers_full peers full "$SCALE" diffuser,inlet,rotor "$PEER_POINTS" diffuser,inlet,rotor
timed peers_small peers small "$SMALL_SCALE" rotor 20000 rotor
timed peers_real peers real "$SCALE" none "$REAL_POINTS" openfoam_mixer --mesh "$REAL_MESH"
# openfoam_wind_buildings (snappyHexMesh) has prisms and polyhedra besides its hexahedra.
timed peers_meshes peers meshes "$SCALE" none "$REAL_POINTS" "$bench_mesh_names" "${bench_mesh_args[@]}" --skip-non-hex
timed peers_full_uniform peers full_uniform "$SCALE" diffuser,inlet,rotor "$PEER_POINTS" diffuser,inlet,rotor \
  --distribution uniform
timed peers_meshes_uniform peers meshes_uniform "$SCALE" none "$REAL_POINTS" "openfoam_mixer,$bench_mesh_names" \
  --mesh "$REAL_MESH" "${bench_mesh_args[@]}" --skip-non-hex --distribution uniform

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
  json+="], \"renderer\": $(callgrind_renderer)}"
  echo "$json" > "$RESULTS_DIR/callgrind.json"
  cat "$out"
}
# The CPU reference renderer (double precision, what the GPU is checked against), one thread, a
# small image without early termination: only its per-row marching loop is counted.
callgrind_renderer() {
  local archive="$WORK_DIR/callgrind.cylacc" size=48
  "$BUILD_DIR/preprocess/cylacc-bake" "synthetic:rotor:$SMALL_SCALE" --fields pressure --frames 0 -o "$archive" > /dev/null
  local json="{\"part\": \"rotor\", \"scale\": $SMALL_SCALE, \"size\": $size, \"structures\": ["
  local sep=""
  for s in cart-grid cyl-grid cart-bvh cyl-bvh; do
    local cg="$WORK_DIR/callgrind.render.$s.out"
    valgrind --tool=callgrind --collect-atstart=no '--toggle-collect=*render_rows*' --callgrind-out-file="$cg" \
      "$BUILD_DIR/runtime/cylacc-render" "$archive" --device cpu --threads 1 --structure "$s" \
      --size "${size}x$size" --no-early-termination -o "$WORK_DIR/callgrind.exr" \
      --json "$WORK_DIR/callgrind.render.json" > /dev/null 2>&1
    local ir
    ir=$(awk '/^summary:/ {print $2}' "$cg")
    echo "cpu renderer $s: $ir instructions in render_rows" >> "$RESULTS_DIR/callgrind.txt"
    json+="$sep{\"name\": \"$s\", \"ir\": $ir, \"counters\": $("$PYTHON" -c 'import json, sys; print(json.dumps(json.load(open(sys.argv[1]))["counters"]))' "$WORK_DIR/callgrind.render.json")}"
    sep=", "
    rm -f "$cg"
  done
  rm -f "$archive" "$WORK_DIR/callgrind.exr" "$WORK_DIR/callgrind.render.json"
  echo "$json]}"
}
if command -v valgrind > /dev/null; then
  timed callgrind callgrind
else
  note "valgrind is not installed: no instruction counts."
fi

# ---- Frames on the Vulkan device, per part and structure, and the error-against-time sweep.
# One part's archive at a time (the full-scale diffuser's holds 5.5 GiB of structures).
declare -A PAPER_STEP=([diffuser]=1.12e-3 [inlet]=3.8e-4 [rotor]=1.5e-3)
vulkan() {
  local archives="$WORK_DIR/archives"
  rm -rf "$RESULTS_DIR/frames" "$RESULTS_DIR/sweep"
  mkdir -p "$archives" "$RESULTS_DIR/frames" "$RESULTS_DIR/sweep"
  for part in diffuser inlet rotor; do
    local archive="$archives/$part.cylacc" step=${PAPER_STEP[$part]}
    "$BUILD_DIR/preprocess/cylacc-bake" "synthetic:$part:$SCALE" --fields pressure --frames 0 -o "$archive" \
      > "$WORK_DIR/bake.$part.txt"
    # Each structure alone (the paper's frames), then behind coherent location, alternating; the
    # cylindrical grid's frame first, which every other frame's image is compared with.
    local base="$WORK_DIR/frame.cyl-grid.exr"
    for s in cyl-grid cart-grid cart-bvh cyl-bvh; do
      echo "   $part $s: ${FRAME_SIZE}x$FRAME_SIZE at step $step" >&2
      local compare=(--compare "$base") out="$WORK_DIR/frame.exr"
      if [[ $s == cyl-grid ]]; then compare=(); out=$base; fi
      "$BUILD_DIR/runtime/cylacc-render" "$archive" --structure "$s" --size "${FRAME_SIZE}x$FRAME_SIZE" \
        --step "$step" --no-coherence -o "$out" "${compare[@]}" --json "$RESULTS_DIR/frames/$part.$s.json"
      "$BUILD_DIR/runtime/cylacc-render" "$archive" --structure "$s" --size "${FRAME_SIZE}x$FRAME_SIZE" \
        --step "$step" -o "$WORK_DIR/frame.exr" --compare "$base" --json "$RESULTS_DIR/frames/$part.$s.coherent.json"
    done
    local steps
    steps=$(awk -v s="$step" -v m="$STEPS" 'BEGIN { n = split(m, k, ","); for (i = 1; i <= n; ++i) printf "%s%g", (i > 1 ? "," : ""), s * k[i] }')
    mkdir -p "$RESULTS_DIR/sweep/$part"
    "$BUILD_DIR/runtime/cylacc-render" "$archive" --sweep --size "${SWEEP_SIZE}x$SWEEP_SIZE" --steps "$steps" \
      --out-dir "$RESULTS_DIR/sweep/$part" | tee "$RESULTS_DIR/sweep/$part/sweep.txt"
    rm -f "$archive" "$WORK_DIR/frame.exr" "$base"
  done
}
if [[ "$VULKAN" != 0 ]]; then
  timed vulkan vulkan
else
  note "VULKAN=0: no Vulkan frames and no error-against-time sweep in this run."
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
import os
meta = {"command": """$command_line""", "cpu": """$cpu""", "nproc": $(nproc), "memory": "$mem",
        "load_start": "$load_start", "load_end": "$(cut -d' ' -f1-3 /proc/loadavg)",
        "kernel": "$(uname -srm)", "compiler": "$compiler", "started": "$started",
        "seconds": $((SECONDS - t_start)), "steps": {$steps_json}}
# When each step's results were made: this run's steps now, the others (ONLY) as the earlier run
# recorded them.
earlier = json.load(open(sys.argv[1])) if "${ONLY:-}" and os.path.exists(sys.argv[1]) else {}
made = earlier.get("step_runs") or {k: {"started": earlier.get("started", "?"), "load_start": earlier.get("load_start", "?")}
                                      for k in earlier.get("steps", {})}
meta["step_runs"] = {**made, **{k: {"started": "$started", "load_start": "$load_start"} for k in meta["steps"]}}
if "${ONLY:-}":
    meta["only"] = "${ONLY:-}".split(",")
    meta["steps"] = {**earlier.get("steps", {}), **meta["steps"]}
json.dump(meta, open(sys.argv[1], "w"), indent=1)
EOF
}
"$PYTHON" "$ROOT/bench/make_report.py" "$RESULTS_DIR"
echo "wrote $RESULTS_DIR/REPORT.md in $((SECONDS - t_start)) s" >&2
