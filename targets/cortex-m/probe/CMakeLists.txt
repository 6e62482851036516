# Heap-free probe programs, linked like the firmware (ld/firmware.ld):
#   step_probe  instructions per controller step (run with -icount; see
#               targets/cortex-m/tests)
rprime_cortex_m_program(step_probe SOURCES step_probe.cpp ../src/insn_counter.cpp LIBS rprime::core)
