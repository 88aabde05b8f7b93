#!/usr/bin/env bash
# cppcheck over the firmware/ and hal/ translation units of the build's compile database
# (headers are checked through them). Any finding fails. Usage: run_cppcheck.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
cache=$(mktemp -d)
trap 'rm -rf "$cache"' EXIT
# With an absolute --project path, --file-filter matches absolute paths.
cd "$src"
mapfile -t files < <(grep -oE '"file": "'"$src"'/(firmware|hal)/[^"]+"' "$build/compile_commands.json" \
                     | sed -E 's|^"file": "||; s|"$||' | sort -u)
[[ ${#files[@]} -gt 0 ]] || { echo "cppcheck: no firmware/ or hal/ sources in $build" >&2; exit 2; }
filters=()
for f in "${files[@]}"; do filters+=("--file-filter=$f"); done
cppcheck --project="$build/compile_commands.json" "${filters[@]}" \
  --enable=warning,performance,portability --inline-suppr \
  --suppress=missingIncludeSystem \
  --cppcheck-build-dir="$cache" \
  --error-exitcode=1 --quiet -j 2
echo "cppcheck: ${#files[@]} translation units clean"
