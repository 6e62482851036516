// A small RFC 4180 CSV writer. Fields containing a comma, quote, CR or LF
// are quoted, with quotes doubled. Doubles are written in their shortest
// round-trip form, so output is byte-identical across runs.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <ostream>
#include <string>
#include <string_view>

namespace rprime::experiment {

// Shortest text that parses back to exactly `v` ("nan"/"inf"/"-inf" for
// non-finite values).
std::string format_double(double v);

// Returns `field` quoted as CSV requires (unchanged when it needs no quotes).
std::string csv_escape(std::string_view field);

// Writes CSV rows field by field (see above).
class csv_writer {
 public:
  // Writes to `out`, which must outlive the writer.
  explicit csv_writer(std::ostream& out) : out_(&out) {}

  // Writes the header row.
  void header(std::initializer_list<std::string_view> names);

  // Appends one field to the current row (escaped as needed); the overloads
  // format numbers (doubles in shortest round-trip form) and bools (0/1).
  csv_writer& field(std::string_view s);
  csv_writer& field(const char* s) { return field(std::string_view{s}); }  // text
  csv_writer& field(const std::string& s) { return field(std::string_view{s}); }  // text
  csv_writer& field(double v);  // shortest round-trip form
  csv_writer& field(std::int64_t v);  // decimal
  csv_writer& field(std::uint64_t v);  // decimal
  csv_writer& field(int v) { return field(static_cast<std::int64_t>(v)); }  // decimal
  csv_writer& field(unsigned v) { return field(static_cast<std::uint64_t>(v)); }  // decimal
  csv_writer& field(bool v) { return field(static_cast<std::int64_t>(v ? 1 : 0)); }  // 0 or 1
  // Ends the current row.
  void end_row();

  // Rows ended so far (the header included).
  [[nodiscard]] std::size_t rows() const { return rows_; }

 private:
  void separator();
  std::ostream* out_;
  bool row_started_ = false;
  std::size_t rows_ = 0;
};

}  // namespace rprime::experiment
