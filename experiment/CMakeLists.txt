# rprime::experiment: the research harness. One simulated run (teacher,
# learning, greedy evaluation) on the host's control session, the learner
# variants, sweeps of arms x conditions x paired seeds on a thread pool, the
# rank tests and the win rule, the CSV/JSON outputs, and the run files of a
# sweep split into jobs (--emit-jobs/--merge). Host-only (double precision,
# std containers, threads); no OS headers: files are read and written through
# rprime::posix, and the program (targets/host) installs the signal handlers
# that set the stop flag (rprime::posix owns the flag) and draws the progress.
# Depends on core, control and sim; targets/host depends on it.
find_package(nlohmann_json 3 REQUIRED GLOBAL)
find_package(Threads REQUIRED)

rprime_add_library(rprime_experiment ALIAS experiment
  SOURCES
    src/csv.cpp
    src/eval_report.cpp
    src/experiment.cpp
    src/interrupt_flag.cpp
    src/jobs.cpp
    src/learner_check.cpp
    src/metrics.cpp
    src/reflex_link.cpp
    src/report.cpp
    src/runner.cpp
    src/phase_runner.cpp
    src/sim_link.cpp
    src/stats.cpp
    src/teacher.cpp
    src/variants.cpp
    src/verdict.cpp
  PUBLIC rprime::core rprime::control rprime::hal rprime::sim nlohmann_json::nlohmann_json Threads::Threads rprime::posix)
