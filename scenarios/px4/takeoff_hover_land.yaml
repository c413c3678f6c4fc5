# The real PX4 SITL flies the iris in quadsim: quadsim is the simulator PX4's
# simulator_mavlink connects to (TCP 4560 + instance: HIL_SENSOR at 250 Hz from quadsim's
# own sensor models, HIL_GPS at 10 Hz, HIL_ACTUATOR_CONTROLS back in lockstep) and its
# ground station on the offboard/API port (UDP 14540 + instance). The timeline is what a
# pilot at a ground station would do: arm (sent again every second until PX4's preflight
# checks pass), take off to 2.5 m as soon as PX4 says it is armed, hold 15 s from the moment
# it passed 1.9 m, then land; PX4 lands and disarms itself. Needs PX4: QUADSIM_PX4_DIR (or
# controller.firmware); ctest runs it with label autopilot.
name: px4_takeoff_hover_land
description: "PX4 SITL: arm when ready, take off to 2.5 m, hold 15 s, land"
vehicle: iris
duration_s: 60
seed: 13
physics: {rate_hz: 1000}
# GPS velocity noise as PX4's Gazebo GPS model makes it (about 6 cm/s per 10 Hz fix):
# quadsim's default density (0.2 m/s/sqrt(Hz), 0.63 m/s per fix) is more than EKF2's
# velocity noise assumes, and PX4 then wanders by a metre.
sensors: {gps: {velocity_xy: {density_per_rthz: 0.02}, velocity_z: {density_per_rthz: 0.04}}}
controller: {type: px4, startup_timeout_s: 60, timeout_s: 2}
timeline:
  - {at_s: 0, arm: true}
  - {when: {after_event: autopilot_armed}, takeoff: {altitude_m: 2.5}}
  - {when: {altitude_above_m: 1.9, delay_s: 8}, snapshot: {camera: chase, file: hover.png}}
  - {when: {altitude_above_m: 1.9, delay_s: 15}, land: {}}
expect:
  - {metric: crashed, equals: false}
  - {metric: commands_refused, equals: 0}
  - {metric: max_altitude_m, within: [2.0, 3.0]}
  - {metric: final_altitude_m, below: 0.2}
  - {metric: link_timeouts, equals: 0}
