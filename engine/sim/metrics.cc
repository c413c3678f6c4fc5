#include "engine/sim/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/core/euler.h"

namespace quadsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool inWindow(double t, const Window& w) { return !w || (t >= w->first - 1e-9 && t <= w->second + 1e-9); }

double wrapPi(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

// Folds f over the samples in the window (optionally only while flying).
template <typename F>
void forSamples(const FlightRecord& r, const Window& w, bool flying_only, F f) {
  for (const MetricSample& s : r.samples) {
    if (inWindow(s.t_s, w) && (!flying_only || s.flying)) f(s);
  }
}

double rms(const FlightRecord& r, const Window& w, double (*err)(const MetricSample&)) {
  double sum = 0;
  size_t n = 0;
  forSamples(r, w, true, [&](const MetricSample& s) {
    const double e = err(s);
    sum += e * e;
    ++n;
  });
  return n ? std::sqrt(sum / static_cast<double>(n)) : kNaN;
}

double maxOf(const FlightRecord& r, const Window& w, bool flying_only,
             double (*value)(const MetricSample&)) {
  double m = kNaN;
  forSamples(r, w, flying_only, [&](const MetricSample& s) {
    const double v = value(s);
    m = std::isnan(m) ? v : std::max(m, v);
  });
  return m;
}

// Attitude tracking errors: roll and pitch against the attitude the controller asked its
// inner loops for (what a rig's e_phi, e_theta are), yaw against the yaw set point.
double rollError(const MetricSample& s) { return radToDeg(wrapPi(s.rpy_rad[0] - s.target_roll_rad)); }
double pitchError(const MetricSample& s) { return radToDeg(wrapPi(s.rpy_rad[1] - s.target_pitch_rad)); }
double yawError(const MetricSample& s) { return radToDeg(wrapPi(s.rpy_rad[2] - s.sp_yaw_rad)); }
double positionError(const MetricSample& s) { return (s.p_WB - s.sp_p_W).norm(); }
double altitudeError(const MetricSample& s) { return std::abs(s.p_WB.z() - s.sp_p_W.z()); }
double tiltDeg(const MetricSample& s) { return radToDeg(s.tilt_rad); }
double altitude(const MetricSample& s) { return s.p_WB.z(); }
double speed(const MetricSample& s) { return s.v_WB_W.norm(); }

// The altitude step the window is about: the last one inside it, else the last before it.
const AltitudeStep* stepFor(const FlightRecord& r, const Window& w) {
  const AltitudeStep* found = nullptr;
  for (const AltitudeStep& s : r.steps) {
    if (w && s.t_s > w->second + 1e-9) break;
    if (std::abs(s.to_m - s.from_m) > 1e-6) found = &s;
  }
  return found;
}

double overshootPct(const FlightRecord& r, const Window& w) {
  const AltitudeStep* step = stepFor(r, w);
  if (step == nullptr) return kNaN;
  const double span = step->to_m - step->from_m;
  double worst = 0;
  for (const MetricSample& s : r.samples) {
    if (s.t_s < step->t_s || !inWindow(s.t_s, w)) continue;
    worst = std::max(worst, (s.p_WB.z() - step->to_m) / span);
  }
  return 100 * worst;
}

// Time from the step until the altitude stays within 5 % of the step (at least 5 cm).
double settleTime(const FlightRecord& r, const Window& w) {
  const AltitudeStep* step = stepFor(r, w);
  if (step == nullptr) return kNaN;
  const double band = std::max(0.05 * std::abs(step->to_m - step->from_m), 0.05);
  double last_outside = step->t_s;
  double last_t = step->t_s;
  bool any = false;
  for (const MetricSample& s : r.samples) {
    if (s.t_s < step->t_s || !inWindow(s.t_s, w)) continue;
    any = true;
    last_t = s.t_s;
    if (std::abs(s.p_WB.z() - step->to_m) > band) last_outside = s.t_s;
  }
  if (!any) return kNaN;
  // Settled only if some sample after the last excursion shows it inside the band.
  if (last_outside >= last_t - 1e-9) return std::numeric_limits<double>::infinity();
  return last_outside - step->t_s;
}

const MetricSample* lastSample(const FlightRecord& r, const Window& w, bool flying_only) {
  const MetricSample* last = nullptr;
  forSamples(r, w, flying_only, [&](const MetricSample& s) { last = &s; });
  return last;
}

}  // namespace

const std::vector<std::string>& knownMetrics() {
  static const std::vector<std::string> names = {
      "crashed",          "final_altitude_m",     "final_position_error_m",
      "max_tilt_deg",     "rms_roll_error_deg",   "rms_pitch_error_deg",
      "rms_yaw_error_deg", "rms_position_error_m", "max_position_error_m",
      "max_altitude_error_m", "max_altitude_m",   "max_speed_mps",
      "overshoot_pct",    "settle_time_s",        "landing_speed_mps",
      "time_to_ground_s", "final_speed_mps",
      "max_yaw_rate_dps", "rms_accel_vibration_mps2", "max_estimate_position_error_m",
      "max_estimate_altitude_error_m", "rms_estimate_attitude_error_deg", "gps_fixes_dropped",
      // Per rotor, with the channel in place of <i>: mean_cmd0, mean_omega3_radps, ...
      "mean_cmd<i>", "mean_omega<i>_radps", "std_omega<i>_radps"};
  return names;
}

namespace {
// "mean_cmd2" -> ("mean_cmd", 2); "std_omega1_radps" -> ("std_omega", 1); else channel -1.
std::pair<std::string, int> perRotorMetric(const std::string& name) {
  for (const char* prefix : {"mean_cmd", "mean_omega", "std_omega"}) {
    const std::string p = prefix;
    if (name.rfind(p, 0) != 0) continue;
    std::string rest = name.substr(p.size());
    const std::string suffix = p == "mean_cmd" ? "" : "_radps";
    if (rest.size() <= suffix.size() || rest.compare(rest.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    rest = rest.substr(0, rest.size() - suffix.size());
    if (rest.empty() || rest.size() > 2 || rest.find_first_not_of("0123456789") != std::string::npos) continue;
    return {p, std::stoi(rest)};
  }
  return {"", -1};
}
}  // namespace

bool isKnownMetric(const std::string& name, size_t rotor_count) {
  const auto& known = knownMetrics();
  if (name.find('<') == std::string::npos &&
      std::find(known.begin(), known.end(), name) != known.end())
    return true;
  const auto [prefix, channel] = perRotorMetric(name);
  return channel >= 0 && static_cast<size_t>(channel) < rotor_count;
}

bool isBooleanMetric(const std::string& name) { return name == "crashed"; }

double computeMetric(const std::string& name, const FlightRecord& r, const Window& w) {
  if (name == "crashed") return r.crash && inWindow(r.crash->t_s, w) ? 1.0 : 0.0;
  if (name == "final_altitude_m") {
    const MetricSample* s = lastSample(r, w, false);
    return s ? s->p_WB.z() : kNaN;
  }
  if (name == "final_position_error_m") {
    const MetricSample* s = lastSample(r, w, true);
    return s ? positionError(*s) : kNaN;
  }
  if (const auto [prefix, ch] = perRotorMetric(name); ch >= 0) {
    const auto c = static_cast<size_t>(ch);
    double sum = 0, sum2 = 0;
    size_t n = 0;
    const std::vector<double>& values = prefix == "mean_cmd" ? r.cmd : r.omega_radps;
    for (size_t i = 0; i < r.samples.size() && c < r.channels; ++i) {
      const MetricSample& s = r.samples[i];
      if (!inWindow(s.t_s, w) || (prefix == "mean_cmd" && !s.flying)) continue;
      const size_t k = i * r.channels + c;
      if (k >= values.size()) break;
      const double v = values[k];
      sum += v;
      sum2 += v * v;
      ++n;
    }
    if (n == 0) return kNaN;
    const double mean = sum / static_cast<double>(n);
    if (prefix != "std_omega") return mean;
    return std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean));
  }
  if (name == "max_yaw_rate_dps") {
    return maxOf(r, w, false, [](const MetricSample& s) { return radToDeg(std::abs(s.yaw_rate_radps)); });
  }
  if (name == "rms_accel_vibration_mps2") {
    // RMS of the accelerometer's deviation from its mean over the window: vibration.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    size_t n = 0;
    forSamples(r, w, false, [&](const MetricSample& s) { sum += s.accel_B_mps2; ++n; });
    if (n == 0) return kNaN;
    const Eigen::Vector3d mean = sum / static_cast<double>(n);
    double ss = 0;
    forSamples(r, w, false, [&](const MetricSample& s) { ss += (s.accel_B_mps2 - mean).squaredNorm(); });
    return std::sqrt(ss / static_cast<double>(n));
  }
  if (name == "max_estimate_position_error_m" || name == "max_estimate_altitude_error_m" ||
      name == "rms_estimate_attitude_error_deg") {
    double worst = kNaN, ss = 0;
    size_t n = 0;
    forSamples(r, w, false, [&](const MetricSample& s) {
      if (!s.has_estimate) return;
      const double e = name == "max_estimate_position_error_m" ? (s.est_p_WB - s.p_WB).norm()
                       : name == "max_estimate_altitude_error_m" ? std::abs(s.est_p_WB.z() - s.p_WB.z())
                                                                 : radToDeg(s.est_attitude_error_rad);
      worst = std::isnan(worst) ? e : std::max(worst, e);
      ss += e * e;
      ++n;
    });
    if (name == "rms_estimate_attitude_error_deg") return n ? std::sqrt(ss / static_cast<double>(n)) : kNaN;
    return worst;
  }
  if (name == "gps_fixes_dropped") {
    // Fixes dropped between the window's first and last samples (the whole flight without
    // a window).
    const MetricSample* first = nullptr;
    const MetricSample* last = nullptr;
    forSamples(r, w, false, [&](const MetricSample& s) {
      if (!first) first = &s;
      last = &s;
    });
    if (!last) return kNaN;
    return static_cast<double>(last->gps_fixes_dropped - (w ? first->gps_fixes_dropped : 0));
  }
  if (name == "final_speed_mps") {
    const MetricSample* s = lastSample(r, w, false);
    return s ? s->v_WB_W.norm() : kNaN;
  }
  if (name == "max_tilt_deg") return maxOf(r, w, false, tiltDeg);
  if (name == "rms_roll_error_deg") return rms(r, w, rollError);
  if (name == "rms_pitch_error_deg") return rms(r, w, pitchError);
  if (name == "rms_yaw_error_deg") return rms(r, w, yawError);
  if (name == "rms_position_error_m") return rms(r, w, positionError);
  if (name == "max_position_error_m") return maxOf(r, w, true, positionError);
  if (name == "max_altitude_error_m") return maxOf(r, w, true, altitudeError);
  if (name == "max_altitude_m") return maxOf(r, w, false, altitude);
  if (name == "max_speed_mps") return maxOf(r, w, false, speed);
  if (name == "overshoot_pct") return overshootPct(r, w);
  if (name == "settle_time_s") return settleTime(r, w);
  if (name == "landing_speed_mps") {
    double v = kNaN;
    for (const Touchdown& t : r.touchdowns)
      if (inWindow(t.t_s, w)) v = t.speed_mps;
    return v;
  }
  if (name == "time_to_ground_s") {
    const double t0 = w ? w->first : 0.0;
    for (const Touchdown& t : r.touchdowns)
      if (t.t_s >= t0 && inWindow(t.t_s, w)) return t.t_s - t0;
    return kNaN;
  }
  return kNaN;
}

std::vector<ExpectationResult> checkExpectations(const std::vector<Expectation>& expectations,
                                                 const FlightRecord& record) {
  std::vector<ExpectationResult> out;
  for (const Expectation& e : expectations) {
    ExpectationResult r;
    r.expectation = &e;
    r.actual = computeMetric(e.metric, record, e.window_s);
    const double a = r.actual;
    double by = 0;
    switch (e.op) {
      case Expectation::Op::kBelow:
        r.passed = a < e.value;
        by = a - e.value;
        break;
      case Expectation::Op::kAbove:
        r.passed = a > e.value;
        by = e.value - a;
        break;
      case Expectation::Op::kEquals:
        r.passed = a == e.value;
        by = std::abs(a - e.value);
        break;
      case Expectation::Op::kWithin:
        r.passed = a >= e.lo && a <= e.hi;
        by = a < e.lo ? e.lo - a : a - e.hi;
        break;
    }
    std::ostringstream msg;
    msg << e.metric;
    if (e.window_s) msg << " over [" << e.window_s->first << ", " << e.window_s->second << "] s";
    if (std::isnan(a)) {
      r.passed = false;
      msg << " has no value (nothing in the window to measure), expected " << e.text;
    } else if (isBooleanMetric(e.metric)) {
      msg << " = " << (a != 0 ? "true" : "false") << (r.passed ? ", " : ", not ") << e.text;
    } else {
      msg << " = " << a << (r.passed ? ", " : ", not ") << e.text;
      if (!r.passed && std::isfinite(by)) msg << " (by " << by << ")";
    }
    r.message = msg.str();
    out.push_back(r);
  }
  return out;
}

}  // namespace quadsim
