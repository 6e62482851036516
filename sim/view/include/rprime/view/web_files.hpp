// The page's own files (web/: index.html, view.js, view.css), found like
// the shipped worlds and read into memory once: the server never opens a
// path a request names.
#pragma once

#include <map>
#include <string>

#include "rprime/posix/result.hpp"

namespace rprime::view {

// One file the page needs.
struct web_file {
  std::string mime;     // Content-Type
  std::string content;  // the bytes
};

// The page's files, by request path ("/" is index.html).
using web_files = std::map<std::string, web_file>;

// The folder holding index.html: $RPRIME_VIEW_DIR, then posix::data_dir()'s
// view/ (an install's share/rprime/view; a build tree's share/rprime/view
// links to sim/view/web). "" when none has it.
std::string find_web_root();

// Reads index.html, view.js and view.css from `root` (find_web_root() when
// empty) into `out`. Fails, naming the file, if one is missing.
posix::result<void> load_web_files(const std::string& root, web_files& out);

}  // namespace rprime::view
