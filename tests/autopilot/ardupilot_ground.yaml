# ArduPilot SITL in the loop, disarmed: the iris stands on the ground for 20 s of sim time
# while SITL boots, aligns its EKF and sends its (idle, 1000 µs) servo frames. No timeline:
# quadsim is SITL's ground station (heartbeats, the landed-state stream) but commands nothing. SITL runs at
# --speedup 10 (about 2 s of wall time); lockstep makes the log the same at any speedup. One exchange
# per frame at SITL's default 1200 Hz, so the physics runs at 1200 Hz too. Not under
# scenarios/: it needs arducopter (tests/autopilot/ardupilot_sitl.sh starts it through
# controller.firmware or QUADSIM_ARDUPILOT_DIR).
name: ardupilot_ground
vehicle: iris
duration_s: 20
seed: 13
physics: {rate_hz: 1200}
sensors: {imu: {rate_hz: 1200}}   # a sample per frame
controller: {type: ardupilot, instance: 0, startup_timeout_s: 30, timeout_s: 1, speedup: 10}
expect:
  - {metric: crashed, equals: false}
  - {metric: final_altitude_m, below: 0.2}
