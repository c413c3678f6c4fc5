#!/usr/bin/python3
"""Writes the FlightGear aircraft in flightgear/quadsim/ from assets/ and vehicles/.

Run from the repository root:  /usr/bin/python3 tools/make_fg_aircraft.py [--out DIR]
The output is committed; rerun after changing a model in assets/ or a vehicle's rotors,
and commit the result (ctest FlightGearAircraft.* fails while the two disagree).

One aircraft per vehicle file with a model: quadsim-<vehicle>-set.xml names
Models/<vehicle>.xml, which loads a copy of the vehicle's AC3D model and spins each rotorK
object from the property FlightGear's native-fdm input writes from the packet's rpm[K-1],
/engines/engine[K-1]/rpm. The packet carries four rpm: a rotor past the fourth shows the
rpm of the first rotor that turns the same way (the hexa's rotor5 and rotor6 show
rotor1's and rotor2's).

Frames (docs/flightgear.md): our models are body FLU (x forward, y left, z up). SimGear
reads an AC3D file as (x, -z, y) (its AC3D reader turns y-up into z-up), and animation
centres and axes are given in that frame. The <offsets> then turn the model into
FlightGear's aircraft frame (x aft, y right, z up): roll -90 deg takes (x, -z, y) back to
(x, y, z), then heading 180 deg takes FLU to aft-right-up.
"""

import argparse
import glob
import math
import os
import re
import shutil
from xml.sax.saxutils import escape

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FDM_ENGINES = 4  # rpm[] entries in a native-fdm packet
FDM_TANKS = 4  # fuel_quantity[] entries quadsim fills
TANK_GAL_US = 10  # what quadsim sends for each (kFgTankLevelGalUs): the tanks read full
DENSITY_PPG = 6  # lb per US gallon (avgas), only so FlightGear can read the level back
# FlightGear 2020.3 did not draw the crazyflie (10 cm across) at its true size from any
# distance tried (0.25 to 4 m); five times larger it does. Drawn larger, said so.
DRAW_SCALE = {"crazyflie": 5}


def read_vehicle(path):
    """Model file, rotor spins and source line of a vehicle file (a line scan: the rotors
    are one flow map per line; the C++ test cross-checks with quadsim's own parser)."""
    model, spins, source = None, [], ""
    for line in open(path):
        m = re.match(r"model:\s*\{file:\s*([\w.]+)", line)
        if m:
            model = m.group(1)
        m = re.match(r"\s+- \{position_m:.*spin:\s*(cw|ccw)\}", line)
        if m:
            if "axis" in line:
                raise SystemExit("%s: rotors with an axis are not handled here" % path)
            spins.append(m.group(1))
        m = re.match(r'source:\s*"(.*)"', line)
        if m:
            source = m.group(1)
    return model, spins, source


def read_ac(ac_path):
    """Object names in file order, the bounding-box centre (FLU, metres) of each rotorK
    object (where quadsim's renderer pivots it) and the model's radius about its origin.
    Objects are flat under `world`, their vertices relative to `loc`."""
    names, boxes, radius = [], {}, 0.0
    name, loc, lines = None, (0.0, 0.0, 0.0), open(ac_path).read().split("\n")
    i = 0
    while i < len(lines):
        words = lines[i].split()
        if words[:1] == ["OBJECT"]:
            name, loc = None, (0.0, 0.0, 0.0)
        elif words[:1] == ["name"]:
            name = words[1].strip('"')
            names.append(name)
        elif words[:1] == ["loc"]:
            loc = tuple(float(w) for w in words[1:4])
        elif words[:1] == ["numvert"]:
            n = int(words[1])
            verts = [tuple(float(w) + o for w, o in zip(lines[i + 1 + k].split(), loc)) for k in range(n)]
            radius = max([radius] + [math.hypot(*v) for v in verts])
            if name and name.startswith("rotor"):
                boxes[name] = ([min(v[a] for v in verts) for a in range(3)],
                               [max(v[a] for v in verts) for a in range(3)])
            i += n
        i += 1
    centres = {k: tuple((lo + hi) / 2 for lo, hi in zip(*b)) for k, b in boxes.items()}
    return names, centres, radius


def loaded(v):
    """An FLU vector in SimGear's frame of a loaded AC3D file: (x, y, z) -> (x, -z, y)."""
    x, y, z = v
    return (x, -z, y)


def engine_for(channel, spins):
    """The packet engine whose rpm turns rotor `channel`: its own, or past the fourth, the
    first channel with the same spin."""
    return channel if channel < FDM_ENGINES else spins.index(spins[channel])


def num(x):
    s = "%.6f" % x
    return "0" if s in ("0.000000", "-0.000000") else s.rstrip("0").rstrip(".")


def model_xml(name, ac_file, spins, objects, centres, scale):
    out = ['<?xml version="1.0"?>',
           # (no double hyphen inside an XML comment: expat, FlightGear's parser, rejects it)
           "<!-- Written by tools/make_fg_aircraft.py from assets/%s and vehicles/%s.yaml:" % (ac_file, name),
           "     edit those and rerun it. Frames: docs/flightgear.md. -->",
           "<PropertyList>",
           "  <path>%s</path>" % ac_file,
           "  <!-- an FLU model, read by SimGear as (x, -z, y): back to FLU, then to aft-right-up -->",
           "  <offsets>",
           "    <roll-deg>-90</roll-deg>",
           "    <heading-deg>180</heading-deg>",
           "  </offsets>"]
    if scale != 1:
        out += ["  <!-- drawn %s times its size: FlightGear 2020.3 does not draw it at its own -->" % num(scale),
                "  <animation>",
                "    <type>scale</type>"]
        out += ["    <object-name>%s</object-name>" % o for o in objects]
        out += ["    <x-offset>%s</x-offset><y-offset>%s</y-offset><z-offset>%s</z-offset>" % ((num(scale),) * 3),
                "  </animation>"]
    for c, spin in enumerate(spins):
        cx, cy, cz = loaded(centres["rotor%d" % (c + 1)])
        ax, ay, az = loaded((0, 0, 1))
        engine = engine_for(c, spins)
        note = "" if engine == c else "; the packet has four rpm: rotor%d's, the same spin" % (engine + 1)
        out += ["  <!-- channel %d, %s seen from above%s -->" % (c, spin, note),
                "  <animation>",
                "    <type>spin</type>",
                "    <object-name>rotor%d</object-name>" % (c + 1),
                "    <property>/engines/engine[%d]/rpm</property>" % engine,
                # A spin turns right-handed about its axis for a positive value: ccw from
                # above is +rpm about body up, cw is -rpm.
                "    <factor>%d</factor>" % (1 if spin == "ccw" else -1),
                "    <center><x-m>%s</x-m><y-m>%s</y-m><z-m>%s</z-m></center>" % (num(cx), num(cy), num(cz)),
                "    <axis><x>%s</x><y>%s</y><z>%s</z></axis>" % (num(ax), num(ay), num(az)),
                "  </animation>"]
    out += ["</PropertyList>", ""]
    return "\n".join(out)


def set_xml(name, rotors, source, radius_m):
    # The default view (0) is a camera fixed to the vehicle, behind and above it, a few
    # vehicle radii away: FlightGear's eyepoint offsets are x right, y up, z back. It must
    # be "internal": FlightGear 2020.3 hides the aircraft in view 0 otherwise. Its near
    # plane (0.5 m by default) comes in to a fifth of the distance.
    back, up = 4 * radius_m, 1.2 * radius_m
    out = ['<?xml version="1.0"?>',
           "<!-- Written by tools/make_fg_aircraft.py: edit that and rerun it. For quadsim's",
           "     FlightGear stream, as aircraft quadsim-%s of this folder: docs/flightgear.md -->" % name,
           "<PropertyList>",
           "  <sim>",
           "    <description>quadsim %s (%d rotors)</description>" % (name, rotors),
           "    <long-description>The quadsim vehicle %s, flown by quadsim and shown here from its" % name,
           "      native-fdm packets (position, attitude, rotor rpm). Vehicle data: %s</long-description>"
           % escape(source),
           "    <author>quadsim</author>",
           "    <status>development</status>",
           "    <minimum-fg-version>2020.3</minimum-fg-version>",
           "    <!-- quadsim flies it: no flight model of FlightGear's own -->",
           "    <flight-model>null</flight-model>",
           "    <model>",
           "      <path>Aircraft/quadsim/Models/%s.xml</path>" % name,
           "    </model>",
           '    <view n="0">',
           '      <internal type="bool">true</internal>',
           "      <config>",
           '        <x-offset-m type="double">0</x-offset-m>',
           '        <y-offset-m type="double">%s</y-offset-m>' % num(round(up, 2)),
           '        <z-offset-m type="double">%s</z-offset-m>' % num(round(back, 2)),
           '        <pitch-offset-deg type="double">%s</pitch-offset-deg>'
           % num(round(-math.degrees(math.atan2(up, back)), 1)),
           '        <ground-level-nearplane-m type="double">%s</ground-level-nearplane-m>' % num(round(back / 5, 2)),
           "      </config>",
           "    </view>",
           "    <!-- the chase views (v key) close in on a small vehicle too -->",
           '    <chase-distance-m type="double">%s</chase-distance-m>' % num(round(-8 * radius_m, 1)),
           "  </sim>",
           # FlightGear reads a tank's level-gal_us back as 0 without a density, and the
           # level of a tank without a capacity is zeroed by any script that sets its
           # level-norm: the four tanks quadsim fills get both, so they read full, as sent.
           "  <consumables>",
           "    <fuel>"]
    for t in range(FDM_TANKS):
        out.append('      <tank n="%d"><capacity-gal_us type="double">%s</capacity-gal_us>'
                   '<density-ppg type="double">%s</density-ppg></tank>' % (t, num(TANK_GAL_US), num(DENSITY_PPG)))
    out += ["    </fuel>",
            "  </consumables>",
            "</PropertyList>",
            ""]
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "flightgear", "quadsim"),
                    help="the aircraft folder to write (default: flightgear/quadsim)")
    out = ap.parse_args().out
    models = os.path.join(out, "Models")
    os.makedirs(models, exist_ok=True)
    # Only what this script writes is removed: a vehicle gone from vehicles/ loses its aircraft.
    for old in glob.glob(os.path.join(out, "quadsim-*-set.xml")) + glob.glob(os.path.join(models, "*")):
        os.remove(old)
    for path in sorted(glob.glob(os.path.join(ROOT, "vehicles", "*.yaml"))):
        name = os.path.splitext(os.path.basename(path))[0]
        ac_file, spins, source = read_vehicle(path)
        if ac_file is None:
            continue  # a vehicle without a model gets no aircraft
        if not spins:
            raise SystemExit("%s: no rotors found" % path)
        ac_path = os.path.join(ROOT, "assets", ac_file)
        objects, centres, radius_m = read_ac(ac_path)
        missing = [k for k in range(1, len(spins) + 1) if "rotor%d" % k not in centres]
        if missing:
            raise SystemExit("%s: no object rotor%d" % (ac_path, missing[0]))
        scale = DRAW_SCALE.get(name, 1)
        shutil.copyfile(ac_path, os.path.join(models, ac_file))
        with open(os.path.join(models, name + ".xml"), "w") as f:
            f.write(model_xml(name, ac_file, spins, objects, centres, scale))
        with open(os.path.join(out, "quadsim-%s-set.xml" % name), "w") as f:
            f.write(set_xml(name, len(spins), source, radius_m * scale))


if __name__ == "__main__":
    main()
