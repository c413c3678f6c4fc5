# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: controller.type: unknown controller "pid" (available: cascaded, pd, open_loop, external, ardupilot, px4)
vehicle: iris
duration_s: 1
controller: {type: pid}
