#!/usr/bin/env bash
# The advection benchmark against VTK (docs/performance.md): builds bench_advect, runs it
# pinned to one core (serial, blocked, curvilinear and arc-length runs) and on 2 threads, runs
# VTK's vtkStreamTracer on the same grid and seeds (pinned, then on all cores; and pinned on the
# same points as a vtkStructuredGrid, against the project's curvilinear run), checks that the
# end points agree, and prints the ratios. Rates are medians of REPEAT runs, in corner-steps per
# second (one point advanced by one RK4 step) of wall time and of CPU time; on a shared, noisy
# machine the CPU-time figures are the steadier ones.
#
# Usage: scripts/bench-advect.sh        (env: BUILD=build N=20000 STEPS=100 REPEAT=3)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
N=${N:-20000}
STEPS=${STEPS:-100}
REPEAT=${REPEAT:-3}
OUT="$BUILD/bench-advect"
PY=/usr/bin/python3  # python3-vtk9 is installed for the system interpreter

cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j"${JOBS:-2}" --target bench_advect >/dev/null
BENCH="$BUILD/bench/bench_advect"
mkdir -p "$OUT"

echo "== $(date -u +%FT%TZ), load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
echo "== project, pinned to core 0 (taskset -c 0)"
taskset -c 0 "$BENCH" --n "$N" --steps "$STEPS" --repeat "$REPEAT" \
  --runs serial,blocked,curvilinear,arc,curvilinear_arc --out "$OUT" | tee "$OUT/project-1core.txt"
echo "== project, 2 threads (unpinned)"
"$BENCH" --n "$N" --steps "$STEPS" --repeat "$REPEAT" --threads 2 --runs blocked,parallel \
  | tee "$OUT/project-2threads.txt"
echo "== VTK vtkStreamTracer, pinned to core 0"
taskset -c 0 "$PY" bench/vtk_stream_tracer.py --dir "$OUT" --repeat "$REPEAT" \
  | tee "$OUT/vtk-1core.txt"
echo "== VTK vtkStreamTracer on a vtkStructuredGrid of the same points, pinned to core 0"
taskset -c 0 "$PY" bench/vtk_stream_tracer.py --dir "$OUT" --repeat "$REPEAT" --grid structured \
  | tee "$OUT/vtk-structured-1core.txt"
echo "== VTK vtkStreamTracer, all cores"
"$PY" bench/vtk_stream_tracer.py --dir "$OUT" --repeat "$REPEAT" | tee "$OUT/vtk-all.txt"

# RESULT lines: name, wall rate, CPU rate (M/s); VTK_RESULT: wall rate, CPU rate.
field() { awk -v n="$2" -v f="$3" '$1 == "RESULT" && $2 == n { print $f }' "$1"; }
vtk_wall=$(awk '$1 == "VTK_RESULT" { print $2 }' "$OUT/vtk-1core.txt")
vtk_cpu=$(awk '$1 == "VTK_RESULT" { print $3 }' "$OUT/vtk-1core.txt")
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1fx", a / b }'; }
echo "== ratios to VTK on one core (target >= 6x), wall / CPU time"
for run in serial blocked arc curvilinear; do
  w=$(field "$OUT/project-1core.txt" "$run" 3)
  c=$(field "$OUT/project-1core.txt" "$run" 4)
  printf "  %-12s %s / %s\n" "$run" "$(ratio "$w" "$vtk_wall")" "$(ratio "$c" "$vtk_cpu")"
done
sg_wall=$(awk '$1 == "VTK_RESULT" { print $2 }' "$OUT/vtk-structured-1core.txt")
sg_cpu=$(awk '$1 == "VTK_RESULT" { print $3 }' "$OUT/vtk-structured-1core.txt")
echo "== curvilinear, like for like: ratios to VTK on the vtkStructuredGrid, one core (target >= 6x)"
for run in curvilinear curvilinear_arc; do
  w=$(field "$OUT/project-1core.txt" "$run" 3)
  c=$(field "$OUT/project-1core.txt" "$run" 4)
  printf "  %-16s %s / %s\n" "$run" "$(ratio "$w" "$sg_wall")" "$(ratio "$c" "$sg_cpu")"
done
b=$(field "$OUT/project-2threads.txt" blocked 3)
p=$(field "$OUT/project-2threads.txt" parallel 3)
echo "== speed-up of 2 threads over 1 (target >= 1.8x), wall time: $(ratio "$p" "$b")"
grep '^MATCH' "$OUT/vtk-1core.txt" "$OUT/vtk-structured-1core.txt"
echo "== load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
