// ARIA / MobileSim .map import: the LINES section and the RobotHome cairn.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <string>

#include "rprime/sim/loader.hpp"

namespace rprime::sim {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// The first few blank-separated fields of a line, without allocating (a
// map has millions of lines); `count` counts every field.
struct fields {
  static constexpr std::size_t kept = 5;
  std::array<std::string_view, kept> t{};
  std::size_t count = 0;
  [[nodiscard]] std::size_t size() const { return count; }
  [[nodiscard]] bool empty() const { return count == 0; }
  std::string_view operator[](std::size_t i) const { return t[i]; }  // pre: i < min(size(), kept)
};

fields tokens(std::string_view s) {
  fields out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > start) {
      if (out.count < fields::kept) out.t[out.count] = s.substr(start, i - start);
      ++out.count;
    }
  }
  return out;
}

// How many segments LINES may hold: the header's NumLines when it gives
// one no larger than the lines left in the text, else those lines.
std::size_t lines_hint(std::size_t numlines, std::string_view rest) {
  const auto left = static_cast<std::size_t>(std::count(rest.begin(), rest.end(), '\n')) + 1;
  return numlines > 0 && numlines <= left ? numlines : left;
}

bool to_double(std::string_view t, double& out) {
  const char* end = t.data() + t.size();
  const auto r = std::from_chars(t.data(), end, out);
  return r.ec == std::errc{} && r.ptr == end && std::isfinite(out);
}

enum class section : std::uint8_t { header, lines, other_data };

// A data section name ARIA writes: LINES, DATA, or a scan type's
// TYPE_LINES / TYPE_DATA (2D-Map-Ex2; TYPE in A-Z, 0-9, _).
bool is_section_name(std::string_view w) {
  if (w == "LINES" || w == "DATA") return true;
  for (const std::string_view suffix : {std::string_view("_LINES"), std::string_view("_DATA")}) {
    if (w.size() <= suffix.size() || w.substr(w.size() - suffix.size()) != suffix) continue;
    const std::string_view type = w.substr(0, w.size() - suffix.size());
    bool ok = true;
    for (const char c : type) ok = ok && ((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_');
    if (ok) return true;
  }
  return false;
}

// A line's first 32 bytes, printable ('?' for any other byte), "..." if
// cut, in single quotes: for an error message.
std::string quoted_excerpt(std::string_view s) {
  std::string out(1, '\'');
  for (const char c : s.substr(0, 32)) out += (c >= 0x20 && c < 0x7F) ? c : '?';
  if (s.size() > 32) out += "...";
  out += '\'';
  return out;
}

}  // namespace

load_result<world> parse_map(std::string_view text, std::string_view source) {
  const std::string src(source);
  auto error = [&](std::uint32_t line, const std::string& msg) { return load_error{src, line, 0, msg}; };
  world w;
  section sec = section::header;
  std::uint32_t line_no = 0;
  bool intro = false;
  std::size_t numlines = 0;  // the header's NumLines, 0 if none
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view raw = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty()) continue;
    if (!intro) {
      if (line.substr(0, 6) != "2D-Map") {
        return error(line_no, "not an ARIA map: the first line must be 2D-Map, 2D-Map-Ex or 2D-Map-Ex2");
      }
      intro = true;
      continue;
    }
    // A data section intro is one of ARIA's section names on its own line.
    // Any other word there is an error at that line, never a new section:
    // inside LINES it would silently drop the walls after it.
    if (is_section_name(line)) {
      sec = line == "LINES" ? section::lines : section::other_data;
      if (sec == section::lines) w.reserve_segments(lines_hint(numlines, text.substr(std::min(pos, text.size()))));
      continue;
    }
    if (sec != section::lines && line.find(':') == std::string_view::npos &&
        line.find_first_of(" \t") == std::string_view::npos) {
      return error(line_no, quoted_excerpt(line) +
                                " is not a map section (ARIA's are LINES, DATA and a scan type's TYPE_LINES / "
                                "TYPE_DATA) nor a 'Key: value' header line");
    }
    if (sec == section::lines) {
      const auto t = tokens(line);
      double v[4] = {};
      if (t.size() != 4) {
        return error(line_no, "LINES: expected 4 numbers 'x1 y1 x2 y2' in mm, got " + std::to_string(t.size()) +
                                  " field" + (t.size() == 1 ? "" : "s") + " (" + quoted_excerpt(line) + ")");
      }
      for (std::size_t k = 0; k < 4; ++k) {
        if (!to_double(t[k], v[k])) return error(line_no, "LINES: '" + std::string(t[k]) + "' is not a number");
      }
      for (const double c : v) {
        if (std::fabs(c) > max_coordinate_mm) return error(line_no, "LINES: coordinate beyond +/-1e8 mm (100 km)");
      }
      const segment s{{v[0], v[1]}, {v[2], v[3]}};
      if (s.a == s.b) continue;  // zero-length lines appear in real maps: skipped
      (void)w.add_segment(s);
      continue;
    }
    if (sec == section::other_data) continue;
    // Header (metadata) line "Key: values".
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    const std::string_view key = line.substr(0, colon);
    if (key == "NumLines") {
      const auto t = tokens(line.substr(colon + 1));
      double n = 0;
      if (t.size() == 1 && to_double(t[0], n) && n >= 1 && n < 1e9) numlines = static_cast<std::size_t>(n);
      continue;
    }
    if (key != "Cairn") continue;
    const auto t = tokens(line.substr(colon + 1));
    if (t.empty() || t[0] != "RobotHome") continue;
    double x = 0, y = 0, th = 0;
    if (t.size() < 4 || !to_double(t[1], x) || !to_double(t[2], y) || !to_double(t[3], th)) {
      return error(line_no, "Cairn: RobotHome: expected 'Cairn: RobotHome x y theta ...' with numbers");
    }
    if (w.home) return error(line_no, "Cairn: RobotHome: the map has more than one RobotHome");
    if (std::fabs(x) > max_coordinate_mm || std::fabs(y) > max_coordinate_mm) {
      return error(line_no, "Cairn: RobotHome: coordinate beyond +/-1e8 mm (100 km)");
    }
    w.home = vec2{x, y};
  }
  if (!intro) return error(0, "empty file: not an ARIA map");
  if (w.edges().empty()) return error(0, "the map has no LINES (only LINES are imported; DATA points are ignored)");
  return w;
}

}  // namespace rprime::sim
