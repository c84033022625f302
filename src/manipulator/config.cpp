#include "manipulator/config.h"
#include "core/text_file.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "core/errors.h"

namespace maglev::manipulator {

namespace {

constexpr std::array<std::string_view, kAxes> kAxisNames = {"x", "y", "z", "psi", "phi", "theta"};

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

/// Reads the keys of one TOML table, remembering which it consumed, so that finish() can refuse
/// every key nobody asked for. Messages: "<source>: <prefix><key>: <what>".
class TableReader {
 public:
  TableReader(const toml::table& table, std::string_view source, std::string prefix)
      : table_(table), source_(source), prefix_(std::move(prefix)) {}

  [[noreturn]] void fail(std::string_view key, std::string_view what) const {
    throw InvalidInput(std::string(source_) + ": " + prefix_ + std::string(key) + ": " +
                       std::string(what));
  }

  /// A finite number (integers accepted) in [lo, hi] (open ends when `open_lo`/`open_hi`).
  void number(std::string_view key, double& out, double lo, double hi, bool open_lo = false,
              bool open_hi = false) {
    const toml::node* n = take(key);
    if (!n) return;
    out = as_number(*n, key);
    check_range(key, out, lo, hi, open_lo, open_hi);
  }

  void integer(std::string_view key, int& out, int lo, int hi) {
    const toml::node* n = take(key);
    if (!n) return;
    if (!n->is_integer()) fail(key, "must be an integer");
    const auto v = n->as_integer()->get();
    if (v < lo || v > hi)
      fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = static_cast<int>(v);
  }

  void boolean(std::string_view key, bool& out) {
    const toml::node* n = take(key);
    if (!n) return;
    if (!n->is_boolean()) fail(key, "must be true or false");
    out = n->as_boolean()->get();
  }

  /// A string naming one of `names` (index into it).
  template <std::size_t N>
  int choice(std::string_view key, const std::array<std::string_view, N>& names, int current) {
    const toml::node* n = take(key);
    if (!n) return current;
    if (!n->is_string()) fail(key, "must be a string");
    const std::string& s = n->as_string()->get();
    for (std::size_t i = 0; i < N; ++i)
      if (s == names[i]) return static_cast<int>(i);
    std::string list;
    for (std::size_t i = 0; i < N; ++i) list += (i ? ", \"" : "\"") + std::string(names[i]) + "\"";
    fail(key, "must be one of " + list + " (got \"" + s + "\")");
  }

  /// Six numbers, one per axis, each in the range.
  void axis_numbers(std::string_view key, AxisArray& out, double lo, double hi, bool open_lo,
                    bool open_hi) {
    const toml::node* n = take(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || a->size() != kAxes)
      fail(key, "must be an array of 6 numbers [x, y, z, psi, phi, theta]");
    for (int i = 0; i < kAxes; ++i) {
      const std::string k = std::string(key) + "[" + std::to_string(i) + "]";
      out[static_cast<std::size_t>(i)] = as_number(*a->get(static_cast<std::size_t>(i)), k);
      check_range(k, out[static_cast<std::size_t>(i)], lo, hi, open_lo, open_hi);
    }
  }

  /// A sub-table, or nullptr when absent; fails when the key holds something else.
  const toml::table* subtable(std::string_view key) {
    const toml::node* n = take(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(key, "must be a table");
    return n->as_table();
  }

  /// Accepts a key without reading it (sections owned by another layer).
  void ignore(std::string_view key) { take(key); }

  void finish() const {
    for (auto&& [k, v] : table_)
      if (!consumed_.count(std::string(k.str()))) fail(k.str(), "unknown key");
  }

  std::string child_prefix(std::string_view key) const { return prefix_ + std::string(key) + "."; }
  std::string_view source() const { return source_; }

 private:
  const toml::node* take(std::string_view key) {
    consumed_.insert(std::string(key));
    return table_.get(key);
  }

  double as_number(const toml::node& n, std::string_view key) const {
    double v = 0.0;
    if (n.is_floating_point())
      v = n.as_floating_point()->get();
    else if (n.is_integer())
      v = static_cast<double>(n.as_integer()->get());
    else
      fail(key, "must be a number");
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  }

  void check_range(std::string_view key, double v, double lo, double hi, bool open_lo,
                   bool open_hi) const {
    const bool ok_lo = open_lo ? v > lo : v >= lo;
    const bool ok_hi = open_hi ? v < hi : v <= hi;
    if (ok_lo && ok_hi) return;
    const std::string lo_s = std::isinf(lo) ? "-inf" : format_number(lo);
    const std::string hi_s = std::isinf(hi) ? "inf" : format_number(hi);
    fail(key, "must be in " + std::string(open_lo ? "(" : "[") + lo_s + ", " + hi_s +
                  (open_hi ? ")" : "]") + " (got " + format_number(v) + ")");
  }

  const toml::table& table_;
  std::string_view source_;
  std::string prefix_;
  std::set<std::string> consumed_;
};

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr auto kKindNames = controller_kind_names();
constexpr std::array<std::string_view, 3> kDiscNames = {"tustin", "tustin_no_prewarp", "zoh"};
constexpr std::array<std::string_view, 3> kAntiWindupNames = {"none", "back_calculation",
                                                              "conditional"};
constexpr std::array<std::string_view, 2> kDerivativeNames = {"backward_difference", "tustin"};
constexpr std::array<std::string_view, 3> kEstimatorNames = {"kalman", "filtered_difference",
                                                             "alpha_beta"};

// Ranges, shared by from_toml and validate().
constexpr double kMinRate = 1000.0, kMaxRate = 20000.0;

void read_axis_model(TableReader& r, AxisModel& m) {
  r.number("c_m", m.c_m, -1e4, 1e4);
  r.number("k_m", m.k_m, -1e7, 1e7);
  r.number("k_f", m.k_f, 0.0, 1e6, true);
  r.number("k_a", m.k_a, 0.0, 1e3, true);
  r.number("k_s", m.k_s, 0.0, 1e7, true);
}

void read_pid_axis(TableReader& r, PidAxisConfig& p) {
  r.number("kp", p.kp, 0.0, 1e6);
  r.number("ki", p.ki, 0.0, 1e8);
  r.number("kd", p.kd, 0.0, 1e3);
  r.number("derivative_filter_hz", p.derivative_filter_hz, 0.0, kMaxRate / 2, true, true);
  r.number("setpoint_weight_p", p.setpoint_weight_p, 0.0, 1.0);
  r.number("setpoint_weight_d", p.setpoint_weight_d, 0.0, 1.0);
}

/// Checks that need several fields (or the sample rate): the same message form as from_toml.
void cross_check(const ControllerConfig& c, std::string_view source) {
  const double nyquist = c.sample_rate_hz / 2.0;
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InvalidInput(std::string(source) + ": controller." + key + ": " + what);
  };
  for (int i = 0; i < kAxes; ++i) {
    const auto& p = c.pid.axes[static_cast<std::size_t>(i)];
    if (!(p.derivative_filter_hz < nyquist))
      fail("pid." + std::string(axis_name(i)) + ".derivative_filter_hz",
           "must be below the Nyquist frequency sample_rate_hz/2 = " + format_number(nyquist));
    const double wn = c.reference_model.omega_n[static_cast<std::size_t>(i)];
    if (!(wn < M_PI * c.sample_rate_hz / 10.0))
      fail("reference_model.omega_n[" + std::to_string(i) + "]",
           "must be below a tenth of the Nyquist frequency (pi*sample_rate_hz/10 rad/s)");
  }
  if (!(c.estimator.cutoff_hz < nyquist / 2.0))
    fail("estimator.cutoff_hz",
         "must be below a quarter of the sample rate (" + format_number(nyquist / 2.0) + ")");
  if (!(c.estimator.alpha_beta_bandwidth_hz < nyquist / 2.0))
    fail("estimator.alpha_beta_bandwidth_hz",
         "must be below a quarter of the sample rate (" + format_number(nyquist / 2.0) + ")");
}

}  // namespace

std::string_view axis_name(int axis) {
  return (axis >= 0 && axis < kAxes) ? kAxisNames[static_cast<std::size_t>(axis)] : "?";
}
bool is_planar(int axis) { return axis == rt::kX || axis == rt::kY || axis == rt::kTheta; }
bool is_translation(int axis) { return axis == rt::kX || axis == rt::kY || axis == rt::kZ; }

std::string_view to_string(Discretisation d) { return kDiscNames[static_cast<std::size_t>(d)]; }
std::string_view to_string(AntiWindup a) { return kAntiWindupNames[static_cast<std::size_t>(a)]; }
std::string_view to_string(DerivativeMethod m) {
  return kDerivativeNames[static_cast<std::size_t>(m)];
}
std::string_view to_string(VelocityEstimatorKind k) {
  return kEstimatorNames[static_cast<std::size_t>(k)];
}

std::array<AxisModel, kAxes> ManipulatorModel::default_axes() {
  // eq. 1 as printed (PAPER.md); φ's C_M entry is the documented choice 2.5 (config.h).
  constexpr double ka = 0.08;       // A/V, every amplifier
  constexpr double ks_lin = 1e4;    // V/m: ±1 mm → ±10 V
  constexpr double ks_ang = 525.0;  // V/rad: 52.5 mm effective lever arm
  return {{
      {-6.4, -523.0, 2.2, ka, ks_lin},   // x
      {-5.1, -534.5, 2.1, ka, ks_lin},   // y
      {2.6, 1183.8, 5.1, ka, ks_lin},    // z
      {2.5, 539.3, 84.2, ka, ks_ang},    // ψ
      {2.5, 548.5, 79.3, ka, ks_ang},    // φ (C_M entry missing in print)
      {-3.3, -366.8, 22.2, ka, ks_ang},  // θ
  }};
}

std::array<PidAxisConfig, kAxes> PidConfig::default_axes() {
  std::array<PidAxisConfig, kAxes> a{};
  // Table 1 (PAPER.md).
  a[rt::kX].kp = 5.0, a[rt::kX].ki = 100.0, a[rt::kX].kd = 0.04;
  a[rt::kY].kp = 5.0, a[rt::kY].ki = 100.0, a[rt::kY].kd = 0.04;
  a[rt::kTheta].kp = 6.8, a[rt::kTheta].ki = 100.0, a[rt::kTheta].kd = 0.055;
  // Designed (pid_design.h, design_levitation_pid): closed loop (s + 30)(s² + 2·0.7·90 s + 90²)
  // at the default model, rounded to three significant digits as Table 1 is.
  a[rt::kZ].kp = 2.62, a[rt::kZ].ki = 59.6, a[rt::kZ].kd = 0.0376;
  a[rt::kPsi].kp = 3.21, a[rt::kPsi].ki = 68.7, a[rt::kPsi].kd = 0.0434;
  a[rt::kPhi].kp = 3.40, a[rt::kPhi].ki = 73.0, a[rt::kPhi].kd = 0.0461;
  return a;
}

void from_toml(const toml::table& section, std::string_view source, ManipulatorModel& out) {
  TableReader r(section, source, "model.");
  for (int i = 0; i < kAxes; ++i) {
    if (const toml::table* t = r.subtable(axis_name(i))) {
      TableReader ar(*t, source, r.child_prefix(axis_name(i)));
      read_axis_model(ar, out.axes[static_cast<std::size_t>(i)]);
      ar.finish();
    }
  }
  r.finish();
}

void from_toml(const toml::table& section, std::string_view source, ControllerConfig& out) {
  TableReader r(section, source, "controller.");
  out.kind = static_cast<ControllerKind>(r.choice("kind", kKindNames, static_cast<int>(out.kind)));
  r.number("sample_rate_hz", out.sample_rate_hz, kMinRate, kMaxRate);
  out.discretisation = static_cast<Discretisation>(
      r.choice("discretisation", kDiscNames, static_cast<int>(out.discretisation)));
  r.integer("internal_delay_samples", out.internal_delay_samples, 0, 1);
  r.number("output_limit_v", out.output_limit_v, 0.0, 100.0, true);

  if (const toml::table* t = r.subtable("reference_model")) {
    TableReader s(*t, source, r.child_prefix("reference_model"));
    s.axis_numbers("omega_n", out.reference_model.omega_n, 0.0, 1e4, true, false);
    s.axis_numbers("zeta", out.reference_model.zeta, 0.0, 10.0, true, false);
    s.finish();
  }
  if (const toml::table* t = r.subtable("weights")) {
    TableReader s(*t, source, r.child_prefix("weights"));
    auto& w = out.weights;
    s.number("w_d", w.w_d, 0.0, 1e6, true);
    s.number("w_n", w.w_n, 0.0, 1e6, true);
    s.number("w1_gain", w.w1_gain, 0.0, 1e6, true);
    s.number("w1_zero", w.w1_zero, 0.0, 1e7, true);
    s.number("w1_pole", w.w1_pole, 0.0, 1e7, true);
    s.number("w2_gain", w.w2_gain, 0.0, 1e6, true);
    s.number("w2_zero", w.w2_zero, 0.0, 1e7, true);
    s.number("w2_pole", w.w2_pole, 0.0, 1e7, true);
    s.finish();
  }
  if (const toml::table* t = r.subtable("synthesis")) {
    TableReader s(*t, source, r.child_prefix("synthesis"));
    s.number("gamma_tolerance", out.synthesis.gamma_tolerance, 0.0, 0.1, true);
    s.number("gamma_max", out.synthesis.gamma_max, 0.0, 1e12, true);
    s.finish();
  }
  if (const toml::table* t = r.subtable("pid")) {
    TableReader s(*t, source, r.child_prefix("pid"));
    out.pid.anti_windup = static_cast<AntiWindup>(
        s.choice("anti_windup", kAntiWindupNames, static_cast<int>(out.pid.anti_windup)));
    out.pid.derivative_method = static_cast<DerivativeMethod>(s.choice(
        "derivative_method", kDerivativeNames, static_cast<int>(out.pid.derivative_method)));
    s.number("tracking_time_s", out.pid.tracking_time_s, 0.0, 10.0);
    s.boolean("feedforward", out.pid.feedforward);
    for (int i = 0; i < kAxes; ++i) {
      if (const toml::table* a = s.subtable(axis_name(i))) {
        TableReader ar(*a, source, s.child_prefix(axis_name(i)));
        read_pid_axis(ar, out.pid.axes[static_cast<std::size_t>(i)]);
        ar.finish();
      }
    }
    s.finish();
  }
  if (const toml::table* t = r.subtable("estimator")) {
    TableReader s(*t, source, r.child_prefix("estimator"));
    out.estimator.kind = static_cast<VelocityEstimatorKind>(
        s.choice("kind", kEstimatorNames, static_cast<int>(out.estimator.kind)));
    s.axis_numbers("measurement_sigma", out.estimator.measurement_sigma, 0.0, 1.0, true, false);
    s.axis_numbers("accel_noise_sigma", out.estimator.accel_noise_sigma, 0.0, 1e6, true, false);
    s.number("cutoff_hz", out.estimator.cutoff_hz, 0.0, kMaxRate / 4, true);
    s.number("alpha_beta_bandwidth_hz", out.estimator.alpha_beta_bandwidth_hz, 0.0, kMaxRate / 4,
             true);
    s.finish();
  }
  if (const toml::table* t = r.subtable("safety")) {
    TableReader s(*t, source, r.child_prefix("safety"));
    s.axis_numbers("range", out.safety.range, 0.0, 1.0, true, false);
    s.finish();
  }
  r.finish();
  cross_check(out, source);
}

namespace {

toml::array axis_array(const AxisArray& a) {
  toml::array arr;
  for (double v : a) arr.push_back(v);
  return arr;
}

}  // namespace

toml::table to_toml(const ManipulatorModel& model) {
  toml::table t;
  for (int i = 0; i < kAxes; ++i) {
    const auto& m = model.axes[static_cast<std::size_t>(i)];
    t.insert(axis_name(i),
             toml::table{
                 {"c_m", m.c_m}, {"k_m", m.k_m}, {"k_f", m.k_f}, {"k_a", m.k_a}, {"k_s", m.k_s}});
  }
  return t;
}

toml::table to_toml(const ControllerConfig& c) {
  toml::table t;
  t.insert("kind", std::string(to_string(c.kind)));
  t.insert("sample_rate_hz", c.sample_rate_hz);
  t.insert("discretisation", std::string(to_string(c.discretisation)));
  t.insert("internal_delay_samples", static_cast<int64_t>(c.internal_delay_samples));
  t.insert("output_limit_v", c.output_limit_v);
  t.insert("reference_model", toml::table{{"omega_n", axis_array(c.reference_model.omega_n)},
                                          {"zeta", axis_array(c.reference_model.zeta)}});
  const auto& w = c.weights;
  t.insert("weights", toml::table{{"w_d", w.w_d},
                                  {"w_n", w.w_n},
                                  {"w1_gain", w.w1_gain},
                                  {"w1_zero", w.w1_zero},
                                  {"w1_pole", w.w1_pole},
                                  {"w2_gain", w.w2_gain},
                                  {"w2_zero", w.w2_zero},
                                  {"w2_pole", w.w2_pole}});
  t.insert("synthesis", toml::table{{"gamma_tolerance", c.synthesis.gamma_tolerance},
                                    {"gamma_max", c.synthesis.gamma_max}});
  toml::table pid{{"anti_windup", std::string(to_string(c.pid.anti_windup))},
                  {"derivative_method", std::string(to_string(c.pid.derivative_method))},
                  {"tracking_time_s", c.pid.tracking_time_s},
                  {"feedforward", c.pid.feedforward}};
  for (int i = 0; i < kAxes; ++i) {
    const auto& p = c.pid.axes[static_cast<std::size_t>(i)];
    pid.insert(axis_name(i), toml::table{{"kp", p.kp},
                                         {"ki", p.ki},
                                         {"kd", p.kd},
                                         {"derivative_filter_hz", p.derivative_filter_hz},
                                         {"setpoint_weight_p", p.setpoint_weight_p},
                                         {"setpoint_weight_d", p.setpoint_weight_d}});
  }
  t.insert("pid", std::move(pid));
  t.insert("estimator",
           toml::table{{"kind", std::string(to_string(c.estimator.kind))},
                       {"measurement_sigma", axis_array(c.estimator.measurement_sigma)},
                       {"accel_noise_sigma", axis_array(c.estimator.accel_noise_sigma)},
                       {"cutoff_hz", c.estimator.cutoff_hz},
                       {"alpha_beta_bandwidth_hz", c.estimator.alpha_beta_bandwidth_hz}});
  t.insert("safety", toml::table{{"range", axis_array(c.safety.range)}});
  return t;
}

void validate(const ManipulatorModel& model, std::string_view where) {
  // Round trip through TOML: one set of checks, one message form.
  ManipulatorModel scratch;
  from_toml(to_toml(model), where, scratch);
}

void validate(const ControllerConfig& config, std::string_view where) {
  ControllerConfig scratch;
  from_toml(to_toml(config), where, scratch);
}

DesignConfig design_config_from_toml(const toml::table& root, std::string_view source) {
  DesignConfig c;
  TableReader r(root, source, "");
  if (const toml::table* t = r.subtable("model")) from_toml(*t, source, c.model);
  if (const toml::table* t = r.subtable("controller")) from_toml(*t, source, c.controller);
  r.ignore("sim");         // owned by the sim layer
  r.ignore("experiment");  // owned by the experiments layer
  r.finish();
  return c;
}

DesignConfig read_design_config(const std::string& path) {
  constexpr std::size_t kMaxConfigBytes = 16u << 20;  // a configuration is a few kB
  const std::string text = read_text_file(path, kMaxConfigBytes);
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InvalidInput(path + ": invalid TOML at line " + std::to_string(e.source().begin.line) +
                       ": " + std::string(e.description()));
  }
  return design_config_from_toml(root, path);
}

toml::table to_toml(const DesignConfig& config) {
  return toml::table{{"model", to_toml(config.model)}, {"controller", to_toml(config.controller)}};
}

std::string toml_text(const toml::table& table) {
  std::ostringstream s;
  s << toml::toml_formatter(table);
  s << "\n";
  return s.str();
}

}  // namespace maglev::manipulator
