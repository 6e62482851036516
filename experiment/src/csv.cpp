#include "rprime/experiment/csv.hpp"

#include <charconv>
#include <cmath>

namespace rprime::experiment {

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string csv_escape(std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(field);
  std::string out;
  out.reserve(field.size() + 2);
  out.push_back('"');
  for (char c : field) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

void csv_writer::separator() {
  if (row_started_) *out_ << ',';
  row_started_ = true;
}

void csv_writer::header(std::initializer_list<std::string_view> names) {
  for (auto n : names) field(n);
  end_row();
}

csv_writer& csv_writer::field(std::string_view s) {
  separator();
  *out_ << csv_escape(s);
  return *this;
}

csv_writer& csv_writer::field(double v) {
  separator();
  *out_ << format_double(v);
  return *this;
}

csv_writer& csv_writer::field(std::int64_t v) {
  separator();
  *out_ << v;
  return *this;
}

csv_writer& csv_writer::field(std::uint64_t v) {
  separator();
  *out_ << v;
  return *this;
}

void csv_writer::end_row() {
  *out_ << '\n';
  row_started_ = false;
  ++rows_;
}

}  // namespace rprime::experiment
