#!/usr/bin/env bash
# The main job: the paper's Section 5 DP study, the firmware control core against the plant,
# with figures and a summary table.
#
# Status: the SIL runner (dp-sim), the scenario set and the figures are issue 8 and not built
# yet. Until they are, this command sets the machine up, builds everything (host preset) and
# says exactly what it will run, and that it has not run it.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-build/paper_study}

toolchain/setup-host.sh
cmake --preset host >/dev/null
cmake --build --preset host -j "$(nproc)"

cat <<EOT

Built everything (build/host). The paper study will run, in SIL (firmware control core,
observer and allocation linked in-process with the 6-DOF plant):
  - T sweep 7.5, 9.0, 11.0 s under environment condition 1 (paper Figs. 2-4)
  - conditions 1 and 2 at T = 9.0 s (paper Figs. 5-8)
  start (0 m, 0 m, 0 deg), target (100 m, 100 m, 30 deg), lambda1 = 1.0, lambda2 = 0.0005,
  lambda3 = 0, thrust limits 1000 kN / 300 kN / 7620 kN m (paper Table 3)
and write to $out/: per-run timeseries.csv and summary.json, PNG figures, summary.md, and the
paper's claims checked against the measured numbers.

Not available yet: dp-sim (the SIL runner that links the control core, observer and allocation
with the plant, all of which exist), the paper's scenario files and the figures: issue 8.
Today you can run the pieces: build/host/sim_host/plant/dp-plant (plant-only scenarios in
sim_host/data/scenarios/), build/host/sim_host/tools/nmpc-eval and nmpc-tune.
EOT
echo "paper study: NOT RUN (its runner is not built yet; see above)"
