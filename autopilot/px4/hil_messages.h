// quadsim's sensor samples as the MAVLink messages PX4's simulator_mavlink reads
// (reference: /work/shared/reference/autopilots.md, "PX4 SITL": HIL_SENSOR and HIL_GPS rows;
// PX4 src/modules/simulation/simulator_mavlink/SimulatorMavlink.cpp). quadsim's body is FLU
// and its world ENU; PX4's are FRD and NED.
#pragma once

#include <cstdint>

#include "autopilot/mavlink/mavlink.h"
#include "engine/sensors/sensors.h"

namespace quadsim {

// HIL_SENSOR fields_updated groups. PX4 uses a group only when all its bits are set; its
// barometer group is abs pressure (bit 9), pressure altitude (11) and temperature (12).
inline constexpr uint32_t kHilAccelBits = 0x007;
inline constexpr uint32_t kHilGyroBits = 0x038;
inline constexpr uint32_t kHilMagBits = 0x1C0;
inline constexpr uint32_t kHilBaroBits = 0x1A00;

/// HIL_SENSOR (sensor id 0, the one that moves PX4's lockstep clock) with the IMU sample,
/// and the magnetometer and barometer samples when `with_mag` / `with_baro` (their groups'
/// bits set only then). Accel is the specific force (level at rest: z = -9.81 in FRD).
mavlink::HilSensor hilSensor(uint64_t time_usec, const SensorSamples& s, bool with_mag, bool with_baro);

/// HIL_GPS of a GPS sample: degE7, mm MSL, accuracy in cm (PX4 reads eph/epv so), cm/s
/// NED, course over ground (65535 below 0.1 m/s), 3D fix with 10 satellites or no fix.
/// `time_usec` is the receiver's UNIX time.
mavlink::HilGps hilGps(uint64_t time_usec, const GpsSample& gps);

}  // namespace quadsim
