#include "rprime/can/dbc.hpp"

#include <cinttypes>
#include <cstdio>

#include "rprime/can/message_set.hpp"

namespace rprime::can {
namespace {

// raw * num / den as the shortest decimal that round-trips.
std::string scaled(std::int64_t raw, std::int32_t num, std::int32_t den) {
  char buf[48];
  if (den == 1) {
    std::snprintf(buf, sizeof buf, "%" PRId64, raw * num);
  } else {
    std::snprintf(buf, sizeof buf, "%.10g", static_cast<double>(raw * num) / den);
  }
  return buf;
}

node receiver(node sender) { return sender == node::controller ? node::robot : node::controller; }

}  // namespace

std::string render_dbc() {
  std::string out;
  char line[512];
  out +=
      "VERSION \"rprime\"\n\n\n"
      "NS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\n"
      "BS_:\n\n"
      "BU_: controller robot\n\n";
  for (const message_def& m : messages) {
    std::snprintf(line, sizeof line, "\nBO_ %u %s: %u %s\n", unsigned{m.id}, m.name, unsigned{m.dlc},
                  to_string(m.sender));
    out += line;
    for (std::size_t i = 0; i < m.signal_count; ++i) {
      const signal_def& s = m.signals[i];
      std::snprintf(line, sizeof line, " SG_ %s : %u|%u@1%c (%s,0) [%s|%s] \"%s\" %s\n", s.name,
                    unsigned{s.start_bit}, unsigned{s.length}, s.is_signed ? '-' : '+',
                    scaled(1, s.factor_num, s.factor_den).c_str(),
                    scaled(s.raw_min, s.factor_num, s.factor_den).c_str(),
                    scaled(s.raw_max, s.factor_num, s.factor_den).c_str(), s.unit,
                    to_string(receiver(m.sender)));
      out += line;
    }
  }
  out += "\n\nCM_ \"rprime CAN message set. Generated from hal/can/include/rprime/can/message_set.hpp "
         "by rprime-can-dbc: do not edit.\";\n";
  for (const message_def& m : messages) {
    std::snprintf(line, sizeof line, "CM_ BO_ %u \"%s\";\n", unsigned{m.id}, m.comment);
    out += line;
    for (std::size_t i = 0; i < m.signal_count; ++i) {
      std::snprintf(line, sizeof line, "CM_ SG_ %u %s \"%s\";\n", unsigned{m.id}, m.signals[i].name,
                    m.signals[i].comment);
      out += line;
    }
  }
  out += "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n";
  out += "BA_DEF_DEF_ \"GenMsgCycleTime\" 0;\n";
  for (const message_def& m : messages) {
    if (m.period_ms == 0) continue;
    std::snprintf(line, sizeof line, "BA_ \"GenMsgCycleTime\" BO_ %u %u;\n", unsigned{m.id},
                  unsigned{m.period_ms});
    out += line;
  }
  for (const message_def& m : messages) {
    for (std::size_t i = 0; i < m.signal_count; ++i) {
      const signal_def& s = m.signals[i];
      if (s.values == nullptr) continue;
      std::snprintf(line, sizeof line, "VAL_ %u %s", unsigned{m.id}, s.name);
      out += line;
      for (std::size_t v = 0; v < s.value_count; ++v) {
        std::snprintf(line, sizeof line, " %d \"%s\"", static_cast<int>(s.values[v].raw), s.values[v].name);
        out += line;
      }
      out += " ;\n";
    }
  }
  return out;
}

}  // namespace rprime::can
