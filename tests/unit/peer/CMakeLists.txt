# Unit tests of the IPOPT NMPC peer (sim_host/peer), host builds only.
if(TARGET dp_ipopt_peer)
  dp_add_gtest(ipopt_peer_test
    SOURCES ipopt_nmpc_test.cpp
    LIBS dp_ipopt_peer dp_control
    LABELS unit)
endif()
