// Helpers for the end-to-end CLI tests: run rprime in-process, temp dirs.
#pragma once

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "rprime/host/cli.hpp"

namespace cli_test {

struct outcome {
  int code = -1;
  std::string out;
  std::string err;
};

inline outcome run_rprime(std::vector<std::string> args) {
  args.insert(args.begin(), "rprime");
  std::vector<const char*> argv;
  argv.reserve(args.size());
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  outcome o;
  o.code = rprime::host::run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  o.out = out.str();
  o.err = err.str();
  return o;
}

struct temp_dir {
  std::string path;
  temp_dir() {
    char tmpl[] = "/tmp/rprime_cli_e2e_XXXXXX";
    if (::mkdtemp(tmpl) != nullptr) path = tmpl;
  }
  ~temp_dir() { std::system(("rm -rf '" + path + "'").c_str()); }
  temp_dir(const temp_dir&) = delete;  // would remove the directory twice
  temp_dir& operator=(const temp_dir&) = delete;
  [[nodiscard]] std::string operator/(const std::string& name) const { return path + "/" + name; }
};

inline std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

inline bool exists(const std::string& p) { return std::ifstream(p).good(); }

}  // namespace cli_test
