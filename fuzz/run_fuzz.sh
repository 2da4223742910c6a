#!/usr/bin/env bash
# Builds both libFuzzer harnesses into /tmp (clang++-14, ASan + UBSan, outside the CMake build),
# runs each for a given time on a scratch copy of its corpus, and merges the new coverage back
# into fuzz/corpus (expressions) and fuzz/corpus_problem (problem files). See fuzz/README.md.
#
#   fuzz/run_fuzz.sh [SECONDS_PER_HARNESS] [expression|problem|both|build]     default: 300 both
#   (build: only build both harnesses)
#
# Environment: FUZZ_OUT (default /tmp/fbv_fuzz) holds the binaries, the scratch corpora, the
# logs and any crash-*/timeout-* reproducers; FUZZ_JOBS (default 1) parallel fuzzing jobs per
# harness (the machine is shared: keep it at 1 or 2); FUZZ_NICE (default 19) the nice level.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
SECONDS_PER=${1:-300}
WHICH=${2:-both}
OUT=${FUZZ_OUT:-/tmp/fbv_fuzz}
JOBS=${FUZZ_JOBS:-1}
mkdir -p "$OUT"

CXX=${CXX:-clang++-14}
FLAGS=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -frounding-math -ffp-contract=off -I"$ROOT" -I/usr/include/eigen3)

# The native tier (clf/native_program.cc) with libgccjit, found as CMakeLists.txt finds it; it is
# dlopen'ed at run time, so nothing more is linked. Without it the harnesses are interpreter-only.
GCCJIT_DEFS=()
gccjit_include=$(gcc -print-file-name=include 2>/dev/null || true)
gccjit_so=$(readlink -f "$(gcc -print-file-name=libgccjit.so 2>/dev/null)" 2>/dev/null || true)
if [[ -f "$gccjit_include/libgccjit.h" && -f "$gccjit_so" ]]; then
  GCCJIT_DEFS=(-DFBV_HAVE_GCCJIT=1 "-DFBV_GCCJIT_HEADER=\"$gccjit_include/libgccjit.h\""
               "-DFBV_GCCJIT_LIBRARY=\"$gccjit_so\"")
else
  echo "libgccjit not found: the harnesses are built without the native tier" >&2
fi
# libgccjit keeps its compiler state for the life of the process (not a leak of ours).
export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$ROOT/fuzz/lsan.supp"

build_expression() {
  local newest
  newest=$(ls -t clf/expression.cc clf/expression.h clf/native_program.cc clf/native_program.h fuzz/fuzz_one.h \
               fuzz/expression_fuzzer.cc | head -1)
  [[ "$OUT/expression_fuzzer" -nt "$newest" ]] && return 0
  echo "building $OUT/expression_fuzzer"
  "$CXX" "${FLAGS[@]}" "${GCCJIT_DEFS[@]}" fuzz/expression_fuzzer.cc clf/expression.cc clf/native_program.cc \
    bounds/interval.cc -ldl -o "$OUT/expression_fuzzer"
}

build_problem() {
  local newest
  newest=$(ls -t clf/*.cc clf/*.h bounds/*.cc bounds/*.h fuzz/fuzz_one.h fuzz/problem_file_fuzzer.cc | head -1)
  [[ "$OUT/problem_file_fuzzer" -nt "$newest" ]] && return 0
  echo "building $OUT/problem_file_fuzzer"
  # CGAL is header-only here (with GMP/MPFR for its exact number types); yaml-cpp is linked.
  # Objects are compiled one by one (2 cores on the shared machine) and cached in $OUT/obj.
  mkdir -p "$OUT/obj"
  local objs=()
  for src in fuzz/problem_file_fuzzer.cc clf/problem_file.cc clf/expression.cc clf/native_program.cc \
             clf/min_type_problem.cc clf/pwa_clf.cc bounds/interval.cc bounds/problem.cc; do
    local obj="$OUT/obj/$(echo "$src" | tr / _).o"
    if [[ ! "$obj" -nt "$src" || "$obj" -ot "$newest" ]]; then
      local extra=()
      [[ "$src" == fuzz/* ]] || extra=(-fsanitize=fuzzer-no-link)
      "$CXX" "${FLAGS[@]/-fsanitize=fuzzer,address,undefined/-fsanitize=address,undefined}" "${extra[@]}" \
        "${GCCJIT_DEFS[@]}" -c "$src" -o "$obj"
    fi
    objs+=("$obj")
  done
  "$CXX" -fsanitize=fuzzer,address,undefined "${objs[@]}" -lyaml-cpp -lgmp -lmpfr -lpthread -ldl \
    -o "$OUT/problem_file_fuzzer"
}

run() {  # name corpus_dir extra-args...
  local name=$1 corpus=$2; shift 2
  local work="$OUT/work_$name"
  mkdir -p "$work" "$corpus"
  cp -n "$corpus"/* "$work"/ 2>/dev/null || true
  # Plain mesh names in problem files are looked up in the working directory.
  cp examples/pwa2d_mesh.txt examples/pwa3d_mesh.txt "$OUT"/
  echo "running $name for ${SECONDS_PER}s (log: $OUT/$name.log)"
  (cd "$OUT" && nice -n "${FUZZ_NICE:-19}" "./$name" -max_total_time="$SECONDS_PER" -timeout=60 -rss_limit_mb=4096 \
     -jobs="$JOBS" -workers="$JOBS" -print_final_stats=1 -artifact_prefix="$OUT/" "$@" "$work" \
     > "$OUT/$name.log" 2>&1) || echo "$name stopped with status $? (see $OUT/$name.log and $OUT/crash-*)"
  echo "merging new inputs into $corpus"
  (cd "$OUT" && "./$name" -merge=1 "$@" "$ROOT/$corpus" "$work" >> "$OUT/$name.merge.log" 2>&1)
  ls "$corpus" | wc -l | xargs echo "  $corpus now holds"
}

if [[ "$WHICH" == build ]]; then
  build_expression
  build_problem
  exit 0
fi
if [[ "$WHICH" == expression || "$WHICH" == both ]]; then
  build_expression
  run expression_fuzzer fuzz/corpus -dict="$ROOT/fuzz/expression.dict" -max_len=512
fi
if [[ "$WHICH" == problem || "$WHICH" == both ]]; then
  build_problem
  run problem_file_fuzzer fuzz/corpus_problem -dict="$ROOT/fuzz/problem_file.dict" -max_len=4096
fi
ls "$OUT"/crash-* "$OUT"/timeout-* "$OUT"/leak-* 2>/dev/null && echo "FINDINGS above" || echo "no crash/timeout/leak files in $OUT"
