#!/usr/bin/env bash
# The README's test command: installs what is missing, builds from scratch if needed, runs every
# test with ctest (unit: no GL; gl and frame: headless EGL on Mesa llvmpipe; fuzz: the fuzz
# corpora and regressions replayed). Exits non-zero on any failure. Extra arguments go to ctest
# (for example: -L unit).
#
# --sanitize: the same tests built with clang, AddressSanitizer and UndefinedBehaviorSanitizer
# (and libFuzzer's coverage, so the fuzz replays run in libFuzzer itself) in their own folder,
# build-sanitize/ (MESOTILE_SANITIZE_BUILD_DIR); any sanitizer report fails its test. Only the
# test programs are built; the shipped materials' atlases are taken from the gcc build
# (MESOTILE_BUILD_DIR, default build/) where it has baked them. --build-only [TARGET...]: configure and build, run nothing
# (scripts/fuzz.sh uses it).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
sanitize=0 build_only=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --sanitize) sanitize=1; shift ;;
    --build-only) build_only=1; shift ;;
    *) break ;;
  esac
done
"$root/scripts/deps.sh"
start=$(date +%s)
if [[ $sanitize -eq 1 ]]; then
  gcc_build=${MESOTILE_BUILD_DIR:-$root/build}
  export MESOTILE_BUILD_DIR=${MESOTILE_SANITIZE_BUILD_DIR:-$root/build-sanitize}
  build=$MESOTILE_BUILD_DIR
  # The build step bakes the shipped materials (cmake/MesotileBake.cmake), one at a time; the
  # sanitized baker takes 14 to 170 s a material (9 minutes in all, a third of CI), the gcc
  # build's 1 to 5 s. Where the gcc build has baked them (CI runs it first), its atlases are
  # copied in: the sanitized baker then finds each up to date by its cache key (the height map's
  # content, the parameters, the baker's version) and reads it back with every checksum, 2 s a
  # material. The bake itself runs under the sanitizers in mesotile-unit-vdm and -material.
  # Only the atlases of the build step (those with a stamp), not the ones tests bake.
  if [[ -d $gcc_build/atlas ]]; then
    mkdir -p "$build/atlas"
    for stamp in "$gcc_build"/atlas/*.stamp; do
      [[ -e $stamp ]] || continue
      atlas=${stamp%.stamp}.vdm
      if [[ -f $atlas && ! -e $build/atlas/${atlas##*/} ]]; then cp "$atlas" "$build/atlas/"; fi
    done
  fi
  # Flags through the environment (CMake reads CC, CXX, CXXFLAGS, LDFLAGS at the first
  # configure): build.sh splits MESOTILE_CMAKE_ARGS on spaces. -O2 rather than -O3: half the
  # compile time, about the same speed under ASan. Warnings are the gcc build's job, so no
  # -Werror here (clang warns differently on third-party headers).
  san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -gline-tables-only -fsanitize=fuzzer-no-link"
  export CC=clang CXX=clang++ CFLAGS="$san" CXXFLAGS="$san" LDFLAGS="-fsanitize=address,undefined"
  export MESOTILE_CMAKE_ARGS="-DMESOTILE_FUZZ=ON -DMESOTILE_WERROR=OFF -DCMAKE_CXX_FLAGS_RELEASE=-O2 -DCMAKE_C_FLAGS_RELEASE=-O2"
  if [[ $build_only -eq 1 && $# -gt 0 ]]; then
    targets=("$@")
    set --
  else
    "$root/scripts/build.sh" mesotile-unit-core >/dev/null  # configures on the first run
    # Every test program (and mesotile-capture, which the gl tests run), not the samples or the bake step.
    mapfile -t targets < <(ninja -C "$build" -t targets all | sed -n 's/^\(mesotile-\(unit\|gl\|frame\|fuzz\|reliability\)-[a-z0-9_-]*\): phony$/\1/p' |
      grep -v '^mesotile-fuzz-seeds$' | sort -u)
    targets+=(mesotile-capture)
  fi
  "$root/scripts/build.sh" "${targets[@]}"
  supp=$root/tests/fuzz/lsan.supp  # leaks inside OpenImageIO, Mesa, LLVM: theirs
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$supp:print_suppressions=0}
else
  "$root/scripts/build.sh"
  build=${MESOTILE_BUILD_DIR:-$root/build}
fi
echo "mesotile: build took $(( $(date +%s) - start )) s"
[[ $build_only -eq 1 ]] && exit 0
start=$(date +%s)
status=0
# ctest runs nproc tests at once; the tiling pins OpenBLAS (CHOLMOD's dense blocks) to one thread
# itself (engine/tiling/src/parametrization.cpp), so nothing is set here: the test that checks
# the pin must see the environment a user has.
if [[ $sanitize -eq 1 ]]; then
  # GL tests without leak detection: Mesa's driver is unloaded before LeakSanitizer runs, so its
  # allocations show as leaks from an unknown module that no suppression can name. ASan's other
  # checks and UBSan stay on for them.
  (cd "$build" && ctest --output-on-failure -j "$(nproc)" -LE '^(gl|frame)$' "$@") || status=$?
  # Left to the gcc run: the cases that render the tessellated reference or bake and render
  # every compression setting (millions of triangles, dozens of bakes). Under ASan one of them
  # takes 5 to 10 minutes (ReferenceTest.SeamsOfEngineMadeCoordinatesNeverCrack: 4.8 s with gcc,
  # 303 s here); the code they run is the code the smaller gl tests run under the sanitizers
  # (PipelineTest renders every mode, reference included; VdmCompressedTest the compressed path).
  # IntersectionTest's sphere against a box draws the reference too (75 s here since the reference
  # shades per sample, 2026-12-20).
  heavy='ReferenceTest|SeamsTest\.EngineMade|ShippedCases/FidelityTest|ShippedCases/CompressionImageTest|PaperSizeCompression|IntersectionTest\.VdmSphereMeetsABoxWhereTheReferenceDoes'
  (cd "$build" && ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" ctest --output-on-failure -j "$(nproc)" -L '^(gl|frame)$' -E "$heavy" "$@") || status=$?
else
  (cd "$build" && ctest --output-on-failure -j "$(nproc)" "$@") || status=$?
fi
echo "mesotile: tests took $(( $(date +%s) - start )) s"
exit $status
