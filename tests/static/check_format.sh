#!/usr/bin/env bash
# clang-format conformance of firmware/, hal/ and sim_host/ (the .clang-format at the top level).
set -euo pipefail
src=$1
cd "$src"
mapfile -t files < <(git ls-files -co --exclude-standard -- 'firmware/*.[ch]pp' 'hal/*.[ch]pp' 'sim_host/*.[ch]pp' \
                     2>/dev/null || find firmware hal sim_host -name '*.[ch]pp')
clang-format --dry-run --Werror "${files[@]}"
echo "clang-format: ${#files[@]} files clean"
