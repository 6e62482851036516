#include "rprime/view/web_files.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "rprime/posix/process.hpp"

namespace rprime::view {
namespace fs = std::filesystem;

std::string find_web_root() {
  std::vector<fs::path> candidates;
  if (const char* e = std::getenv("RPRIME_VIEW_DIR"); e != nullptr && *e != '\0') candidates.emplace_back(e);
  if (const std::string data = posix::data_dir(); !data.empty()) candidates.push_back(fs::path(data) / "view");
  std::error_code ec;
  for (const fs::path& p : candidates) {
    if (fs::is_regular_file(p / "index.html", ec)) return p.string();
  }
  return {};
}

posix::result<void> load_web_files(const std::string& root_in, web_files& out) {
  const std::string root = root_in.empty() ? find_web_root() : root_in;
  if (root.empty()) {
    return posix::error{"the view's page (index.html) was not found: set RPRIME_VIEW_DIR or install share/rprime/view"};
  }
  struct entry {
    const char* route;
    const char* file;
    const char* mime;
  };
  const entry entries[] = {{"/", "index.html", "text/html; charset=utf-8"},
                           {"/view.js", "view.js", "text/javascript; charset=utf-8"},
                           {"/view.css", "view.css", "text/css; charset=utf-8"}};
  web_files files;
  for (const entry& e : entries) {
    const fs::path p = fs::path(root) / e.file;
    std::ifstream in(p, std::ios::binary);
    if (!in) {
      return posix::error{"cannot read the view's page file '" + p.string() + "'"};
    }
    std::ostringstream text;
    text << in.rdbuf();
    files[e.route] = web_file{e.mime, text.str()};
  }
  out = std::move(files);
  return {};
}

}  // namespace rprime::view
