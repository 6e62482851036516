# rprime::sim_psos: the simulator as a Pioneer 1 PSOS robot on a byte stream.
rprime_add_library(rprime_sim_psos ALIAS sim_psos SOURCES src/psos_server.cpp PUBLIC rprime::sim rprime::psos)
