# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:7: controller.speedup: unknown key (allowed: type, estimator, instance, rate_hz, channels, timeout_s, startup_timeout_s, failsafe, firmware, autostart, sim_model, gcs, ack_timeout_s, ready_timeout_s, params)
vehicle: iris
duration_s: 1
physics: {rate_hz: 1000}
controller: {type: px4, speedup: 10}
timeline:
  - {at_s: 0, arm: true}
