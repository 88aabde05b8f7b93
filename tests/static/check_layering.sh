#!/usr/bin/env bash
# Layering (issue 19): the folders depend one way, hal/base <- hal <- firmware.
#   hal/base/ includes only the standard library;
#   hal/ includes nothing from firmware/ or sim_host/;
#   firmware/ includes nothing from sim_host/ or tests/, and its build (CMakeLists.txt, *.cmake)
#   reads no file under sim_host/ (issue 14: the vessel data are a package, not the plant's files).
# Usage: check_layering.sh SOURCE_DIR. Prints each offending include; exit 1 if any.
set -euo pipefail
src="$1"
bad=0
report() { echo "layering: $1"; bad=1; }
while IFS= read -r line; do report "hal/base includes a project header: $line"; done < <(
  grep -rnE '^\s*#\s*include\s*"' "$src/hal/base" || true)
while IFS= read -r line; do report "hal/ includes firmware/ or sim_host/: $line"; done < <(
  grep -rnE '^\s*#\s*include\s*"(firmware|sim_host|tests)/' "$src/hal" || true)
while IFS= read -r line; do report "firmware/ includes sim_host/ or tests/: $line"; done < <(
  grep -rnE '^\s*#\s*include\s*"(sim_host|tests)/' "$src/firmware" || true)
while IFS= read -r line; do report "firmware/'s build reads sim_host/: $line"; done < <(
  find "$src/firmware" \( -name CMakeLists.txt -o -name '*.cmake' \) -print0 |
    xargs -0 -r grep -nHE '^[^#]*sim_host/' || true)
if [ "$bad" -eq 0 ]; then echo "layering: hal/base <- hal <- firmware, no include against the order"; fi
exit "$bad"
