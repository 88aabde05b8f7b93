# A small Level 3 capability campaign (tests/unit/capability/data/campaign_small.toml) through a
# single-node Slurm (slurm-wlm from Debian: slurmctld, slurmd and munged on this machine) end to
# end: the generated job-array script runs the shards, merge combines them, and the result must
# equal the local runner's (label slurm; tests/run_all.sh phase slurm).
add_test(NAME slurm.capability_campaign
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign.sh" $<TARGET_FILE:dp-capability>
          "${PROJECT_SOURCE_DIR}/tests/unit/capability/data/campaign_small.toml"
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
# Its own slurmctld/slurmd ports and state: never two at once.
set_tests_properties(slurm.capability_campaign PROPERTIES LABELS slurm RUN_SERIAL TRUE TIMEOUT 300)
