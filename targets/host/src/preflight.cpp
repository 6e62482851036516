#include "rprime/host/preflight.hpp"

namespace rprime::host {

posix::result<void> check_run_files(const run_files& f) {
  const auto& outs = f.outputs;
  for (std::size_t i = 0; i < outs.size(); ++i) {
    const run_output& o = outs[i];
    if (o.path.empty()) continue;
    for (std::size_t j = 0; j < i; ++j) {
      if (!outs[j].path.empty() && posix::same_file(outs[j].path, o.path)) {
        return posix::error{outs[j].flag + " and " + o.flag + " name the same file '" + o.path +
                            "': one would overwrite the other"};
      }
    }
    for (const auto& [in_flag, in_path] : f.inputs) {
      if (!o.may_replace_input && !in_path.empty() && posix::same_file(in_path, o.path)) {
        return posix::error{o.flag + " '" + o.path + "' is the " + in_flag + " input: writing it would destroy it"};
      }
    }
    const auto w = o.in_place ? posix::check_stream_writable(o.path) : posix::check_writable(o.path);
    if (!w) return posix::error{o.flag + ": " + w.error().message};
  }
  return {};
}

}  // namespace rprime::host
