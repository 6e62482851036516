#include "rprime/host/outputs.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <system_error>


#include "rprime/experiment/csv.hpp"
#include "rprime/posix/process.hpp"
#include "rprime/view/json.hpp"

namespace rprime::host {
namespace {

std::string plot_script() {
  if (const char* env = std::getenv("RPRIME_PLOT_SCRIPT")) return env;
  const std::string data = posix::data_dir();
  if (data.empty()) return {};
  std::error_code ec;
  const std::string p = data + "/plot.py";
  return std::filesystem::exists(p, ec) ? p : std::string{};
}

}  // namespace

std::string world_json(const sim::world& w) {
  std::string text = view::world_json_text(w);  // the run folder's world.json: the live view's /world.json map
  text += '\n';
  return text;
}

void write_trajectory_csv(std::ostream& out, const std::string& arm, std::uint64_t seed,
                          const std::vector<experiment::trajectory_point>& points) {
  experiment::csv_writer w(out);
  w.header({"arm", "seed", "step", "phase", "x_mm", "y_mm", "bump", "theta_deg", "r0", "r1", "r2", "r3", "r4", "r5",
            "r6", "valid_mask", "state", "phi", "action", "reward"});
  std::uint64_t step = 0;
  for (const auto& p : points) {
    w.field(arm).field(seed).field(step++).field(to_string(p.ph));
    w.field(static_cast<double>(p.x_mm)).field(static_cast<double>(p.y_mm)).field(p.bump);
    w.field(static_cast<double>(p.theta_deg));
    for (const std::uint16_t r : p.range_mm) w.field(static_cast<unsigned>(r));
    w.field(static_cast<unsigned>(p.valid_mask)).field(static_cast<unsigned>(p.state));
    w.field(static_cast<double>(p.phi)).field(to_string(p.act)).field(static_cast<double>(p.reward));
    w.end_row();
  }
}

posix::result<void> make_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return posix::error{"cannot create directory '" + dir + "': " + ec.message()};
  if (!std::filesystem::is_directory(dir, ec)) return posix::error{"'" + dir + "' is not a directory"};
  return {};
}

posix::result<void> write_text(const std::string& dir, const std::string& name, const std::string& text) {
  return posix::write_file_atomic(dir + "/" + name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

std::vector<std::string> write_outputs(const std::string& dir, const std::vector<output_file>& files,
                                       std::vector<std::string>& errors) {
  std::vector<std::string> written;
  written.reserve(files.size());
  for (const output_file& f : files) {
    const auto s = write_text(dir, f.name, f.text);
    if (s.ok()) {
      written.push_back(dir + "/" + f.name);
    } else {
      errors.push_back(s.error().message);
    }
  }
  return written;
}

bool run_plots(const std::string& dir, std::ostream& msg) {
  const std::string python = "/usr/bin/python3";
  if (!posix::is_executable(python)) {
    msg << "plots: skipped, " << python << " not found (sudo apt-get install python3 python3-matplotlib)\n";
    return false;
  }
  const std::string script = plot_script();
  if (script.empty()) {
    msg << "plots: skipped, tools/plot.py not found (set RPRIME_PLOT_SCRIPT)\n";
    return false;
  }
  const posix::process_output run = posix::run_process({python, script, dir});
  if (!run.started) {
    msg << "plots: " << run.output << "\n";
    return false;
  }
  const std::string& text = run.output;
  const int code = run.exit_code;
  if (code == 3) {
    msg << "plots: skipped, matplotlib is not installed; install it with: sudo apt-get install python3-matplotlib\n";
    return false;
  }
  if (code != 0) {
    msg << "plots: " << script << " failed:\n" << text;
    return false;
  }
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) msg << "plot: " << line << "\n";
  return true;
}

}  // namespace rprime::host
