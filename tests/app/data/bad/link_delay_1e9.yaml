# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:8: timeline[0].fault.delay_s: must be at most 10 s (a delay keeps every physics tick of its span in a buffer), got 1e9
vehicle: iris
duration_s: 1
controller: {type: external, link: {}}
timeline:
  - {at_s: 0.5, fault: {link: true, kind: delay, delay_s: 1e9}}
