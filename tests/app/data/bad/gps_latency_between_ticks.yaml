# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: sensors.gps.latency_s: latency 0.1205 s is not a whole number of physics ticks (1000 Hz)
vehicle: iris
duration_s: 1
sensors: {gps: {latency_s: 0.1205}}
