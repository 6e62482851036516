// rprime-can-dbc [FILE]: writes the DBC of the rprime CAN message set to
// FILE (or stdout). Exit status: 0; 1 if FILE cannot be written.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "rprime/can/dbc.hpp"

int main(int argc, char** argv) {
  if (argc > 2 || (argc == 2 && (std::strcmp(argv[1], "-h") == 0 || std::strcmp(argv[1], "--help") == 0))) {
    std::fprintf(argc > 2 ? stderr : stdout, "usage: rprime-can-dbc [FILE]\n");
    return argc > 2 ? 2 : 0;
  }
  const std::string text = rprime::can::render_dbc();
  std::FILE* out = argc == 2 ? std::fopen(argv[1], "wb") : stdout;
  if (out == nullptr) {
    std::fprintf(stderr, "rprime-can-dbc: %s: %s\n", argv[1], std::strerror(errno));
    return 1;
  }
  const bool ok = std::fwrite(text.data(), 1, text.size(), out) == text.size();
  // cppcheck-suppress useClosedFile ; false positive: out is closed in this expression, never used after
  const bool closed = argc == 2 ? std::fclose(out) == 0 : std::fflush(out) == 0;
  if (!ok || !closed) {
    std::fprintf(stderr, "rprime-can-dbc: write failed\n");
    return 1;
  }
  return 0;
}
