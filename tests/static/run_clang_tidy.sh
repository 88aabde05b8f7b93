#!/usr/bin/env bash
# clang-tidy over every C++ source in firmware/ and hal/, with the project's .clang-tidy
# (warnings are errors). Usage: run_clang_tidy.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
[[ -f "$build/compile_commands.json" ]] || { echo "no compile_commands.json in $build" >&2; exit 2; }
mapfile -t files < <(cd "$src" && git ls-files -co --exclude-standard -- 'firmware/*.cpp' 'hal/*.cpp' 2>/dev/null \
                     || find firmware hal -name '*.cpp')
[[ ${#files[@]} -gt 0 ]] || { echo "no sources found" >&2; exit 2; }
status=0
for f in "${files[@]}"; do
  out=$(clang-tidy --quiet -p "$build" "$src/$f" 2>&1) || { status=1; }
  # clang-tidy prints "N warnings generated." even when all are suppressed; show only findings.
  if grep -qE '(warning|error):' <<<"$out"; then
    grep -vE '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$' <<<"$out"
    status=1
  fi
done
echo "clang-tidy: ${#files[@]} files, $([[ $status == 0 ]] && echo clean || echo FINDINGS)"
exit $status
