#!/usr/bin/python3
"""Writes the multirotor models in assets/ (AC3D, and OBJ + MTL for the quadrotor).

Run from the repository root:  /usr/bin/python3 tools/make_models.py
The output is committed; rerun after changing a geometry below and commit the result.

Every model is in metres, in the body frame FLU (x forward, y left, z up), origin at the
centre of mass, so a vehicle file's `model:` block needs no scale or rotation. Objects are
named `body`, `armK`, `motorK`, `legs` and `rotorK` (K = channel + 1, the channel order
of the vehicle file named in each model below); quadsim spins each `rotorK` about its axis
through the centre of its bounding box, so a rotor object holds only the hub and blades.
"""

import math
import os

ASSETS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets")

# name: (rgb as written in the file, 0..1)
MATERIALS = [
    ("frame", (0.20, 0.21, 0.23)),
    ("arm", (0.55, 0.56, 0.58)),
    ("nose", (0.85, 0.12, 0.10)),
    ("motor", (0.10, 0.10, 0.11)),
    ("prop_front", (0.95, 0.50, 0.08)),
    ("prop_back", (0.15, 0.45, 0.85)),
    ("tip", (0.97, 0.97, 0.97)),
    ("leg", (0.08, 0.08, 0.08)),
]
MAT = {name: i for i, (name, _) in enumerate(MATERIALS)}


class Obj:
    """One named object: vertices (x, y, z) and faces (vertex indices CCW seen from outside,
    material index)."""

    def __init__(self, name):
        self.name = name
        self.verts = []
        self.faces = []

    def add_box(self, centre, size, yaw, mat):
        cx, cy, cz = centre
        hx, hy, hz = (s / 2 for s in size)
        c, s = math.cos(yaw), math.sin(yaw)
        base = len(self.verts)
        for i in range(8):
            x = hx if i & 1 else -hx
            y = hy if i & 2 else -hy
            z = hz if i & 4 else -hz
            self.verts.append((cx + c * x - s * y, cy + s * x + c * y, cz + z))
        # Corner index bits: 1 = +x, 2 = +y, 4 = +z.
        quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
        for q in quads:
            self.faces.append(([base + k for k in q], mat))

    def add_cylinder(self, centre, radius, height, mat, segments=16):
        cx, cy, cz = centre
        base = len(self.verts)
        for i in range(segments):
            a = 2 * math.pi * i / segments
            x, y = cx + radius * math.cos(a), cy + radius * math.sin(a)
            self.verts.append((x, y, cz - height / 2))
            self.verts.append((x, y, cz + height / 2))
        for i in range(segments):
            j = (i + 1) % segments
            b0, t0, b1, t1 = base + 2 * i, base + 2 * i + 1, base + 2 * j, base + 2 * j + 1
            self.faces.append(([b0, b1, t1, t0], mat))
        self.faces.append(([base + 2 * i + 1 for i in range(segments)], mat))
        self.faces.append(([base + 2 * i for i in reversed(range(segments))], mat))


def multirotor(rotors, prop_radius_m, body_m, bottom_m, arm_width_m):
    """A frame with a central body, one arm, motor and two-blade rotor per rotor position
    (x, y, z in metres, channel order) and skids down to z = -bottom_m."""
    bx, by, bz = body_m
    objs = []
    body = Obj("body")
    body.add_box((0, 0, 0), (bx, by, bz), 0, MAT["frame"])
    body.add_box((bx * 0.45, 0, bz * 0.5), (bx * 0.25, by * 0.3, bz * 0.3), 0, MAT["nose"])
    objs.append(body)
    motor_h = max(bz * 0.8, 0.006)
    for k, (x, y, z) in enumerate(rotors, start=1):
        length = math.hypot(x, y)
        yaw = math.atan2(y, x)
        arm = Obj("arm%d" % k)
        arm_mat = MAT["nose"] if x > 1e-9 else MAT["arm"]
        arm.add_box((x / 2, y / 2, z - motor_h * 0.5), (length, arm_width_m, arm_width_m * 0.6),
                    yaw, arm_mat)
        objs.append(arm)
        motor = Obj("motor%d" % k)
        motor.add_cylinder((x, y, z - motor_h / 2), arm_width_m * 0.9, motor_h, MAT["motor"])
        objs.append(motor)
        rotor = Obj("rotor%d" % k)
        # Hub and blades centred on the rotor axis: the bounding-box centre is the pivot.
        prop_z = z + prop_radius_m * 0.05
        thick = prop_radius_m * 0.03
        chord = prop_radius_m * 0.16
        prop_mat = MAT["prop_front"] if x > 1e-9 else MAT["prop_back"]
        rotor.add_cylinder((x, y, prop_z), chord * 0.45, thick * 2.0, MAT["motor"], 12)
        rotor.add_box((x, y, prop_z), (2 * prop_radius_m, chord, thick), yaw, prop_mat)
        # A light tip on one blade only, so a turned rotor looks different.
        tip_at = 0.85 * prop_radius_m
        rotor.add_box((x + tip_at * math.cos(yaw), y + tip_at * math.sin(yaw), prop_z),
                      (0.3 * prop_radius_m, chord, thick * 1.4), yaw, MAT["tip"])
        objs.append(rotor)
    legs = Obj("legs")
    leg_h = bottom_m - bz / 2
    if leg_h > 0:
        w = arm_width_m * 0.5
        for sy in (-1, 1):
            legs.add_box((0, sy * by * 0.45, -bz / 2 - leg_h / 2), (w, w, leg_h), 0, MAT["leg"])
            legs.add_box((0, sy * by * 0.45, -bottom_m + w / 4), (bx * 1.6, w, w / 2), 0, MAT["leg"])
        objs.append(legs)
    return objs


def write_ac(path, objs):
    with open(path, "w") as f:
        f.write("AC3Db\n")
        for name, (r, g, b) in MATERIALS:
            f.write('MATERIAL "%s" rgb %.3f %.3f %.3f  amb %.3f %.3f %.3f  emis 0 0 0  '
                    "spec 0.1 0.1 0.1  shi 16  trans 0\n" % (name, r, g, b, r, g, b))
        f.write("OBJECT world\nkids %d\n" % len(objs))
        for o in objs:
            f.write('OBJECT poly\nname "%s"\nloc 0 0 0\nnumvert %d\n' % (o.name, len(o.verts)))
            for v in o.verts:
                f.write("%.6f %.6f %.6f\n" % v)
            f.write("numsurf %d\n" % len(o.faces))
            for idx, mat in o.faces:
                # 0x00: a flat-shaded polygon, one-sided.
                f.write("SURF 0x00\nmat %d\nrefs %d\n" % (mat, len(idx)))
                for i in idx:
                    f.write("%d 0 0\n" % i)
            f.write("kids 0\n")


def write_obj(path, objs):
    mtl = os.path.splitext(os.path.basename(path))[0] + ".mtl"
    with open(os.path.join(os.path.dirname(path), mtl), "w") as f:
        for name, (r, g, b) in MATERIALS:
            f.write("newmtl %s\nKd %.3f %.3f %.3f\nKa %.3f %.3f %.3f\nKs 0.1 0.1 0.1\nNs 16\n\n"
                    % (name, r, g, b, r, g, b))
    with open(path, "w") as f:
        f.write("# written by tools/make_models.py: metres, body FLU, origin at the CoM\n")
        f.write("mtllib %s\n" % mtl)
        base = 1
        for o in objs:
            f.write("o %s\n" % o.name)
            for v in o.verts:
                f.write("v %.6f %.6f %.6f\n" % v)
            for idx, mat in o.faces:
                f.write("usemtl %s\n" % MATERIALS[mat][0])
                f.write("f %s\n" % " ".join(str(base + i) for i in idx))
            base += len(o.verts)


def main():
    os.makedirs(ASSETS, exist_ok=True)
    # vehicles/iris.yaml (PX4 quad-x order), 10-inch propellers; collision box 0.11 m high.
    iris = [(0.13, -0.22, 0.023), (-0.13, 0.20, 0.023), (0.13, 0.22, 0.023), (-0.13, -0.20, 0.023)]
    quad = multirotor(iris, 0.12, (0.16, 0.10, 0.05), 0.055, 0.022)
    write_ac(os.path.join(ASSETS, "quadrotor.ac"), quad)
    write_obj(os.path.join(ASSETS, "quadrotor.obj"), quad)
    # vehicles/hexa.yaml: arm 0.275 m, rotor 0 at -30 deg, counter-clockwise order.
    hexa = [(0.275 * math.cos(math.radians(a)), 0.275 * math.sin(math.radians(a)), 0.02)
            for a in (-30, 30, 90, 150, -150, -90)]
    write_ac(os.path.join(ASSETS, "hexarotor.ac"), multirotor(hexa, 0.12, (0.18, 0.18, 0.05), 0.06, 0.022))
    # vehicles/crazyflie.yaml: rotors at +-28.072 mm, 45 mm propellers,
    # collision cylinder 25 mm high.
    a = 0.028072
    cf = [(a, -a, 0.0), (-a, a, 0.0), (a, a, 0.0), (-a, -a, 0.0)]
    write_ac(os.path.join(ASSETS, "crazyflie.ac"), multirotor(cf, 0.0225, (0.03, 0.03, 0.008), 0.0125, 0.005))
    # vehicles/fg_quad.yaml: plus frame, order front, left, rear, right; box 0.1 m high.
    fg = [(0.25, 0, 0), (0, 0.25, 0), (-0.25, 0, 0), (0, -0.25, 0)]
    write_ac(os.path.join(ASSETS, "fg_quad.ac"), multirotor(fg, 0.13, (0.15, 0.15, 0.05), 0.05, 0.022))
    # vehicles/dipo_quad.yaml: plus frame, order front, right, rear, left; box 0.12 m high.
    dipo = [(0.285, 0, 0), (0, -0.285, 0), (-0.285, 0, 0), (0, 0.285, 0)]
    write_ac(os.path.join(ASSETS, "dipo_quad.ac"), multirotor(dipo, 0.14, (0.16, 0.16, 0.06), 0.06, 0.024))


if __name__ == "__main__":
    main()
