#!/usr/bin/env bash
# Runs one libFuzzer target for a while: scripts/fuzz.sh TARGET SECONDS
#   TARGET: off, ply, obj, stl, vtk, vtk_xml, plot3d or scene (the reader under test: fuzz/fuzz_mesh.cpp for the
#   four mesh formats, fuzz/fuzz_TARGET.cpp for the others)
# Configures a clang build with ASan + UBSan + libFuzzer instrumentation in build-fuzz (or
# $BUBBLES_FUZZ_BUILD), seeds the corpus from the bundled data (kept in build-fuzz/corpus/TARGET,
# so later runs go on from it), runs one fuzzer process and prints the executions and findings.
# Findings (crash-*, leak-*, timeout-*, oom-*) are written to build-fuzz/findings/TARGET.
set -euo pipefail
target=${1:?usage: scripts/fuzz.sh TARGET SECONDS}
seconds=${2:?usage: scripts/fuzz.sh TARGET SECONDS}
case $target in off | ply | obj | stl | vtk | vtk_xml | plot3d | scene) ;; *)
  echo "unknown target '$target' (off, ply, obj, stl, vtk, vtk_xml, plot3d, scene)" >&2
  exit 2
  ;;
esac
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUBBLES_FUZZ_BUILD:-$root/build-fuzz}
jobs=${BUBBLES_FUZZ_BUILD_JOBS:-2}

if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DBUBBLES_BUILD_FUZZ=ON -DBUBBLES_BUILD_TESTS=OFF -DBUBBLES_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" -j"$jobs" --target "fuzz_$target"

corpus=$build/corpus/$target
findings=$build/findings/$target
mkdir -p "$corpus" "$findings"
if [[ -z $(ls -A "$corpus") ]]; then
  data=$root/data
  case $target in
    off)
      printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$corpus/tet.off"
      printf 'COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n' >"$corpus/coff.off"
      printf 'NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n' >"$corpus/noff.off"
      ;;
    ply)
      printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n3 0 1 2\n' >"$corpus/ascii.ply"
      # Binary little-endian: 3 float vertices and one face.
      {
        printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n'
        printf '\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00'
        printf '\x00\x00\x80\x3f\x00\x00\x00\x00\x00\x00\x00\x00'
        printf '\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x00\x00'
        printf '\x03\x00\x00\x00\x00\x01\x00\x00\x00\x02\x00\x00\x00'
      } >"$corpus/binary.ply"
      ;;
    obj)
      printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nvt 0 0\nf 1 3 2\nf 1 2 4\nf 1/1/1 4/1/1 3/1/1\nf 2 3 4\n' >"$corpus/tet.obj"
      printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n' >"$corpus/neg.obj"
      ;;
    stl)
      cp "$data/meshes/wing.stl" "$corpus/wing.stl"
      printf 'solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n' >"$corpus/ascii.stl"
      ;;
    vtk)
      # The real file is 2.6 MB decompressed: its first 64 kB (the header and the start of the
      # data) make a better seed than the whole, which would slow every execution down.
      (zcat "$data/real/carotid.vtk.gz" || true) | head -c 65536 >"$corpus/carotid-head.vtk" # zcat: SIGPIPE
      cp "$data/real/carotid.vtk.gz" "$corpus/carotid.vtk.gz"
      printf '# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 1\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 4\nVECTORS v float\n1 0 0 1 0 0 1 0 0 1 0 0\nSCALARS s float 1\nLOOKUP_TABLE default\n1 2 3 4\n' >"$corpus/points.vtk"
      printf '# vtk DataFile Version 3.0\nt\nASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 2 1 1\nX_COORDINATES 2 float\n0 1\nY_COORDINATES 1 float\n0\nZ_COORDINATES 1 float\n0\nPOINT_DATA 2\nFIELD f 1\nvel 3 2 double\n1 0 0 1 0 0\n' >"$corpus/rect.vtk"
      printf '# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS 2 1 1\nPOINTS 2 float\n0 0 0 1 0 0\nPOINT_DATA 2\nVECTORS v float\n1 0 0 1 0 0\n' >"$corpus/curv.vtk"
      printf '# vtk DataFile Version 3.0\nt\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\nPOINT_DATA 2\nVECTORS v float\n\x3f\x80\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x3f\x80\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\n' >"$corpus/binary.vtk"
      ;;
    vtk_xml)
      # The VTK-written fixtures: every grid kind, ascii, binary, appended raw and base64, zlib,
      # lz4, UInt64 headers, big-endian, and a .vtm (its block files do not resolve from /tmp).
      cp "$root"/tests/io/fixtures/vtk_xml/*.vt? "$corpus/"
      ;;
    plot3d)
      # Input = 4-byte little-endian grid length, the grid, the solution (fuzz/fuzz_plot3d.cpp).
      pair() { # grid solution out
        python3 -c 'import struct,sys; g=open(sys.argv[1],"rb").read(); q=open(sys.argv[2],"rb").read() if sys.argv[2] else b""; open(sys.argv[3],"wb").write(struct.pack("<I",len(g))+g+q)' "$@"
      }
      pair "$data/real/bluntfinxyz.bin" "$data/real/bluntfinq.bin" "$corpus/bluntfin"
      pair "$data/real/combxyz.bin" "$data/real/combq.bin" "$corpus/comb"
      # Small generated files: a 2x2x2 single-block grid, big-endian float32, no markers, and a
      # solution; the same with Fortran record markers, little-endian; a multi-block float64.
      python3 - "$corpus" <<'PY'
import struct, sys, os
out = sys.argv[1]
def grid(e, f, markers, multi, iblank, blocks=1, n=(2, 2, 2)):
    def rec(b): return (struct.pack(e + "i", len(b)) + b + struct.pack(e + "i", len(b))) if markers else b
    npts = n[0] * n[1] * n[2]
    g = rec(struct.pack(e + "i", blocks)) if multi else b""
    g += rec(struct.pack(e + "3i", *n) * blocks)
    q = rec(struct.pack(e + "i", blocks)) if multi else b""
    q += rec(struct.pack(e + "3i", *n) * blocks)
    for _ in range(blocks):
        xyz = b"".join(struct.pack(e + f, float((p >> a) & 1)) for a in range(3) for p in range(npts))
        if iblank: xyz += struct.pack(e + "i", 1) * npts
        g += rec(xyz)
        q += rec(struct.pack(e + 4 * f, 0.5, 0.0, 1000.0, 0.0))
        q += rec(b"".join(struct.pack(e + f, v) for v in [1.0] * npts + [0.5] * npts + [0.0] * (2 * npts) + [2.5] * npts))
    return g, q
for name, args in [("be-f32", (">", "f", False, False, False)),
                   ("le-f32-markers-iblank", ("<", "f", True, False, True)),
                   ("be-f64-multi-markers", (">", "d", True, True, False, 2))]:
    g, q = grid(*args)
    open(os.path.join(out, name), "wb").write(struct.pack("<I", len(g)) + g + q)
    open(os.path.join(out, name + "-grid-only"), "wb").write(struct.pack("<I", len(g)) + g)
PY
      ;;
    scene)
      cp "$data"/scenes/*.json "$corpus/"
      ;;
  esac
fi

log=$build/fuzz-$target.log
echo "fuzzing $target for ${seconds}s (log: $log)"
status=0
# BUBBLES_FUZZ_WORKERS processes (default 1; the 10-minute runs of docs/reliability.md used 2 in
# libFuzzer's fork mode, which shares one corpus, with timeouts, OOMs and crashes all stopping the
# run as in the one-process mode); inputs up to 1.1 MB (the PLOT3D seeds are ~1.3 MB and are still
# read whole); 10 s per input is a hang, 2 GB RSS (or a single 2 GB malloc) a memory blow-up.
workers=${BUBBLES_FUZZ_WORKERS:-1}
parallel=()
if ((workers > 1)); then
  parallel=(-fork="$workers" -ignore_timeouts=0 -ignore_ooms=0 -ignore_crashes=0)
fi
"$build/fuzz/fuzz_$target" "$corpus" "${parallel[@]}" -max_total_time="$seconds" -timeout=10 \
  -rss_limit_mb=2048 -max_len=1100000 -print_final_stats=1 -artifact_prefix="$findings/" \
  >"$log" 2>&1 || status=$?
grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb|stat::new_units_added)' "$log" || true
# Fork mode's progress lines ("#N: cov: ... exec/s: ... oom/timeout/crash: ... time: ...") count
# the executions of all workers; the last one is the run's total.
grep -E '^#[0-9]+: cov:' "$log" | tail -1 || true
n_corpus=$(ls "$corpus" | wc -l)
echo "corpus: $n_corpus inputs"
found=$(ls "$findings" 2>/dev/null | wc -l)
echo "findings: $found (exit $status)"
ls -1 "$findings" 2>/dev/null | sed 's/^/  /'
grep -m3 -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error|terminate called)' "$log" || true
exit $status
