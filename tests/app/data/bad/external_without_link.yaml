# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:6: controller.link: missing (required by type external, which talks to its flight controller over it; link: {} takes every default)
vehicle: iris
duration_s: 1
controller: {type: external}
