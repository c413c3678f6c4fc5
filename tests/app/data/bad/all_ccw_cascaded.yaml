# Bad input: quadsim check and quadsim run must both refuse it with this line
# (tests/app/bad_input_corpus_test.cc; FILE is this file, DIR its folder).
# expect: FILE:4: vehicle: the cascaded controller cannot fly all_ccw: rotor geometry cannot control thrust, roll, pitch and yaw independently (allocation rank 3 < 4); controller type open_loop flies any airframe
vehicle: all_ccw.vehicle.yaml
duration_s: 1
