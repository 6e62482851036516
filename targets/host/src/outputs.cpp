#include "rprime/host/outputs.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "rprime/experiment/csv.hpp"

namespace rprime::host {
namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string plot_script() {
  if (const char* env = std::getenv("RPRIME_PLOT_SCRIPT")) return env;
  std::error_code ec;
#ifdef RPRIME_SOURCE_PLOT_SCRIPT
  if (std::filesystem::exists(RPRIME_SOURCE_PLOT_SCRIPT, ec)) return RPRIME_SOURCE_PLOT_SCRIPT;
#endif
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto p = exe.parent_path() / ".." / "share" / "rprime" / "plot.py";
    if (std::filesystem::exists(p, ec)) return p.string();
  }
  return {};
}

}  // namespace

std::string world_json(const sim::world& w) {
  nlohmann::ordered_json j;
  j["name"] = w.name;
  auto segs = nlohmann::ordered_json::array();
  for (const auto& s : w.segments()) segs.push_back({s.a.x, s.a.y, s.b.x, s.b.y});
  j["segments"] = segs;
  auto boxes = nlohmann::ordered_json::array();
  for (const auto& b : w.boxes()) {
    sim::vec2 c[4];
    sim::corners(b, c);
    boxes.push_back({{c[0].x, c[0].y}, {c[1].x, c[1].y}, {c[2].x, c[2].y}, {c[3].x, c[3].y}});
  }
  j["boxes"] = boxes;
  auto circles = nlohmann::ordered_json::array();
  for (const auto& c : w.circles()) circles.push_back({c.center.x, c.center.y, c.radius});
  j["circles"] = circles;
  auto paths = nlohmann::ordered_json::array();
  for (const auto& d : w.dynamics()) {
    auto path = nlohmann::ordered_json::array();
    if (d.kind == sim::dynamic_obstacle::motion::path) {
      for (const auto& p : d.waypoints) path.push_back({p.x, p.y});
      if (d.loop && !d.waypoints.empty()) path.push_back({d.waypoints.front().x, d.waypoints.front().y});
    } else {
      const auto& a = d.area;
      path = {{a.min.x, a.min.y}, {a.max.x, a.min.y}, {a.max.x, a.max.y}, {a.min.x, a.max.y}, {a.min.x, a.min.y}};
    }
    paths.push_back(path);
  }
  j["dynamic_paths"] = paths;
  const sim::rect b = w.bounds();
  j["bounds"] = {b.min.x, b.min.y, b.max.x, b.max.y};
  return j.dump() + "\n";
}

void write_trajectory_csv(std::ostream& out, const std::string& arm, std::uint64_t seed,
                          const std::vector<trajectory_point>& points) {
  csv_writer w(out);
  w.header({"arm", "seed", "step", "phase", "x_mm", "y_mm", "bump"});
  std::uint64_t step = 0;
  for (const auto& p : points) {
    w.field(arm).field(seed).field(step++).field(to_string(p.ph));
    w.field(static_cast<double>(p.x_mm)).field(static_cast<double>(p.y_mm)).field(p.bump);
    w.end_row();
  }
}

file_status make_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return file_status::failure("cannot create directory '" + dir + "': " + ec.message());
  if (!std::filesystem::is_directory(dir, ec)) return file_status::failure("'" + dir + "' is not a directory");
  return file_status::success();
}

file_status write_text(const std::string& dir, const std::string& name, const std::string& text) {
  return write_file_atomic(dir + "/" + name, std::vector<std::uint8_t>(text.begin(), text.end()));
}

bool run_plots(const std::string& dir, std::ostream& msg) {
  const std::string python = "/usr/bin/python3";
  if (::access(python.c_str(), X_OK) != 0) {
    msg << "plots: skipped, " << python << " not found (sudo apt-get install python3 python3-matplotlib)\n";
    return false;
  }
  const std::string script = plot_script();
  if (script.empty()) {
    msg << "plots: skipped, tools/plot.py not found (set RPRIME_PLOT_SCRIPT)\n";
    return false;
  }
  const std::string cmd = shell_quote(python) + " " + shell_quote(script) + " " + shell_quote(dir) + " 2>&1";
  // The plotting script runs through the shell on purpose: every argument is shell_quote()d.
  FILE* p = ::popen(cmd.c_str(), "r");  // NOLINT(cert-env33-c): quoted arguments, see above
  if (p == nullptr) {
    msg << "plots: cannot run " << script << "\n";
    return false;
  }
  std::string text;
  char buf[1024];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  const int rc = ::pclose(p);
  const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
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
