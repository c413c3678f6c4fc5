#include "vehicles/sensor_overrides.h"

#include "engine/core/format.h"

namespace quadsim {
namespace {

void readAxis(const ConfigNode& n, AxisNoiseConfig* a) {
  n.expectMap({"density_per_rthz", "random_walk_per_s_rthz", "correlation_time_s", "turn_on_sigma"});
  if (n.has("density_per_rthz")) a->density_per_rthz = n.get("density_per_rthz").nonNegative();
  if (n.has("random_walk_per_s_rthz"))
    a->random_walk_per_s_rthz = n.get("random_walk_per_s_rthz").nonNegative();
  if (n.has("correlation_time_s")) a->correlation_time_s = n.get("correlation_time_s").nonNegative();
  if (n.has("turn_on_sigma")) a->turn_on_sigma = n.get("turn_on_sigma").nonNegative();
}

void readAxes(const ConfigNode& n, NoiseConfig3* c) {
  AxisNoiseConfig a = c->x;
  readAxis(n, &a);
  *c = NoiseConfig3::uniform(a);
}

// A sensor's `rate_hz`, its node kept in *origin when asked.
double rate(const ConfigNode& n, std::optional<ConfigNode>* origin) {
  const ConfigNode r = n.get("rate_hz");
  if (origin) *origin = r;
  return r.positive();
}

// The GPS latency: at most kMaxGpsLatency_s (the receiver buffers every tick of it).
double latency(const ConfigNode& n) {
  const double v = n.nonNegative();
  if (v > kMaxGpsLatency_s)
    n.fail("must be at most " + formatNumber(kMaxGpsLatency_s) +
           " s (the receiver keeps every physics tick of its latency), got " + n.yaml().Scalar());
  return v;
}

void zeroNoise(SensorsConfig* c) {
  const AxisNoiseConfig none{};
  c->imu.gyro = NoiseConfig3::uniform(none);
  c->imu.accel = NoiseConfig3::uniform(none);
  c->baro.noise_rms_Pa = 0;
  c->baro.drift_Pa_per_s = 0;
  c->baro.bias = none;
  c->mag.noise = NoiseConfig3::uniform(none);
  c->gps.pos_xy = c->gps.pos_z = c->gps.vel_xy = c->gps.vel_z = none;
}

}  // namespace

void readSensorOverrides(const ConfigNode& node, SensorsConfig* c, SensorOrigins* origins) {
  SensorOrigins unused;
  SensorOrigins& o = origins ? *origins : unused;
  node.expectMap({"noise", "imu", "baro", "mag", "gps"});
  if (node.has("noise") && !node.get("noise").asBool()) zeroNoise(c);
  if (node.has("imu")) {
    const ConfigNode n = node.get("imu");
    n.expectMap({"rate_hz", "gyro", "accel"});
    if (n.has("rate_hz")) c->imu.rate_hz = rate(n, &o.imu_rate);
    if (n.has("gyro")) readAxes(n.get("gyro"), &c->imu.gyro);
    if (n.has("accel")) readAxes(n.get("accel"), &c->imu.accel);
  }
  if (node.has("baro")) {
    const ConfigNode n = node.get("baro");
    n.expectMap({"rate_hz", "noise_rms_Pa", "drift_Pa_per_s"});
    if (n.has("rate_hz")) c->baro.rate_hz = rate(n, &o.baro_rate);
    if (n.has("noise_rms_Pa")) c->baro.noise_rms_Pa = n.get("noise_rms_Pa").nonNegative();
    if (n.has("drift_Pa_per_s")) c->baro.drift_Pa_per_s = n.get("drift_Pa_per_s").asDouble();
  }
  if (node.has("mag")) {
    const ConfigNode n = node.get("mag");
    n.expectMap({"rate_hz", "declination_deg", "inclination_deg", "strength_gauss", "noise"});
    if (n.has("rate_hz")) c->mag.rate_hz = rate(n, &o.mag_rate);
    if (n.has("declination_deg")) c->mag.field.declination_deg = n.get("declination_deg").inRange(-180, 180);
    if (n.has("inclination_deg")) c->mag.field.inclination_deg = n.get("inclination_deg").inRange(-90, 90);
    if (n.has("strength_gauss")) c->mag.field.strength_gauss = n.get("strength_gauss").positive();
    if (n.has("noise")) readAxes(n.get("noise"), &c->mag.noise);
  }
  if (node.has("gps")) {
    const ConfigNode n = node.get("gps");
    n.expectMap({"rate_hz", "latency_s", "position_xy", "position_z", "velocity_xy", "velocity_z"});
    if (n.has("rate_hz")) {
      o.gps_rate = n.get("rate_hz");
      c->gps.rate_hz = o.gps_rate->inRange(kGpsMinRate_hz, kGpsMaxRate_hz);
    }
    if (n.has("latency_s")) {
      o.gps_latency = n.get("latency_s");
      c->gps.latency_s = latency(*o.gps_latency);
    }
    if (n.has("position_xy")) readAxis(n.get("position_xy"), &c->gps.pos_xy);
    if (n.has("position_z")) readAxis(n.get("position_z"), &c->gps.pos_z);
    if (n.has("velocity_xy")) readAxis(n.get("velocity_xy"), &c->gps.vel_xy);
    if (n.has("velocity_z")) readAxis(n.get("velocity_z"), &c->gps.vel_z);
  }
}

}  // namespace quadsim
