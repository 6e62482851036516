// Variants beyond the paper on the paper's encoder: fuzzy state interpolation
// (weights, crisp equivalence, a double reference), Differential Q, φ^k,
// ρ0, the annealed ρ rate, validation, and version-2 policy images.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "core/scenario.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/crc32.hpp"
#include "rprime/core/interpolating_agent.hpp"
#include "rprime/core/policy_image.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {

const algorithm all_algos[] = {algorithm::r, algorithm::rprime, algorithm::q,
                               algorithm::qprime, algorithm::diffq, algorithm::diffqprime};

// The toy world with every reading moved to the middle of its class, away
// from every transition band: each signal has one set with degree 1.
observation snapped(const observation& o) {
  observation s = o;
  for (auto& mm : s.range_mm) {
    if (mm < 375) {
      mm = 300;
    } else if (mm < 750) {
      mm = 650;
    } else if (mm < 1425) {
      mm = 1200;
    } else {
      mm = 3000;
    }
  }
  return s;
}

// Runs the golden scenario's world on `c` (2000 teacher + 8000 learning
// steps), observations optionally snapped; `on_step(i, obs, action)`.
template <class C, class F>
void run_world(C& c, const agent_config& cfg, bool snap, F&& on_step) {
  c.reset();
  REQUIRE(c.configure(cfg) == status::ok);
  test::toy_world w(test::golden_world_seed);
  for (int i = 0; i < test::golden_total_steps; ++i) {
    const observation o = snap ? snapped(w.observe()) : w.observe();
    const action a = i < test::golden_teach_steps ? c.teach_step(o, test::toy_world::teacher(o)) : c.learn_step(o);
    on_step(i, o, a);
    w.apply(a);
  }
}

paper_controller g_crisp;
fuzzy_paper_controller g_fuzzy;

using test::es;
agent_config hand_config(algorithm algo) {
  agent_config c;
  c.algo = algo;
  c.alpha = q30::from_ratio(1, 2);
  c.r.beta = q30::from_ratio(1, 4);
  c.diffq.eta = q30::from_ratio(1, 2);
  c.q.gamma = q30::from_ratio(1, 2);
  c.epsilon = q30{};
  return c;
}
q16 v(double x) { return q16::from_double(x); }

// Degree of set s for reading mm (valid), by the trapezoid formula in double.
double degree_double(const band_config& b, double mm, int s) {
  mm = std::fmin(std::fmax(mm, 200.0), 5000.0);
  auto rise = [&](int i) {  // the upper set's degree across band i
    const double lo = b.boundary_mm[i] - b.half_width_mm[i];
    const double hi = b.boundary_mm[i] + b.half_width_mm[i];
    return mm <= lo ? 0.0 : mm >= hi ? 1.0 : (mm - lo) / (hi - lo);
  };
  const double up = s == 0 ? 1.0 : rise(s - 1);
  const double down = s == 3 ? 0.0 : rise(s);
  return up - down;
}

}  // namespace

TEST_CASE("fuzzy states: weights are the products of the per-signal degrees and sum to one", "[core][variants]") {
  const three_signal_encoder enc;
  const band_config b{};
  test::toy_world w(99);
  int multi = 0;
  for (int i = 0; i < 3000; ++i) {
    observation o = w.observe();
    o.bump = false;
    o.valid_mask = 0x7F;
    fuzzy_neighbour n[8];
    const std::uint8_t count = fuzzy_neighbours(enc, o, 0, n);
    REQUIRE(count >= 1);
    REQUIRE(count <= 8);
    multi += count > 1 ? 1 : 0;
    std::int32_t sum = 0;
    std::int32_t heaviest = 0;
    std::uint16_t front = o.range_mm[1];
    for (unsigned d = 2; d <= 5; ++d) front = o.range_mm[d] < front ? o.range_mm[d] : front;
    const double mm[3] = {double(o.range_mm[0]), double(front), double(o.range_mm[6])};
    for (std::uint8_t j = 0; j < count; ++j) {
      CHECK(n[j].weight.raw > 0);
      CHECK(n[j].state < 64);
      for (std::uint8_t k = 0; k < j; ++k) CHECK(n[k].state != n[j].state);
      sum += n[j].weight.raw;
      heaviest = n[j].weight.raw > heaviest ? n[j].weight.raw : heaviest;
      const double expect = degree_double(b, mm[0], (n[j].state >> 4) & 3) *
                            degree_double(b, mm[1], (n[j].state >> 2) & 3) * degree_double(b, mm[2], n[j].state & 3);
      CHECK(std::fabs(n[j].weight.to_double() - expect) <= 5e-4);
    }
    CHECK(sum == q16::one_raw);
    // The crisp state (every signal's winning set) is the heaviest neighbour.
    const encoded_state e = enc.encode(o);
    bool found = false;
    for (std::uint8_t j = 0; j < count; ++j) {
      if (n[j].state == e.state) {
        found = true;
        CHECK(n[j].weight.raw >= heaviest - 4);
      }
    }
    CHECK(found);
  }
  CHECK(multi > 300);  // the toy world's readings fall into bands often

  observation o{};
  o.valid_mask = 0x7F;
  for (auto& mm : o.range_mm) mm = 450;  // every signal exactly on the nearest|near boundary
  fuzzy_neighbour n[8];
  REQUIRE(fuzzy_neighbours(enc, o, 0, n) == 8);
  for (const auto& x : n) CHECK(x.weight.raw == q16::one_raw / 8);
  o.bump = true;
  REQUIRE(fuzzy_neighbours(enc, o, 0, n) == 1);
  CHECK(n[0].state == three_signal_encoder::bump_state);
  CHECK(n[0].weight == q16::one());
  o.bump = false;
  for (auto& mm : o.range_mm) mm = 3000;
  REQUIRE(fuzzy_neighbours(enc, o, 0, n) == 1);
  CHECK(n[0].state == 63);
  CHECK(n[0].weight == q16::one());
}

TEST_CASE("pruned fuzzy states keep the heaviest neighbours, renormalised", "[core][variants]") {
  set_degrees sig[3]{};
  sig[0].degree[1] = q16::from_ratio(7, 10);
  sig[0].degree[2] = q16::from_raw(q16::one_raw - sig[0].degree[1].raw);
  sig[1].degree[0] = q16::from_ratio(1, 4);
  sig[1].degree[1] = q16::from_raw(q16::one_raw - sig[1].degree[0].raw);
  sig[2].degree[3] = q16::one();
  fuzzy_neighbour all[8];
  fuzzy_neighbour top[8];
  REQUIRE(expand_neighbours(sig, 3, 0, all) == 4);
  // Enumeration: signal 0 lower set first; weights 0.7*0.25, 0.7*0.75, 0.3*0.25, 0.3*0.75.
  CHECK(all[0].state == ((1 << 4) | (0 << 2) | 3));
  CHECK(all[1].state == ((2 << 4) | (0 << 2) | 3));
  CHECK(all[2].state == ((1 << 4) | (1 << 2) | 3));
  CHECK(std::fabs(all[2].weight.to_double() - 0.525) < 1e-4);
  REQUIRE(expand_neighbours(sig, 3, 2, top) == 2);
  CHECK(top[0].state == all[2].state);  // 0.525
  CHECK(top[1].state == all[3].state);  // 0.225
  CHECK(top[0].weight.raw + top[1].weight.raw == q16::one_raw);
  CHECK(std::fabs(top[0].weight.to_double() - 0.525 / 0.75) < 1e-4);
  REQUIRE(expand_neighbours(sig, 3, 1, top) == 1);
  CHECK(top[0].weight == q16::one());
  REQUIRE(expand_neighbours(sig, 3, 8, top) == 4);  // K >= count keeps all
}

TEST_CASE("interpolation reproduces the crisp agent bit for bit when every reading is outside the bands",
          "[core][variants]") {
  for (const algorithm algo : all_algos) {
    INFO("algorithm " << to_string(algo));
    agent_config cfg = test::golden_config();
    cfg.algo = algo;
    cfg.interpolate = true;
    action crisp_actions[test::golden_total_steps];
    run_world(g_crisp, cfg, true, [&](int i, const observation&, action a) { crisp_actions[i] = a; });
    int differ = 0;
    run_world(g_fuzzy, cfg, true, [&](int i, const observation&, action a) {
      differ += a != crisp_actions[i] ? 1 : 0;
      CHECK(g_fuzzy.neighbour_count() == 1);
    });
    CHECK(differ == 0);
    CHECK(g_fuzzy.table_crc() == g_crisp.table_crc());
    CHECK(g_fuzzy.rho_raw() == g_crisp.rho_raw());
    CHECK(g_fuzzy.counters().rho_updates == g_crisp.counters().rho_updates);
    CHECK(g_fuzzy.counters().updates == 9999);
    CHECK(g_fuzzy.saturations() == 0);
  }
}

namespace {
// Double-precision interpolated learner fed the controller's fuzzy states
// and actions (Q, Q', DiffQ, DiffQ'; R/R' as well, with ρ compared loosely).
class fuzzy_reference {
 public:
  explicit fuzzy_reference(const agent_config& c) : c_(c) {}
  void step(const fuzzy_neighbour* n, std::uint8_t count, double phi, bool bump, action a) {
    if (has_prev_) {
      const double r = bump ? c_.rewards.bump.to_double() : c_.rewards.of(prev_a_).to_double();
      double ph = c_.phi == phi_source::reached ? phi : prev_phi_;
      ph = std::pow(ph, c_.phi_power);
      const double rp = is_weighted(c_.algo) ? r * ph : r;
      const int pa = static_cast<int>(prev_a_);
      const double vsa = value(prev_, prev_count_, pa);
      const double next_max = max_value(n, count);
      double delta = 0;
      if (is_q_learning(c_.algo)) {
        delta = rp + c_.q.gamma.to_double() * next_max - vsa;
      } else {
        delta = rp - rho_ + next_max - vsa;
      }
      for (std::uint8_t i = 0; i < prev_count_; ++i) {
        q_[prev_[i].state][pa] += c_.alpha.to_double() * delta * prev_[i].weight.to_double();
      }
      if (is_differential(c_.algo)) {
        rho_ += c_.diffq.eta.to_double() * c_.alpha.to_double() * delta;
      } else if (!is_q_learning(c_.algo)) {
        const double vs_max = max_value(prev_, prev_count_);
        if (value(prev_, prev_count_, pa) >= vs_max - 1e-9) rho_ += c_.r.beta.to_double() * (rp - rho_ + max_value(n, count) - vs_max);
      }
    }
    has_prev_ = true;
    std::memcpy(prev_, n, sizeof(fuzzy_neighbour) * count);
    prev_count_ = count;
    prev_a_ = a;
    prev_phi_ = phi;
  }
  double q(int s, int a) const { return q_[s][a]; }
  double rho() const { return rho_; }

 private:
  double value(const fuzzy_neighbour* n, std::uint8_t count, int a) const {
    double v = 0;
    for (std::uint8_t j = 0; j < count; ++j) v += n[j].weight.to_double() * q_[n[j].state][a];
    return v;
  }
  double max_value(const fuzzy_neighbour* n, std::uint8_t count) const {
    double m = value(n, count, 0);
    for (int a = 1; a < 4; ++a) m = std::fmax(m, value(n, count, a));
    return m;
  }
  agent_config c_;
  double q_[65][4]{};
  double rho_ = 0;
  bool has_prev_ = false;
  fuzzy_neighbour prev_[8]{};
  std::uint8_t prev_count_ = 0;
  action prev_a_ = action::forward;
  double prev_phi_ = 1;
};
}  // namespace

TEST_CASE("interpolated Q, Q', DiffQ and DiffQ' track a double reference over 10,000 steps", "[core][variants]") {
  const algorithm algos[] = {algorithm::q, algorithm::qprime, algorithm::diffq, algorithm::diffqprime};
  for (const algorithm algo : algos) {
    INFO("algorithm " << to_string(algo));
    agent_config cfg = test::golden_config();
    cfg.algo = algo;
    cfg.interpolate = true;
    cfg.phi_power = 2;
    fuzzy_reference ref(cfg);
    int multi = 0;
    run_world(g_fuzzy, cfg, false, [&](int, const observation&, action a) {
      const step_record& r = g_fuzzy.last();
      multi += g_fuzzy.neighbour_count() > 1 ? 1 : 0;
      ref.step(g_fuzzy.neighbours(), g_fuzzy.neighbour_count(), r.phi.to_double(), r.bump, a);
    });
    double worst = 0;
    for (int s = 0; s < 65; ++s) {
      for (int a = 0; a < 4; ++a) {
        worst = std::fmax(worst, std::fabs(g_fuzzy.value_double(static_cast<std::uint16_t>(s), static_cast<action>(a)) -
                                           ref.q(s, a)));
      }
    }
    INFO("worst table error " << worst << ", rho " << g_fuzzy.rho_double() << " vs " << ref.rho());
    CHECK(multi > 1000);
    CHECK(worst <= 0.5);
    CHECK(g_fuzzy.saturations() == 0);
    if (is_differential(algo)) {
      CHECK(ref.rho() != 0.0);
      CHECK(std::fabs(g_fuzzy.rho_double() - ref.rho()) <= 0.01 * std::fabs(ref.rho()) + 0.01);
    }
  }
}

TEST_CASE("crisp DiffQ tracks a double reference over the golden scenario", "[core][variants]") {
  for (const algorithm algo : {algorithm::diffq, algorithm::diffqprime}) {
    INFO("algorithm " << to_string(algo));
    agent_config cfg = test::golden_config();
    cfg.algo = algo;
    double q[65][4]{};
    double rho = 0;
    bool has_prev = false;
    std::uint16_t ps = 0;
    action pa = action::forward;
    test::run_golden_scenario(g_crisp, cfg, [&](int, const observation&, action a) {
      const step_record& r = g_crisp.last();
      if (has_prev) {
        const double rew = r.bump ? cfg.rewards.bump.to_double() : cfg.rewards.of(pa).to_double();
        const double rp = is_weighted(algo) ? rew * r.phi.to_double() : rew;
        double m = q[r.state][0];
        for (int b = 1; b < 4; ++b) m = std::fmax(m, q[r.state][b]);
        const double delta = rp - rho + m - q[ps][static_cast<int>(pa)];
        q[ps][static_cast<int>(pa)] += cfg.alpha.to_double() * delta;
        rho += cfg.diffq.eta.to_double() * cfg.alpha.to_double() * delta;
      }
      has_prev = true;
      ps = r.state;
      pa = a;
    });
    double worst = 0;
    for (int s = 0; s < 65; ++s) {
      for (int a = 0; a < 4; ++a) {
        worst = std::fmax(worst, std::fabs(g_crisp.value_double(static_cast<std::uint16_t>(s), static_cast<action>(a)) - q[s][a]));
      }
    }
    INFO("worst " << worst << ", rho " << g_crisp.rho_double() << " vs " << rho);
    CHECK(worst <= 0.5);
    CHECK(rho != 0.0);
    CHECK(std::fabs(g_crisp.rho_double() - rho) <= 0.01 * std::fabs(rho));
    CHECK(g_crisp.counters().rho_updates == g_crisp.counters().updates);
  }
}

TEST_CASE("DiffQ updates worked by hand, with and without an annealed rate", "[core][variants]") {
  static paper_controller c;
  c.reset();
  REQUIRE(c.configure(hand_config(algorithm::diffq)) == status::ok);
  (void)c.teach(es(5, q16::one()), action::forward);
  (void)c.teach(es(10, q16::from_ratio(3, 4)), action::spin_left);
  // δ = 100 − 0 + 0 − 0 = 100 (unweighted); Q(5,f) = 50; ρ = 0.5·0.5·100 = 25.
  CHECK(c.value(5, action::forward) == v(50));
  CHECK(c.rho() == v(25));
  CHECK(c.last().rho_updated);
  (void)c.teach(es(64, q16::one(), true), action::backward);
  // δ = −700 − 25 + 0 − 0 = −725; Q(10,sl) = −362.5; ρ = 25 − 181.25 = −156.25.
  CHECK(c.value(10, action::spin_left) == v(-362.5));
  CHECK(c.rho() == v(-156.25));

  agent_config an = hand_config(algorithm::diffq);
  an.beta_anneal = 1;  // rate / (1 + t): t = 0, then 1
  c.reset();
  REQUIRE(c.configure(an) == status::ok);
  (void)c.teach(es(5, q16::one()), action::forward);
  (void)c.teach(es(10, q16::one()), action::spin_left);
  CHECK(c.rho() == v(25));
  (void)c.teach(es(64, q16::one(), true), action::backward);
  CHECK(c.rho() == v(25 - 0.125 * 725));  // −65.625

  // R with an annealed β: τ = 1, so the second ρ step uses β/2.
  agent_config r = hand_config(algorithm::r);
  r.beta_anneal = 1;
  c.reset();
  REQUIRE(c.configure(r) == status::ok);
  (void)c.teach(es(5, q16::one()), action::forward);
  (void)c.teach(es(10, q16::one()), action::forward);
  // R(5,f) = 0.5·100 = 50; greedy: ρ = 0.25·(100 − 0 + 0 − 50) = 12.5.
  CHECK(c.rho() == v(12.5));
  (void)c.teach(es(20, q16::one()), action::forward);
  // R(10,f) = 0.5·(100 − 12.5) = 43.75; ρ += 0.125·(100 − 12.5 + 0 − 43.75) = 5.46875.
  CHECK(c.value(10, action::forward) == v(43.75));
  CHECK(c.rho() == v(12.5 + 5.46875));
}

TEST_CASE("phi^k weights the reward and k = 1 is the paper's R' exactly", "[core][variants]") {
  agent_config cfg = test::golden_config();
  cfg.phi_power = 1;
  test::run_golden_scenario(g_crisp, cfg, [](int, const observation&, action) {});
  CHECK(g_crisp.table_crc() == test::golden_table_crc);
  CHECK(g_crisp.rho_raw().raw == test::golden_rho_raw);

  static paper_controller c;
  for (std::uint8_t k = 1; k <= 4; ++k) {
    INFO("k " << int{k});
    agent_config h = hand_config(algorithm::rprime);
    h.phi_power = k;
    c.reset();
    REQUIRE(c.configure(h) == status::ok);
    (void)c.teach(es(5, q16::one()), action::forward);
    (void)c.teach(es(10, q16::from_ratio(3, 4)), action::forward);
    CHECK(c.last().phi_used == v(std::pow(0.75, k)));
    CHECK(c.last().weighted_reward == v(100 * std::pow(0.75, k)));
    CHECK(c.value(5, action::forward) == v(50 * std::pow(0.75, k)));
  }
  agent_config acted = hand_config(algorithm::qprime);
  acted.phi = phi_source::acted;
  acted.phi_power = 3;
  c.reset();
  REQUIRE(c.configure(acted) == status::ok);
  (void)c.teach(es(5, q16::from_ratio(1, 2)), action::forward);
  (void)c.teach(es(10, q16::one()), action::forward);
  CHECK(c.last().weighted_reward == v(12.5));  // 100 · 0.5^3, φ of the state acted in
}

TEST_CASE("rho starts at rho_init after reset and on a fresh configure, and is kept afterwards", "[core][variants]") {
  static paper_controller c;
  c.reset();
  agent_config cfg = hand_config(algorithm::r);
  cfg.rho_init = v(40);
  REQUIRE(c.configure(cfg) == status::ok);
  CHECK(c.rho() == v(40));
  (void)c.teach(es(5, q16::one()), action::forward);
  (void)c.teach(es(10, q16::one()), action::forward);
  // R(5,f) = 0.5·(100 − 40) = 30; greedy: ρ = 40 + 0.25·(100 − 40 + 0 − 30) = 47.5.
  CHECK(c.value(5, action::forward) == v(30));
  CHECK(c.rho() == v(47.5));
  cfg.rho_init = v(-5);
  REQUIRE(c.configure(cfg) == status::ok);  // not fresh: ρ kept
  CHECK(c.rho() == v(47.5));
  c.reset();
  CHECK(c.rho() == v(-5));
}

TEST_CASE("variant configurations are validated with a reason", "[core][variants]") {
  agent_config c;
  c.phi_power = 0;
  CHECK(describe_invalid(c) != nullptr);
  c.phi_power = 5;
  CHECK(validate(c) == status::invalid_argument);
  c = agent_config{};
  c.diffq.eta = q30{};
  CHECK(validate(c) == status::invalid_argument);
  c = agent_config{};
  c.rho_init = v(1000.5);
  CHECK(validate(c) == status::invalid_argument);
  c = agent_config{};
  c.algo = static_cast<algorithm>(6);
  CHECK(validate(c) == status::invalid_argument);
  c = agent_config{};
  c.algo = algorithm::diffqprime;
  c.q.gamma = q30::one();  // γ is not used by DiffQ
  CHECK(validate(c) == status::ok);
  CHECK(std::strcmp(to_string(algorithm::diffq), "diffq") == 0);
  CHECK(std::strcmp(to_string(algorithm::diffqprime), "diffqprime") == 0);
  CHECK(is_weighted(algorithm::diffqprime));
  CHECK_FALSE(is_q_learning(algorithm::diffq));
}

namespace {
std::uint8_t g_img[image_size_max<three_signal_encoder>()];
std::uint8_t g_bad[image_size_max<three_signal_encoder>()];
void reseal(std::uint8_t* b, std::size_t n) {
  const std::uint32_t crc = crc32(b, n - 4);
  for (int i = 0; i < 4; ++i) b[n - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
}
}  // namespace

TEST_CASE("policy images: version 1 for paper configurations, version 2 round-trips every variant field",
          "[core][variants][image]") {
  // Paper configuration: version 1, the old size, byte for byte as before.
  run_world(g_crisp, test::golden_config(), false, [](int, const observation&, action) {});
  auto n = save_image(g_crisp, 4, g_img, sizeof g_img);
  REQUIRE(n.ok());
  CHECK(n.value() == image_size<three_signal_encoder>());
  CHECK(g_img[4] == 1);
  CHECK(g_img[6] == 88);
  const std::size_t v1_size = n.value();
  static std::uint8_t v1[image_size<three_signal_encoder>()];
  std::memcpy(v1, g_img, v1_size);

  agent_config cfg = test::golden_config();
  cfg.algo = algorithm::diffqprime;
  cfg.phi = phi_source::acted;
  cfg.phi_power = 3;
  cfg.rho_init = v(-12.25);
  cfg.beta_anneal = 123456;
  cfg.diffq.eta = q30::from_ratio(3, 10);
  cfg.interpolate = true;
  cfg.prune = 5;
  run_world(g_fuzzy, cfg, false, [](int, const observation&, action) {});
  // A v2 image does not fit a v1-sized buffer.
  CHECK(save_image(g_fuzzy, 7, g_img, image_size<three_signal_encoder>()).error() == status::out_of_range);
  n = save_image(g_fuzzy, 7, g_img, sizeof g_img);
  REQUIRE(n.ok());
  CHECK(n.value() == image_size_max<three_signal_encoder>());
  CHECK(n.value() == image_size_for(cfg, 65));
  CHECK(g_img[4] == 2);
  CHECK(g_img[6] == 104);
  const auto info = inspect_image<three_signal_encoder>(g_img, n.value());
  REQUIRE(info.ok());
  CHECK(info.value().version == 2);
  CHECK(info.value().config == g_fuzzy.config());
  CHECK(info.value().generation == 7);

  // It loads back into a controller of either kind (same table layout).
  static fuzzy_paper_controller back;
  back.reset();
  REQUIRE(load_image(back, g_img, n.value()) == status::ok);
  CHECK(back.table_crc() == g_fuzzy.table_crc());
  CHECK(back.rho_raw() == g_fuzzy.rho_raw());

  // Every single-bit flip of a v2 image is refused and leaves the controller untouched.
  int accepted = 0;
  for (std::size_t i = 0; i < n.value(); i += 3) {
    std::memcpy(g_bad, g_img, n.value());
    g_bad[i] = static_cast<std::uint8_t>(g_bad[i] ^ (1u << (i % 8)));
    accepted += load_image(back, g_bad, n.value()) == status::ok ? 1 : 0;
  }
  CHECK(accepted == 0);
  CHECK(back.table_crc() == g_fuzzy.table_crc());
  // A resealed interpolate byte other than 0/1 is corrupt; a v2 header size in a v1 image is a mismatch.
  std::memcpy(g_bad, g_img, n.value());
  g_bad[89] = 2;
  reseal(g_bad, n.value());
  CHECK(inspect_image<three_signal_encoder>(g_bad, n.value()).error() == status::corrupt);
  std::memcpy(g_bad, g_img, n.value());
  g_bad[4] = 1;
  reseal(g_bad, n.value());
  CHECK(inspect_image<three_signal_encoder>(g_bad, n.value()).error() == status::mismatch);

  // An old (version 1) image still loads, into a variant controller too, and reads as the defaults.
  const auto old = inspect_image<three_signal_encoder>(v1, v1_size);
  REQUIRE(old.ok());
  CHECK(old.value().version == 1);
  CHECK(old.value().config.phi_power == 1);
  CHECK_FALSE(old.value().config.interpolate);
  CHECK(old.value().config.diffq.eta == agent_config{}.diffq.eta);
  REQUIRE(load_image(back, v1, v1_size) == status::ok);
  CHECK(back.table_crc() == g_crisp.table_crc());
}

TEST_CASE("the interpolating paper controller fits the 1.5 KB budget plus its two 8-neighbour buffers",
          "[core][variants]") {
  STATIC_REQUIRE(fuzzy_paper_controller::capacity == 8);
  STATIC_REQUIRE(sizeof(fuzzy_paper_controller) <= controller_ram_budget<three_signal_encoder> + std::size_t{2} * 8 * 8 + 8);
}
