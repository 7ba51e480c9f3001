#!/usr/bin/env bash
# Fuzzes the loaders and the tiling with libFuzzer (clang, ASan + UBSan):
#   scripts/fuzz.sh [TARGET|all] [SECONDS]
#   scripts/fuzz.sh --long     the run to make once per change to a loader or the tiling (not CI):
#                              every target for 300 s, one after the other (about 30 min), then a
#                              table of executions, coverage and findings per target
# TARGET: gltf scene material atlas height_map tiling (default all, one after the other); SECONDS
# per target (default 300; CI runs 10 each as a smoke test). Builds them in build-sanitize/
# (MESOTILE_SANITIZE_BUILD_DIR; scripts/test.sh --sanitize --build-only). One fuzzer at a time:
# on the project's 2-core machine two would halve each other's executions.
#
# The working corpus, build-sanitize/fuzz/corpus/TARGET/, grows across runs; it starts from the
# committed seeds (tests/fuzz/corpus/TARGET), the past findings (tests/fuzz/regressions/TARGET)
# and the project's assets (assets/, materials/, tests/fixtures/, a baked atlas under build*/atlas,
# ../shared/assets when present; files over 1 MB skipped). A finding (crash, sanitizer report,
# leak, timeout, out of memory) is copied into tests/fuzz/regressions/TARGET/, which ctest replays
# from then on, and the script fails. Each target prints its executions and coverage (the
# summary table: build-sanitize/fuzz/summary.txt). tiling takes no files: its inputs are meshes
# encoded as tests/fuzz/fuzz_tiling.cpp describes, seeded from tests/fuzz/corpus/tiling only.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
all=(gltf scene material atlas height_map tiling)
if [[ ${1:-} == --long ]]; then
  [[ $# -eq 1 ]] || { echo "usage: scripts/fuzz.sh --long (every target, 300 s each)" >&2; exit 2; }
  set -- all 300
fi
target=${1:-all}
seconds=${2:-300}
if [[ $target == all ]]; then targets=("${all[@]}"); else targets=("$target"); fi
for t in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $t "* ]] || { echo "usage: scripts/fuzz.sh [${all[*]// /|}|all] [SECONDS]" >&2; exit 2; }
done
build=${MESOTILE_SANITIZE_BUILD_DIR:-$root/build-sanitize}
"$root/scripts/test.sh" --sanitize --build-only "${targets[@]/#/mesotile-fuzz-}" >/dev/null

seed() {  # seed TARGET DIR: copies the seeds of TARGET into DIR
  local t=$1 dir=$2 f
  local -a sources=("$root/tests/fuzz/corpus/$t"/* "$root/tests/fuzz/regressions/$t"/*)
  local shared=$root/../shared/assets
  case $t in
    gltf) sources+=("$root"/assets/meshes/*.glb "$root"/tests/fixtures/gltf/*.gltf "$shared"/models/*.gltf "$shared"/models/*.glb) ;;
    scene) sources+=("$root"/assets/scenes/*.toml) ;;
    material) sources+=("$root"/materials/*.toml "$root"/materials/shared/*.toml) ;;
    atlas) sources+=("$root"/build*/atlas/*.vdm) ;;
    height_map) sources+=("$root"/assets/textures/*.png "$shared"/textures/*.png "$shared"/textures/*.jpg "$shared"/textures/*.exr) ;;
  esac
  for f in "${sources[@]}"; do
    [[ -f $f ]] || continue                                   # unmatched globs, absent ../shared
    [[ $(stat -c %s "$f") -le 1048576 ]] || continue
    cp "$f" "$dir/seed-$(basename "$f")"
  done
}

status=0
summary=$build/fuzz/summary.txt
mkdir -p "$build/fuzz"
printf '%-11s %8s %12s %9s %8s %8s %8s %s\n' target seconds executions exec/s cov ft corpus findings >"$summary"
for t in "${targets[@]}"; do
  corpus=$build/fuzz/corpus/$t artifacts=$build/fuzz/artifacts/$t
  # This run's findings only: an earlier run's were copied to tests/fuzz/regressions/ when found
  # (a stale artifact counted as a finding again, 2026-12-21).
  rm -rf "$artifacts"
  mkdir -p "$corpus" "$artifacts"
  seed "$t" "$corpus"
  case $t in
    gltf|height_map) max_len=65536 ;;
    atlas) max_len=32768 ;;
    tiling) max_len=4096 ;;  # 256 vertices and 1024 triangles of a soup fit in 3.9 kB
    *) max_len=8192 ;;
  esac
  # A unit running past `timeout` seconds is a finding (a hang). Slower units under it are not:
  # libFuzzer would write them as slow-unit artifacts (over 10 s by default), and the count of
  # artifacts below would call them findings. The tiling gets 60 s: its solves and post-process
  # run 100 to 150 times slower under ASan + UBSan than in the release build (a coarse torus at
  # symmetry 1, 3 bytes of input: 0.2 s released, 11-36 s sanitized, 2026-12-21).
  timeout=20
  [[ $t == tiling ]] && timeout=60
  dict=()
  case $t in
    gltf) dict=(-dict="$root/tests/fuzz/gltf.dict") ;;
    scene|material) dict=(-dict="$root/tests/fuzz/toml.dict") ;;
  esac
  log=$build/fuzz/$t.log
  echo "mesotile: fuzzing $t for $seconds s (log: $log)"
  rc=0
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1} UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0} \
    "$build/bin/mesotile-fuzz-$t" "$corpus" -max_total_time="$seconds" -max_len=$max_len -timeout=$timeout -report_slow_units=$timeout -rss_limit_mb=3072 \
    -artifact_prefix="$artifacts/" -print_final_stats=1 "${dict[@]}" >"$log" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+' "$log" | tail -1 || true)
  findings=$(find "$artifacts" -type f | wc -l)
  read -r _ c _ f _ n <<<"${cov:-cov: ? ft: ? corp: ?}"
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  printf '%-11s %8s %12s %9s %8s %8s %8s %s\n' "$t" "$seconds" "${runs:-?}" "${rate:-?}" "$c" "$f" "$n" "$findings" >>"$summary"
  if [[ $rc -ne 0 || $findings -gt 0 ]]; then
    mkdir -p "$root/tests/fuzz/regressions/$t"
    find "$artifacts" -type f -exec cp {} "$root/tests/fuzz/regressions/$t/" \;
    echo "mesotile: fuzz $t: FINDING (exit $rc, $findings input(s) copied to tests/fuzz/regressions/$t/); see $log" >&2
    grep -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error)' "$log" | head -5 >&2 || true
    status=1
  else
    echo "mesotile: fuzz $t: ${runs:-?} executions in $seconds s, ${cov:-no coverage line}, no findings"
  fi
done
echo "mesotile: fuzz summary ($summary):"
cat "$summary"
exit $status
