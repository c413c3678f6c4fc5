#!/usr/bin/env bash
# The real arducopter in the loop (label autopilot): QUADSIM_ARDUPILOT_DIR names the folder
# of the SITL build (arducopter, copter.parm, copter-X.parm); quadsim starts it, connects to
# its MAVLink port so that it boots, and answers its servo frames for 20 s of sim time on
# the ground. Without the variable: exit 77 (ctest: skipped).
#   ardupilot_sitl.sh QUADSIM SCENARIO OUT_DIR
set -euo pipefail
quadsim=$1 scenario=$2 out=$3
if [ -z "${QUADSIM_ARDUPILOT_DIR:-}" ]; then
  echo "SKIPPED: set QUADSIM_ARDUPILOT_DIR to the folder of an arducopter SITL build to run this test" >&2
  exit 77
fi
# Instance 7: UDP 9072 and TCP 5830, apart from the unit tests' fake SITL (61..68).
"$quadsim" run "$scenario" --quiet --set controller.instance=7 --out "$out"
# Lockstep: a second run with a fresh SITL writes the same log, byte for byte.
"$quadsim" run "$scenario" --quiet --set controller.instance=7 --out "$out-again"
cmp "$out/log.csv" "$out-again/log.csv" || { echo "FAIL: two runs wrote different logs" >&2; exit 1; }
python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
link = s["link"]
print("ardupilot: %d lockstep exchanges, %d servo packets (%d before SITL's outputs were up), "
      "%d timeouts, %d resends, pwm %d..%d us, frame rate %d Hz, %.1f s sim in %.1f s wall (%.2fx real time)"
      % (link["exchanges"], link["servo_packets"], link["frames_unset"], link["timeouts"], link["resends"],
         link["pwm_min_us"], link["pwm_max_us"], link["frame_rate_hz"], s["sim_time_s"], s["wall_time_s"],
         s["real_time_factor"]))
problems = []
def need(ok, what):
    if not ok: problems.append(what)
need(link["sitl_read_json"], "SITL never printed 'JSON received:' (it did not read the state lines)")
need(link["exchanges"] >= 20000, "fewer than 20000 lockstep exchanges")
need(link["servo_packets"] == link["exchanges"], "an exchange without its servo frame")
need(link["timeouts"] == 0 and link["failsafe_applied"] == 0, "timeouts after start-up")
need(link["frame_rate_hz"] == 1200, "SITL's frame rate is not 1200 Hz")
need(link["pwm_max_us"] == 1000 and link["frames_above_idle"] == 0, "a motor above 1000 us while disarmed")
need(link["dropped_total"] == 0, "datagrams refused")
need(not s["crashed"] and s["final_state"]["position_m"][2] < 0.2, "the vehicle left the ground or crashed")
for p in problems: print("FAIL: " + p, file=sys.stderr)
sys.exit(1 if problems else 0)
PY
