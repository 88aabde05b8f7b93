# Closed-loop HIL tests of issue 7 (label hil): dpfw and dp-plant-node as separate processes on
# vcan0/vcan1 (the scripts call run_with_vcan.sh themselves, in VM mode with the guest's
# instruction-counted virtual clock, README.md), then host-side checks under /usr/bin/python3
# (python3-canmatrix, python3-numpy). They need the plant (sim_host) and dp-sim.
# A cross build for arm64 (preset aarch64, DP_BUILD_PLANT_NODE) has one: issue 15's target machine
# test, the arm64 package installed into an arm64 VM (qemu-system-aarch64, Debian's arm64 kernel)
# and started as its systemd unit starts it, in closed loop with the arm64 dp-plant-node: the
# paper's move as hil.closed_loop_paper_move flies it. Label cross (the aarch64 phase of the test
# command, where the package is made) and hil.
if(CMAKE_CROSSCOMPILING)
  if(DP_BUILD_PLANT_NODE AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
    # systemd's end of the notify protocol (READY=1, WATCHDOG=1), built for arm64 too.
    add_executable(notify_listener "${PROJECT_SOURCE_DIR}/tests/hil/dpfw/notify_listener.cpp")
    target_link_libraries(notify_listener PRIVATE dp_warnings)
    add_test(NAME hil.arm64_package_paper_move
      COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_arm64_package.sh" "${PROJECT_BINARY_DIR}"
              "${CMAKE_CURRENT_BINARY_DIR}/arm64_package" --duration-s 500 --clock virtual
              --notify-listener $<TARGET_FILE:notify_listener>
      WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    set_tests_properties(hil.arm64_package_paper_move PROPERTIES LABELS "cross;hil" RUN_SERIAL TRUE
      TIMEOUT 1200)
  endif()
  return()
endif()
if(NOT DP_BUILD_SIM_HOST)
  return()
endif()
set(_cl "${CMAKE_CURRENT_SOURCE_DIR}")
set(_out "${CMAKE_CURRENT_BINARY_DIR}")

# Test 1: the paper's move; its output is the fixture of the SIL-agreement and time-scale tests.
add_test(NAME hil.closed_loop_paper_move
  COMMAND "${_cl}/run_closed_loop.sh" "${PROJECT_BINARY_DIR}" "${_out}/paper_move"
          --case paper_move --time-scale 1 --duration-s 500 --clock virtual
  WORKING_DIRECTORY "${_out}")
set_tests_properties(hil.closed_loop_paper_move PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 900
  FIXTURES_SETUP hil_closed_loop_paper_move)

# Test 2: station keeping in condition 1, 1380 s after the engage (judged over the last 1200 s,
# after the 180 s start-up, as the SIL sets).
add_test(NAME hil.closed_loop_station_keeping
  COMMAND "${_cl}/run_closed_loop.sh" "${PROJECT_BINARY_DIR}" "${_out}/station_keeping"
          --case station_keeping --time-scale 1 --duration-s 1380 --clock virtual
  WORKING_DIRECTORY "${_out}")
set_tests_properties(hil.closed_loop_station_keeping PROPERTIES LABELS hil RUN_SERIAL TRUE
  TIMEOUT 1200)

# Test 3: SIL (dp-sim, DpNode in-process) and HIL (test 1's run) agree.
add_test(NAME hil.closed_loop_sil_agreement
  COMMAND "${_cl}/run_sil_agreement.sh" "${PROJECT_BINARY_DIR}" "${_out}/paper_move"
          "${_out}/sil_paper_move"
  WORKING_DIRECTORY "${_out}")
set_tests_properties(hil.closed_loop_sil_agreement PROPERTIES LABELS hil RUN_SERIAL TRUE
  TIMEOUT 300 FIXTURES_REQUIRED hil_closed_loop_paper_move)

# Time-scale honesty: the paper move at K = 5 (README.md: K = 10 overran once in CI) against
# test 1's K = 1 run.
add_test(NAME hil.closed_loop_time_scale
  COMMAND "${_cl}/run_time_scale.sh" "${PROJECT_BINARY_DIR}" "${_out}/time_scale" --k 5
          --duration-s 500 --reference "${_out}/paper_move"
  WORKING_DIRECTORY "${_out}")
set_tests_properties(hil.closed_loop_time_scale PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 900
  FIXTURES_REQUIRED hil_closed_loop_paper_move)

# Single failures on real vcan (issue 13): six faults in one boot (gnss1 freeze, gyro1 step,
# wind dropout, gnss1's address taken by another device (issue 14), stern tunnel 1 drive-off,
# bow tunnel 1 trip; sim_host/scenarios/faults/hil/hil_sequence.toml) injected by
# dp-plant-node --faults while dpfw holds station in condition 2, 540 s after the engage.
add_test(NAME hil.closed_loop_faults
  COMMAND "${_cl}/run_closed_loop.sh" "${PROJECT_BINARY_DIR}" "${_out}/faults"
          --case faults --time-scale 1 --duration-s 540 --clock virtual
  WORKING_DIRECTORY "${_out}")
set_tests_properties(hil.closed_loop_faults PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 900)

# Bus faults on the VM's real vcan (issue 13): loss, delay with jitter, corruption on each bus, a
# babbler, each interface down, dpfw's CAN controller error passive and bus-off (sim_host/
# scenarios/faults/hil/bus_sequence.toml, applied by dp-plant-node with tc netem, ip link,
# cangen and cansend's error frames) while dpfw holds station in condition 2;
# check_bus_faults.py.
add_test(NAME hil.closed_loop_bus_faults
  COMMAND "${_cl}/run_closed_loop.sh" "${PROJECT_BINARY_DIR}" "${_out}/bus_faults"
          --case bus_faults --time-scale 1 --duration-s 690 --clock virtual
  WORKING_DIRECTORY "${_out}")
set_tests_properties(hil.closed_loop_bus_faults PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 900)

# A hung dpfw (issue 13): SIGSTOP 60 s after the engage, SIGCONT 10 s later, nothing supervising
# it; check_hang.py: the drives ramp to zero on their command timeout, DP resumes, position kept.
add_test(NAME hil.closed_loop_hang
  COMMAND "${_cl}/run_closed_loop.sh" "${PROJECT_BINARY_DIR}" "${_out}/hang"
          --case hang --time-scale 1 --duration-s 180 --clock virtual
  WORKING_DIRECTORY "${_out}")
set_tests_properties(hil.closed_loop_hang PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 600)

# The authenticated bus under attack on real vcan (issue 16): dp-rogue forges operator and
# thruster commands with valid CRC and counters, takes over with c+1, replays recorded pairs
# (inside and outside the freshness window) and spoofs a GNSS, while dpfw holds station in
# condition 2; check_attacks.py: nothing acted on, one alert per attack, every frame counted.
add_test(NAME hil.closed_loop_attacks
  COMMAND "${_cl}/run_closed_loop.sh" "${PROJECT_BINARY_DIR}" "${_out}/attacks"
          --case attacks --time-scale 1 --clock virtual
  WORKING_DIRECTORY "${_out}")
set_tests_properties(hil.closed_loop_attacks PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 900)

# The supervised restart on real vcan (issue 13): dpfw killed with SIGKILL 60 s after the engage
# and started again 3 s later with the same --state-file; DP resumes at the held setpoint.
# Issue 14: the same dpfw binary on the second vessel (MSS supply vessel, its own package).
add_test(NAME hil.closed_loop_second_vessel
  COMMAND "${_cl}/run_closed_loop.sh" "${PROJECT_BINARY_DIR}" "${_out}/second_vessel"
          --case second_vessel --time-scale 1 --duration-s 500 --clock virtual
  WORKING_DIRECTORY "${_out}")
set_tests_properties(hil.closed_loop_second_vessel PROPERTIES LABELS hil RUN_SERIAL TRUE
  TIMEOUT 900)

add_test(NAME hil.closed_loop_restart
  COMMAND "${_cl}/run_closed_loop.sh" "${PROJECT_BINARY_DIR}" "${_out}/restart"
          --case restart --time-scale 1 --duration-s 180 --clock virtual
  WORKING_DIRECTORY "${_out}")
set_tests_properties(hil.closed_loop_restart PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 900)

# A redundant pair of dpfw on real vcan (issue 13): the active one killed, restarted, then the
# other one hung, then the active one's own sensor interface down (vcan2, can-gw), then B (active)
# deaf on the control bus and, later, B without A's state (vcan3, can-gw; on both buses, then on
# the control bus alone: the sensor bus, the second path, brings it); check_pair.py: never
# both active, three takeovers and a handover within 1 s, bumpless, one alert per fault, the ship
# held.
add_test(NAME hil.closed_loop_pair
  COMMAND "${_cl}/run_closed_loop.sh" "${PROJECT_BINARY_DIR}" "${_out}/pair"
          --case pair --time-scale 1 --duration-s 370 --clock virtual
  WORKING_DIRECTORY "${_out}")
set_tests_properties(hil.closed_loop_pair PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 900)

# Issue 18: the operator station on the live bus, driven in headless Chromium on the host (the
# VM's port forwarded): log in, engage, move, see the ship move, acknowledge a thruster trip's
# alarm, refused after logout. Real time (the browser works in wall time): about 3 min.
add_test(NAME hil.station_live
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_station_live.sh" "${PROJECT_BINARY_DIR}"
          "${CMAKE_CURRENT_BINARY_DIR}/station_live")
set_tests_properties(hil.station_live PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 900)
