#!/usr/bin/env bash
# run_paper_move.sh -- closed-loop HIL test 1 of issue 7 (kept for its callers): the paper's move
# from (0, 0, 0 deg) to (100 m, 100 m, 30 deg) in environment condition 2; now
# run_closed_loop.sh --case paper_move (see there and README.md).
#
#   run_paper_move.sh BUILD_DIR [OUT_DIR] [--time-scale K] [--move-s S] [--mode auto|host|vm]
#                     [--clock virtual|real]
#
# Defaults as before: --time-scale 10, --move-s 600. Environment: DP_HIL_GNSS_HZ (default 10).
set -uo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
BUILD=${1:?usage: run_paper_move.sh BUILD_DIR [OUT_DIR] [--time-scale K] [--move-s S]}
shift
ARGS=()
if [[ $# -gt 0 && $1 != --* ]]; then ARGS+=("$1"); shift; fi
exec bash "$HERE/run_closed_loop.sh" "$BUILD" "${ARGS[@]}" --case paper_move --time-scale 10 \
  --duration-s 600 "$@"
