// Fuzz target: the experiment runner's run files (targets/host jobs:
// `rprime experiment --merge DIR` reads DIR/runs/C-A-SEED.json, schema
// "rprime-run/2"). The input is the file's text, read as the run
// (condition 0, arm 0, seed 1). Checks beyond "no crash" (nlohmann::json
// exceptions included): a refusal has a message; an accepted run writes
// back (run_json) to text that parses to the same run, byte for byte.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "rprime/experiment/experiment.hpp"
#include "rprime/experiment/jobs.hpp"

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rprime;
  static const experiment::experiment_spec spec{};
  experiment::run_key key;
  key.condition = 0;
  key.arm = 0;
  key.seed = 1;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto parsed = experiment::parse_run_json(text, key);
  if (!parsed) {
    fuzz::check(!parsed.error().message.empty(), "a refused run file without a message");
    return 0;
  }
  const std::string again = experiment::run_json(spec, key, parsed.value());
  const auto reparsed = experiment::parse_run_json(again, key);
  fuzz::check(reparsed.ok(), "run_json wrote a run file parse_run_json refuses");
  if (reparsed)
    fuzz::check(experiment::run_json(spec, key, reparsed.value()) == again,
                "a run file does not round-trip through parse_run_json");
  return 0;
}
