#!/usr/bin/env bash
# The real PX4 SITL in the loop (label autopilot): QUADSIM_PX4_DIR names the folder of a PX4
# SITL build (bin/px4, etc/); quadsim starts it, PX4 connects to quadsim's simulator port and
# runs in lockstep for 20 s of sim time on the ground. Without the variable: exit 77 (ctest:
# skipped).
#   px4_sitl.sh QUADSIM SCENARIO OUT_DIR
set -euo pipefail
quadsim=$1 scenario=$2 out=$3
if [ -z "${QUADSIM_PX4_DIR:-}" ]; then
  echo "SKIPPED: set QUADSIM_PX4_DIR to the folder of a PX4 SITL build (bin/px4, etc/) to run this test" >&2
  exit 77
fi
# Instance 7: TCP 4567, apart from the unit tests' fake PX4 (41..47).
"$quadsim" run "$scenario" --quiet --set controller.instance=7 --out "$out"
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
s = json.load(open(os.path.join(out, "summary.json")))
link = s["link"]
console = open(os.path.join(out, "autopilot.log"), errors="replace").read()
print("px4: %d lockstep exchanges, %d HIL_SENSOR, %d HIL_GPS, %d actuator messages (first at %.3f s), "
      "%d timeouts, round trip p50 %.0f us p99 %.0f us, %.1f s sim in %.1f s wall (%.2fx real time)"
      % (link["exchanges"], link["hil_sensor_sent"], link["hil_gps_sent"], link["actuator_messages"],
         link["first_answer_t_s"], link["timeouts"], link["rtt_p50_us"], link["rtt_p99_us"], s["sim_time_s"],
         s["wall_time_s"], s["real_time_factor"]))
problems = []
def need(ok, what):
    if not ok: problems.append(what)
need("Simulator connected on TCP port 4567" in console, "PX4 did not say it connected to the simulator")
need("Ready for takeoff" in console, "PX4 never said 'Ready for takeoff!' (its preflight checks failed on quadsim's sensors)")
need(link["exchanges"] == 5000 or link["exchanges"] == 5001, "not one exchange per 4 ms")
need(0 < link["first_answer_t_s"] < 2, "PX4's first actuator message came late or never")
need(link["timeouts"] == 0 and link["failsafe_applied"] == 0, "lockstep timeouts")
need(link["lockstep_answers"] + 1 >= link["actuator_messages"] - 1, "answers that did not pair with their HIL_SENSOR")
need(link["unpaired"] == 0 and link["mavlink_bad_crc"] == 0, "unpaired or corrupt frames")
need(link["control_max"] == 0, "a motor output above 0 while disarmed")
need(link["gcs"]["connected"] and link["gcs"]["heartbeats_received"] >= 5,
     "quadsim's ground-station link did not hear PX4's heartbeat on UDP 14547")
need(not s["crashed"] and s["final_state"]["position_m"][2] < 0.2, "the vehicle left the ground or crashed")
for p in problems: print("FAIL: " + p, file=sys.stderr)
sys.exit(1 if problems else 0)
PY
