#include "scenarios/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/euler.h"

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
  bool any = false;
  for (const MetricSample& s : r.samples) {
    if (s.t_s < step->t_s || !inWindow(s.t_s, w)) continue;
    any = true;
    if (std::abs(s.p_WB.z() - step->to_m) > band) last_outside = s.t_s;
  }
  if (!any) return kNaN;
  const double end = w ? w->second : r.samples.back().t_s;
  if (last_outside >= end - 1e-9) return std::numeric_limits<double>::infinity();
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
      "time_to_ground_s", "final_speed_mps"};
  return names;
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
