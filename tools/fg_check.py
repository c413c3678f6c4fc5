#!/usr/bin/python3
"""Checks quadsim's FlightGear output against a real FlightGear (manual verification).

Starts Xvfb and fgfs headless (null FDM, native-fdm input on UDP, HTTP property server,
the quadsim-iris aircraft of flightgear/quadsim/), waits for the scenery, flies
tools/fg_check_flight.yaml with --realtime --flightgear, reads FlightGear's position,
attitude, rotor and fuel properties during and after the flight, and compares them with
log.csv. Needs the Debian packages flightgear, xvfb and xauth (not in the project's
install list: about 3 GB). Exit 0 when every value agrees, 1 otherwise.

usage: tools/fg_check.py [--quadsim build/app/quadsim] [--keep DIR] [--aircraft c172p]
"""
import argparse
import csv
import json
import math
import os
import shutil
import struct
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
    for i in range(4):
        s["rpm%d" % i] = float(prop("/engines/engine[%d]/rpm" % i))
    return s


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


# FlightGear turns the packet's radians into degrees with SimGear's single-precision
# SG_RADIANS_TO_DEGREES = 180.0f / SG_PI, SG_PI = (float) M_PI: 57.2957763671875, not
# 57.29577951308232 (relative -5.49e-8, FlightGear's FDM/flightProperties.cxx and SimGear's
# constants.h; docs/flightgear.md). Every angle it shows is that much closer to 0 than sent:
# at PHNL the position sits 0.90 m east and 0.13 m south of the packet's.
FG_DEG_PER_RAD = f32(180.0 / f32(math.pi))


def expected(row):
    """What FlightGear should show for a log row: the test's own flat-earth geodesy, then
    FlightGear's radians-to-degrees factor."""
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    lat0, lon0, h0 = 21.3187, -157.9225, 4.0
    s = math.sin(math.radians(lat0))
    n = a / math.sqrt(1 - e2 * s * s)
    m = a * (1 - e2) / (1 - e2 * s * s) ** 1.5
    x, y, z = float(row["pos_x_m"]), float(row["pos_y_m"]), float(row["pos_z_m"])
    lat = math.radians(lat0) + y / (m + h0)
    lon = math.radians(lon0) + x / ((n + h0) * math.cos(math.radians(lat0)))
    e = {"lat": lat * FG_DEG_PER_RAD, "lon": lon * FG_DEG_PER_RAD,
         "alt_ft": (h0 + z + (x * x + y * y) / (2 * n)) / 0.3048,  # the earth curves away
         "roll": float(row["roll_deg"]),
         "pitch": -float(row["pitch_deg"]), "heading": (90 - float(row["yaw_deg"])) % 360}
    for i in range(4):
        e["rpm%d" % i] = float(row["omega%d_radps" % i]) * 60 / (2 * math.pi)
    return e


def diffs(fg, exp):
    d = {k: fg[k] - exp[k] for k in fg}
    if "heading" in d:
        d["heading"] = (d["heading"] + 180) % 360 - 180
    d["north_m"] = d.pop("lat") * 110750.0  # metres per degree near 21 N (approx., for display)
    d["east_m"] = d.pop("lon") * 103800.0
    return d


# FlightGear prints positions to 1e-6 deg (0.11 m north, 0.10 m east here): with its
# radians-to-degrees factor modelled (FG_DEG_PER_RAD), what is left is that rounding.
TOLERANCE = {"north_m": 0.2, "east_m": 0.2, "alt_ft": 0.05, "roll": 0.01, "pitch": 0.01,
             "heading": 0.01, "rpm0": 0.5, "rpm1": 0.5, "rpm2": 0.5, "rpm3": 0.5}
TANK_GAL_US = 10  # what quadsim sends for each tank (kFgTankLevelGalUs)


def start_flightgear(work, env, procs, aircraft):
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
    if aircraft.startswith("quadsim-"):
        fgfs += ["--aircraft-dir=" + os.path.join(ROOT, "flightgear", "quadsim"), "--aircraft=" + aircraft]
    elif aircraft:
        fgfs += ["--aircraft=" + aircraft]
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
    ap.add_argument("--aircraft", default="quadsim-iris",
                    help="FlightGear aircraft: quadsim-iris (default, from flightgear/quadsim/) or "
                         "one of FlightGear's own, e.g. c172p")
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
        if not args.running and not start_flightgear(work, env, procs, args.aircraft):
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
        good = worst_pos < 0.3
        ok &= good
        print(f"during the flight: {len(samples)} samples, worst distance to a log row within 1 s: "
              f"{worst_pos:.3f} m  {'ok' if good else 'OFF'}")
        # Fuel: the packet fills four tanks; the quadsim aircraft reads them back, and no
        # script of FlightGear's complains (the c172p pops up "Out of fuel!" without).
        levels = [float(prop("/consumables/fuel/tank[%d]/level-gal_us" % t)) for t in range(4)]
        good = all(abs(v - TANK_GAL_US) < 1e-3 for v in levels)
        print(f"fuel tanks (US gal): {levels}  {'ok' if good else 'OFF'}")
        ok &= good or not args.aircraft.startswith("quadsim-")
        if not args.running:
            complaints = open(os.path.join(work, "fgfs.log")).read().count("Out of fuel!")
            print(f"'Out of fuel!' in fgfs.log: {complaints} times  {'ok' if complaints == 0 else 'OFF'}")
            ok &= complaints == 0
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
