# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: sensors.gps.latency_s: must be at most 10 s (the receiver keeps every physics tick of its latency), got 1e9
vehicle: iris
duration_s: 1
sensors: {gps: {latency_s: 1e9}}
