#!/usr/bin/env bash
# run_sil_agreement.sh -- closed-loop test 3 of issue 7: SIL and HIL agree. Runs dp-sim
# (sim_host/sil, backend dpnode: the firmware's DpNode in-process, lock-step, memory buses) on
# sim_host/scenarios/hil/sil_paper_move.toml, the SIL twin of the HIL paper move (same plant,
# seed and GNSS rate, setpoint at the HIL run's setpoint time), and compares its trajectory with
# the HIL run's truth (compare_runs.py, aligned at the setpoint).
#
#   run_sil_agreement.sh BUILD_DIR HIL_OUT_DIR [SIL_OUT_DIR]
#
# HIL_OUT_DIR: the output of run_closed_loop.sh --case paper_move --time-scale 1 (CTest: the
# fixture of hil.closed_loop_paper_move). Tolerances (README.md): whole run 0.5 m / 0.5 deg,
# from 30 s after the setpoint 0.3 m / 0.1 deg.
set -uo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
REPO=$(cd "$HERE/../../.." && pwd -P)
BUILD=$(cd "${1:?usage: run_sil_agreement.sh BUILD_DIR HIL_OUT_DIR [SIL_OUT_DIR]}" && pwd -P)
HIL_OUT=${2:?usage: run_sil_agreement.sh BUILD_DIR HIL_OUT_DIR [SIL_OUT_DIR]}
SIL_OUT=${3:-$HIL_OUT/../sil_paper_move}
DPSIM=$BUILD/sim_host/sil/dp-sim
[[ -x $DPSIM ]] || { echo "run_sil_agreement.sh: missing $DPSIM (build it first)" >&2; exit 2; }
[[ -f $HIL_OUT/plant/truth.csv ]] || {
  echo "run_sil_agreement.sh: no HIL run in $HIL_OUT (run the paper_move case first)" >&2; exit 2; }
mkdir -p "$SIL_OUT"
SIL_OUT=$(cd "$SIL_OUT" && pwd -P)
start=$(date +%s)
# The setpoint time of the committed scenario (16.3 s) is the HIL run's; it shifts by a few
# tens of ms with the HIL run's paths (the guest's clock counts instructions), so the scenario
# is run with the HIL run's setpoint time, rounded to dp-sim's 0.1 s control step.
SCEN=$REPO/sim_host/scenarios/hil/sil_paper_move.toml
T_SP=$(/usr/bin/python3 -B -c "
import sys
sys.path.insert(0, '$HERE')
from closed_loop_lib import load_truth, operator_commands
c = [c for c in operator_commands('$HIL_OUT', load_truth('$HIL_OUT')) if abs(c[2] - 100.0) < 0.06]
print('%.1f' % (round(c[0][0] * 10.0) / 10.0))") || {
  echo "run_sil_agreement.sh: no setpoint in $HIL_OUT" >&2; exit 1; }
echo "run_sil_agreement.sh: HIL setpoint at plant time ~$T_SP s; dp-sim engages then"
sed -e "s|^scenario = \"\(.*\)\"|scenario = \"$REPO/sim_host/scenarios/hil/\1\"|" \
    -e "s|^time_s = .*|time_s = $T_SP|" "$SCEN" >"$SIL_OUT/scenario.toml"
"$DPSIM" "$SIL_OUT/scenario.toml" --out "$SIL_OUT" --backend dpnode --quiet || {
  echo "run_sil_agreement.sh: dp-sim failed" >&2; exit 1; }
/usr/bin/python3 "$HERE/compare_runs.py" "$HIL_OUT" "$SIL_OUT" --label-a HIL --label-b SIL \
  --north 100 --east 100 --heading-deg 30 --tol-pos-m 0.5 --tol-head-deg 0.5 \
  --after-s 30 --tol-pos-after-m 0.3 --tol-head-after-deg 0.1
rc=$?
echo "run_sil_agreement.sh: exit $rc, $(( $(date +%s) - start )) s wall"
exit $rc
