# PX4 SITL in the loop, disarmed: the iris stands on the ground for 20 s of sim time while
# PX4 starts its modules, aligns EKF2 on quadsim's IMU, magnetometer, barometer and GPS, and
# sends its (all-zero, disarmed) actuator outputs in lockstep, one per HIL_SENSOR at 250 Hz.
# No timeline: nothing is commanded; quadsim's ground-station link only listens.
# Not under scenarios/: it needs PX4 (tests/autopilot/px4_sitl.sh starts it through
# QUADSIM_PX4_DIR).
name: px4_ground
vehicle: iris
duration_s: 20
seed: 13
physics: {rate_hz: 1000}
controller: {type: px4, instance: 0, startup_timeout_s: 60, timeout_s: 2}
expect:
  - {metric: crashed, equals: false}
  - {metric: final_altitude_m, below: 0.2}
