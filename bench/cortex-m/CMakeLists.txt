# Bench-only Cortex-M probe (bare-metal builds with RPRIME_BUILD_BENCH=ON;
# bench/run configures and runs it, CI does not):
#   fixed_float_probe  instructions per R' controller step, fixed point
#                      (full and counters-only telemetry) vs the same
#                      algorithm in float and double, under QEMU -icount
#                      (see targets/cortex-m/probe/step_probe.cpp)
rprime_cortex_m_program(fixed_float_probe
  SOURCES fixed_float_probe.cpp fixed_full.cpp fixed_counters.cpp
    ${PROJECT_SOURCE_DIR}/targets/cortex-m/src/insn_counter.cpp
  LIBS rprime::core)
target_include_directories(fixed_float_probe PRIVATE ${PROJECT_SOURCE_DIR}/bench ${PROJECT_SOURCE_DIR}/targets/cortex-m/probe)
