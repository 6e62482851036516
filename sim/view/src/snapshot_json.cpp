#include <cmath>
#include <ostream>
#include <streambuf>

#include "rprime/view/json.hpp"

namespace rprime::view {
namespace {

// Rounds to 0.1 (mm, degrees): the page draws pixels, the stream stays small.
double tenth(double v) { return std::isfinite(v) ? std::round(v * 10.0) / 10.0 : 0.0; }
double milli(double v) { return std::isfinite(v) ? std::round(v * 1000.0) / 1000.0 : 0.0; }

using json = nlohmann::ordered_json;

// Counts what is written to it and, with a string, appends it there.
class text_sink final : public std::streambuf {
 public:
  explicit text_sink(std::string* out) : out_(out) {}
  [[nodiscard]] std::size_t count() const { return count_; }

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return c;
    ++count_;
    if (out_ != nullptr) out_->push_back(traits_type::to_char_type(c));
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    count_ += static_cast<std::size_t>(n);
    if (out_ != nullptr) out_->append(s, static_cast<std::size_t>(n));
    return n;
  }

 private:
  std::string* out_;
  std::size_t count_ = 0;
};

// The segments as world_json's "segments" array, written to `sink` one
// [x1,y1,x2,y2] at a time (no document for millions of walls).
void write_segments(const sim::world& w, text_sink& sink) {
  std::ostream os(&sink);
  json seg = json::array({0.0, 0.0, 0.0, 0.0});
  os.put('[');
  bool first = true;
  for (const auto& s : w.segments()) {
    if (!first) os.put(',');
    first = false;
    seg[0] = s.a.x;
    seg[1] = s.a.y;
    seg[2] = s.b.x;
    seg[3] = s.b.y;
    os << seg;
  }
  os.put(']');
}

// world_json's keys after "segments".
json world_tail(const sim::world& w) {
  json j;
  json boxes = json::array();
  for (const auto& b : w.boxes()) {
    sim::vec2 c[4];
    sim::corners(b, c);
    boxes.push_back({{c[0].x, c[0].y}, {c[1].x, c[1].y}, {c[2].x, c[2].y}, {c[3].x, c[3].y}});
  }
  j["boxes"] = boxes;
  json circles = json::array();
  for (const auto& c : w.circles()) circles.push_back({c.center.x, c.center.y, c.radius});
  j["circles"] = circles;
  json paths = json::array();
  for (const auto& d : w.dynamics()) {
    json path = json::array();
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
  return j;
}

json robot_json(const sim::simulator& s) {
  json sonars = json::array();
  for (const auto& d : s.robot().sonars) sonars.push_back({d.x_mm, d.y_mm, d.theta_deg});
  return {{"name", s.robot().name},
          {"radius_mm", s.robot().radius_mm},
          {"cone_half_angle_deg", s.sonar().cone_half_angle_deg},
          {"max_range_mm", s.sonar().max_range_mm},
          {"sonars", sonars}};
}

// {"name":...,"segments":[...], then the tail's keys}: the bytes of the
// whole document's dump(), made in a string of exactly that size.
std::string compose(const sim::world& w, const json& tail) {
  const std::string head = "{\"name\":" + json(w.name).dump() + ",\"segments\":";
  const std::string rest = tail.dump();  // "{...}": its keys follow the segments
  text_sink counter(nullptr);
  write_segments(w, counter);
  std::string out;
  out.reserve(head.size() + counter.count() + rest.size() + 1);
  out += head;
  text_sink sink(&out);
  write_segments(w, sink);
  out += ',';
  out.append(rest, 1, std::string::npos);
  return out;
}

}  // namespace

nlohmann::ordered_json snapshot_json(const snapshot& s) {
  json j;
  j["schema"] = schema;
  j["seq"] = s.seq;
  j["source"] = s.source.view();
  j["phase"] = s.phase.view();
  j["step"] = s.step;
  j["time_ms"] = s.time_ms;
  j["wall_s"] = milli(s.wall_s);
  j["robot"] = {{"x_mm", tenth(s.x_mm)}, {"y_mm", tenth(s.y_mm)}, {"theta_deg", tenth(s.theta_deg)},
                {"radius_mm", tenth(s.radius_mm)}, {"bump", s.bump}};
  json ranges = json::array();
  json valid = json::array();
  for (std::size_t i = 0; i < s.sonar_count && i < s.range_mm.size(); ++i) {
    ranges.push_back(s.range_mm[i]);
    valid.push_back(((s.valid_mask >> i) & 1U) != 0);
  }
  j["sonar"] = {{"range_mm", ranges}, {"valid", valid}, {"bands_mm", s.bands_mm}};
  json people = json::array();
  for (std::size_t i = 0; i < s.people_count && i < s.people.size(); ++i) {
    const person& p = s.people[i];
    people.push_back({tenth(p.x_mm), tenth(p.y_mm), tenth(p.radius_mm)});
  }
  j["people"] = people;
  if (s.has_agent) {
    json chart = json::array();
    for (std::size_t i = 0; i < s.chart_count && i < s.chart.size(); ++i) chart.push_back(s.chart[i]);
    j["agent"] = {{"collisions", s.collisions},
                  {"rho", s.has_rho ? json(milli(s.rho)) : json(nullptr)},
                  {"state", s.state},
                  {"state_text", s.state_text.view()},
                  {"phi", milli(s.phi)},
                  {"action", s.action.view()},
                  {"reward", milli(s.reward)},
                  {"window_steps", s.window_steps},
                  {"window_collisions", s.window_collisions},
                  {"chart", chart}};
  } else {
    j["agent"] = nullptr;
  }
  if (s.link.present) {
    const link_info& l = s.link;
    j["link"] = {{"state", l.state.view()},     {"client", l.client.view()},
                 {"sips_per_s", tenth(l.sips_per_s)}, {"sips", l.sips},
                 {"commands", l.commands},      {"cmd_v_mm_s", tenth(l.cmd_v_mm_s)},
                 {"cmd_omega_deg_s", tenth(l.cmd_omega_deg_s)}};
  } else {
    j["link"] = nullptr;
  }
  return j;
}

nlohmann::ordered_json world_json(const sim::world& w) {
  json j;
  j["name"] = w.name;
  json segs = json::array();
  for (const auto& s : w.segments()) segs.push_back({s.a.x, s.a.y, s.b.x, s.b.y});
  j["segments"] = segs;
  const json tail = world_tail(w);
  for (const auto& [key, value] : tail.items()) j[key] = value;
  return j;
}

nlohmann::ordered_json world_json(const sim::simulator& s) {
  json j = world_json(s.get_world());
  j["robot"] = robot_json(s);
  return j;
}

std::string world_json_text(const sim::world& w) { return compose(w, world_tail(w)); }

std::string world_json_text(const sim::simulator& s) {
  json tail = world_tail(s.get_world());
  tail["robot"] = robot_json(s);
  return compose(s.get_world(), tail);
}

}  // namespace rprime::view
