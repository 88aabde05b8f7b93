# One step of the IPOPT NMPC peer (sim_host/peer) next to the analytic law; host builds only.
if(TARGET dp_ipopt_peer)
  dp_add_benchmark(ipopt_peer_bench SOURCES ipopt_peer_bench.cpp LIBS dp_ipopt_peer dp_control dp_vessel_default)
endif()
