#!/usr/bin/python3
"""Checks quadsim's FlightGear output against a real FlightGear (manual verification).

Starts Xvfb and fgfs headless (null FDM, native-fdm input on UDP, HTTP property server),
waits for the scenery, flies tools/fg_check_flight.yaml with --realtime --flightgear, reads
FlightGear's position and attitude properties during and after the flight, and compares
them with log.csv. Needs the Debian packages flightgear, xvfb and xauth (not in the
project's install list: about 3 GB). Exit 0 when every value agrees, 1 otherwise.

usage: tools/fg_check.py [--quadsim build/app/quadsim] [--keep DIR]
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

FDM_PORT, HTTP_PORT, DISPLAY = 5507, 8087, ":97"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def prop(path):
    with urllib.request.urlopen(f"http://127.0.0.1:{HTTP_PORT}/json{path}", timeout=5) as r:
        return json.load(r).get("value")


def children(path):
    """One request for a whole property folder: FlightGear answers once per frame (about
    1 s per request with software rendering), so values read in one request belong together."""
    with urllib.request.urlopen(f"http://127.0.0.1:{HTTP_PORT}/json{path}?d=1", timeout=10) as r:
        return {c["name"]: c.get("value") for c in json.load(r).get("children", [])}


def position():
    p = children("/position")
    return {"lat": float(p["latitude-deg"]), "lon": float(p["longitude-deg"]), "alt_ft": float(p["altitude-ft"])}


def state():
    s = position()
    o = children("/orientation")
    s.update(roll=float(o["roll-deg"]), pitch=float(o["pitch-deg"]), heading=float(o["heading-deg"]))
    s["rpm0"] = float(prop("/engines/engine[0]/rpm"))
    return s


def expected(row):
    """What FlightGear should show for a log row: the test's own flat-earth geodesy."""
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    lat0, lon0, h0 = 21.3187, -157.9225, 4.0
    s = math.sin(math.radians(lat0))
    n = a / math.sqrt(1 - e2 * s * s)
    m = a * (1 - e2) / (1 - e2 * s * s) ** 1.5
    x, y, z = float(row["pos_x_m"]), float(row["pos_y_m"]), float(row["pos_z_m"])
    return {"lat": lat0 + math.degrees(y / (m + h0)),
            "lon": lon0 + math.degrees(x / ((n + h0) * math.cos(math.radians(lat0)))),
            "alt_ft": (h0 + z + (x * x + y * y) / (2 * n)) / 0.3048,  # the earth curves away
            "roll": float(row["roll_deg"]),
            "pitch": -float(row["pitch_deg"]), "heading": (90 - float(row["yaw_deg"])) % 360,
            "rpm0": float(row["omega0_radps"]) * 60 / (2 * math.pi)}


def diffs(fg, exp):
    d = {k: fg[k] - exp[k] for k in fg}
    if "heading" in d:
        d["heading"] = (d["heading"] + 180) % 360 - 180
    d["north_m"] = d.pop("lat") * 110750.0  # metres per degree near 21 N (approx., for display)
    d["east_m"] = d.pop("lon") * 103800.0
    return d


# FlightGear prints positions to 1e-6 deg (0.11 m north, 0.10 m east here), and in our runs
# showed a constant offset of about +0.93 m east, -0.11 m north from the packet (whatever
# the heading or position; the packet itself is checked to 1 cm by the ctest decoder):
# horizontal tolerance 1.5 m, reported separately.
TOLERANCE = {"north_m": 1.5, "east_m": 1.5, "alt_ft": 0.05, "roll": 0.01, "pitch": 0.01,
             "heading": 0.01, "rpm0": 0.5}


def start_flightgear(work, env, procs):
    """Xvfb and fgfs headless; True once the scenery is loaded."""
    procs.append(subprocess.Popen(["Xvfb", DISPLAY, "-screen", "0", "800x600x24", "-nolisten", "tcp"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    time.sleep(1)
    fgfs = ["/usr/games/fgfs", "--fdm=null", f"--native-fdm=socket,in,30,127.0.0.1,{FDM_PORT},udp",
            f"--httpd=127.0.0.1:{HTTP_PORT}", "--airport=PHNL", "--disable-sound",
            "--disable-ai-traffic", "--disable-real-weather-fetch", "--disable-splash-screen",
            "--geometry=800x600", "--timeofday=noon",
            "--prop:/sim/rendering/draw-mask/terrain=false",
            "--prop:/sim/rendering/draw-mask/models=false",
            "--prop:/sim/rendering/draw-mask/clouds=false"]
    print("starting:", " ".join(fgfs), flush=True)
    log = open(os.path.join(work, "fgfs.log"), "w")
    procs.append(subprocess.Popen(fgfs, env=env, stdout=log, stderr=subprocess.STDOUT))
    start = time.time()
    while True:
        try:
            if prop("/sim/sceneryloaded") in (True, "true", 1):
                break
        except OSError:
            pass
        if time.time() - start > 600 or procs[-1].poll() is not None:
            print("FlightGear did not come up; see", os.path.join(work, "fgfs.log"))
            return False
        time.sleep(0.5)
    print(f"FlightGear ready after {time.time() - start:.1f} s", flush=True)

    return True


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quadsim", default=os.path.join(ROOT, "build/app/quadsim"))
    ap.add_argument("--keep", help="keep the run folder here")
    ap.add_argument("--running", metavar="FDM_PORT,HTTP_PORT",
                    help="use a FlightGear already started with these ports instead of starting one")
    args = ap.parse_args()
    global FDM_PORT, HTTP_PORT
    if args.running:
        FDM_PORT, HTTP_PORT = (int(v) for v in args.running.split(","))
    work = args.keep or tempfile.mkdtemp(prefix="fg_check_")
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, DISPLAY=DISPLAY, DBUS_FATAL_WARNINGS="0")
    procs = []
    try:
        if not args.running and not start_flightgear(work, env, procs):
            return 1
        out = os.path.join(work, "run")
        run = subprocess.Popen([args.quadsim, "run", os.path.join(ROOT, "tools/fg_check_flight.yaml"),
                                "--realtime", "--quiet", "--out", out,
                                "--flightgear", f"127.0.0.1:{FDM_PORT}"])
        t0 = time.time()
        samples = []  # (wall seconds since start, FlightGear state) during the flight
        while run.poll() is None:
            before = time.time() - t0
            fg = position()
            samples.append(((before + time.time() - t0) / 2, fg))
        if run.returncode != 0:
            print("quadsim run failed:", run.returncode)
            return 1
        time.sleep(1.0)
        final = state()
        rows = list(csv.DictReader(open(os.path.join(out, "log.csv"))))
        ok = True
        d = diffs(final, expected(rows[-1]))
        print("after the flight (FlightGear minus log.csv's last row):")
        for k, v in d.items():
            good = abs(v) <= TOLERANCE[k]
            ok &= good
            print(f"  {k:8s} {v:+.4f}  {'ok' if good else 'OFF'}  (FlightGear {final.get(k, float('nan')):.6f})"
                  if k in final else f"  {k:8s} {v:+.4f}  {'ok' if good else 'OFF'}")
        # During the flight: the FlightGear state must match some log row within 0.5 s of the
        # wall time it was read (the run and this script start within a few ms).
        worst_pos = 0.0
        for wall, fg in samples:
            near = [r for r in rows if abs(float(r["t_s"]) - wall) < 1.0]
            best = min((diffs(fg, expected(r)) for r in near),
                       key=lambda dd: math.hypot(dd["north_m"], dd["east_m"], dd["alt_ft"] * 0.3048))
            worst_pos = max(worst_pos, math.hypot(best["north_m"], best["east_m"], best["alt_ft"] * 0.3048))
        good = worst_pos < 1.5
        ok &= good
        print(f"during the flight: {len(samples)} samples, worst distance to a log row within 1 s: "
              f"{worst_pos:.3f} m  {'ok' if good else 'OFF'}")
        print("final FlightGear state:", json.dumps(final))
        return 0 if ok else 1
    finally:
        for p in reversed(procs):
            p.terminate()
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
