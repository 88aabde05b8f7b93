# Probe (tests/static/check_layering.sh): a firmware build that reads the plant's data.
set(_probe "${PROJECT_SOURCE_DIR}/sim_host/data/vessels/paper_ship_76m_6dof.json")
