#!/usr/bin/env python3
"""Generates robots/armar3/armar3.urdf from the Simox description in robots/armar3/simox/.

Usage: tools/armar3/generate_urdf.py [--simox DIR] [--out FILE] [--eef-out FILE] [--samples N]

Every number of the kinematics comes from the Simox XML, composed with the rules of
robots/armar3/simox/README.md:
  - a node's pose = parent pose x (its <Transform> children in file order) x Rot(axis, q);
  - <DH a d theta alpha> = RotZ(theta) TransZ(d) TransX(a) RotX(alpha);
  - <rollpitchyaw> = Rz(yaw) Ry(pitch) Rx(roll);
  - a revolute joint without <axis> turns about its local z.
Each URDF link frame is the frame of its Simox node (so joint zeros and directions are Simox's);
base_link is the Simox platform frame turned into REP-103 axes (x_urdf = y_simox,
y_urdf = -x_simox, z_urdf = z_simox). Fixed Simox nodes are folded into the joint origins.

Collision geometry is written here, as boxes, cylinders and spheres placed in the Simox platform
frame at q = 0 (millimetres, where the README's check numbers live) and converted into each link
frame. Inertias are those of the link's primitives as solids of uniform density carrying the
link's mass. It also writes armar3.eef.yaml, with the pairs of links whose collisions are ignored:
adjacent links (also across links without geometry), pairs that overlap at q = 0, and
pairs that never overlap in N random configurations (oriented bounding boxes of the primitives,
a conservative test).
"""
import argparse
import math
import os
import random
import sys
import xml.etree.ElementTree as ET

# ---------------------------------------------------------------- 4x4 homogeneous matrices


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def identity():
    return [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]


def trans(x, y, z):
    m = identity()
    m[0][3], m[1][3], m[2][3] = x, y, z
    return m


def rot_axis(axis, q):
    """Rodrigues rotation about a unit axis."""
    x, y, z = axis
    n = math.sqrt(x * x + y * y + z * z)
    x, y, z = x / n, y / n, z / n
    c, s = math.cos(q), math.sin(q)
    t = 1 - c
    m = identity()
    m[0][0:3] = [t * x * x + c, t * x * y - s * z, t * x * z + s * y]
    m[1][0:3] = [t * x * y + s * z, t * y * y + c, t * y * z - s * x]
    m[2][0:3] = [t * x * z - s * y, t * y * z + s * x, t * z * z + c]
    return m


def rot_x(q):
    return rot_axis((1, 0, 0), q)


def rot_y(q):
    return rot_axis((0, 1, 0), q)


def rot_z(q):
    return rot_axis((0, 0, 1), q)


def inverse(m):
    r = [[m[j][i] for j in range(3)] for i in range(3)]
    p = [m[i][3] for i in range(3)]
    out = identity()
    for i in range(3):
        for j in range(3):
            out[i][j] = r[i][j]
        out[i][3] = -sum(r[i][k] * p[k] for k in range(3))
    return out


def apply(m, p):
    return [sum(m[i][k] * p[k] for k in range(3)) + m[i][3] for i in range(3)]


def rotate(m, v):
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


def rpy_of(m):
    """URDF rpy (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation."""
    pitch = math.atan2(-m[2][0], math.hypot(m[0][0], m[1][0]))
    if abs(math.cos(pitch)) < 1e-9:  # gimbal lock: put everything into yaw
        roll = 0.0
        yaw = math.atan2(-m[0][1], m[1][1])
    else:
        roll = math.atan2(m[2][1], m[2][2])
        yaw = math.atan2(m[1][0], m[0][0])
    return [roll, pitch, yaw]


def clean(v, eps=1e-12):
    return 0.0 if abs(v) < eps else v


def fmt(values, digits=12):
    return " ".join(("%.*g" % (digits, clean(v))) for v in values)


# ---------------------------------------------------------------- Simox XML


def attr(el, *names, default=None):
    for n in names:
        for k, v in el.attrib.items():
            if k.lower() == n.lower():
                return v
    return default


def angle_unit(el):
    u = (attr(el, "unitsangle", "units", "unit", default="radian") or "radian").lower()
    return math.pi / 180.0 if u.startswith("deg") else 1.0


def length_unit(el):
    u = (attr(el, "unitslength", "units", "unit", default="mm") or "mm").lower()
    return 1.0 if u == "mm" else 1000.0  # everything is composed in mm


def parse_transform(tr):
    m = identity()
    for el in tr:
        tag = el.tag.lower()
        if tag == "dh":
            au, lu = angle_unit(el), length_unit(el)
            a = float(attr(el, "a", default="0")) * lu
            d = float(attr(el, "d", default="0")) * lu
            theta = float(attr(el, "theta", default="0")) * au
            alpha = float(attr(el, "alpha", default="0")) * au
            m = mat_mul(m, mat_mul(mat_mul(rot_z(theta), trans(0, 0, d)),
                                   mat_mul(trans(a, 0, 0), rot_x(alpha))))
        elif tag == "translation":
            lu = length_unit(el)
            m = mat_mul(m, trans(*(float(attr(el, k, default="0")) * lu for k in "xyz")))
        elif tag == "rollpitchyaw":
            au = angle_unit(el)
            r, p, y = (float(attr(el, k, default="0")) * au for k in ("roll", "pitch", "yaw"))
            m = mat_mul(m, mat_mul(rot_z(y), mat_mul(rot_y(p), rot_x(r))))
        else:
            raise ValueError("unknown transform element <%s>" % el.tag)
    return m


class Node:
    def __init__(self, name):
        self.name = name
        self.local = identity()
        self.joint = None  # None, or dict(type, axis, lo, hi)
        self.children = []
        self.parent = None
        self.mass = None


def load_simox(directory, filename, nodes):
    root = ET.parse(os.path.join(directory, filename)).getroot()
    for rn in root.findall("RobotNode"):
        node = nodes.setdefault(rn.get("name"), Node(rn.get("name")))
        for tr in rn.findall("Transform"):
            node.local = mat_mul(node.local, parse_transform(tr))
        j = rn.find("Joint")
        if j is not None:
            kind = j.get("type")
            ax = None
            for el in j:
                if el.tag.lower() in ("axis", "translationdirection"):
                    ax = [float(attr(el, k, default="0")) for k in "xyz"]
            lim = j.find("Limits")
            lo = hi = None
            if lim is not None:
                scale = math.pi / 180.0 if lim.get("unit", "radian").startswith("deg") else 1.0
                lo, hi = float(lim.get("lo")) * scale, float(lim.get("hi")) * scale
            node.joint = {"type": kind, "axis": ax or [0.0, 0.0, 1.0], "lo": lo, "hi": hi}
        ph = rn.find("Physics")
        if ph is not None and ph.find("Mass") is not None:
            mel = ph.find("Mass")
            scale = 0.001 if (mel.get("unit") or mel.get("units") or "kg") == "g" else 1.0
            node.mass = float(mel.get("value")) * scale
        for c in rn.findall("Child"):
            node.children.append(c.get("name"))
        for cfr in rn.findall("ChildFromRobot"):
            sub = cfr.find("File").text.strip()
            sub_root = load_simox(directory, sub, nodes)
            node.children.append(sub_root)
    return root.get("RootNode")


def link_tree(nodes):
    for n in nodes.values():
        for c in n.children:
            nodes[c].parent = n.name


def pose_in_platform(nodes, name, q):
    """Simox pose of node `name` in the Platform frame for joint values q (by Simox name)."""
    chain = []
    n = name
    while n != "Platform":
        chain.append(n)
        n = nodes[n].parent
        if n is None:
            raise ValueError("%s is not below Platform" % name)
    m = identity()
    for n in reversed(chain):
        node = nodes[n]
        m = mat_mul(m, node.local)
        if node.joint is not None and node.joint["type"] == "revolute":
            m = mat_mul(m, rot_axis(node.joint["axis"], q.get(n, 0.0)))
    return m


# ---------------------------------------------------------------- the URDF layout

SIDES = [("left", "L", -1.0), ("right", "R", 1.0)]  # x_simox sign of each side

# URDF joint name -> Simox node (movable joints)
JOINTS = [
    ("hip_pitch", "Hip Pitch"), ("hip_roll", "Hip Roll"), ("hip_yaw", "Hip Yaw"),
    ("neck_1_pitch", "Neck_1_Pitch"), ("neck_2_roll", "Neck_2_Roll"),
    ("neck_3_yaw", "Neck_3_Yaw"), ("head_tilt", "Head_Tilt"), ("cameras", "Cameras"),
    ("eye_left", "Eye_Left"), ("eye_right", "Eye_Right"),
]
for side, s, _ in SIDES:
    JOINTS += [("shoulder_1_" + side, "Shoulder 1 " + s), ("shoulder_2_" + side, "Shoulder 2 " + s),
               ("upperarm_" + side, "Upperarm " + s), ("elbow_" + side, "Elbow " + s),
               ("underarm_" + side, "Underarm " + s), ("wrist_1_" + side, "Wrist 1 " + s),
               ("wrist_2_" + side, "Wrist 2 " + s)]

# Fixed frames: URDF link -> (Simox node, URDF parent link)
FIXED = [("head_base", "Head Base", "hip_yaw_link"),
         ("eye_left_camera", "EyeLeftCamera", "eye_left_link"),
         ("eye_right_camera", "EyeRightCamera", "eye_right_link")]
for side, s, _ in SIDES:
    FIXED += [("hand_" + side, "Hand %s Base" % s, "wrist_2_%s_link" % side),
              ("tcp_" + side, "TCP " + s, "hand_" + side)]

# Efforts (N m): sized for the arm's own weight plus a few kg at the hand, with margin.
EFFORT = {"hip_pitch": 400, "hip_roll": 400, "hip_yaw": 200, "neck_1_pitch": 40,
          "neck_2_roll": 40, "neck_3_yaw": 20, "head_tilt": 40, "cameras": 5, "eye_left": 2,
          "eye_right": 2}
for side, _, _ in SIDES:
    EFFORT.update({"shoulder_1_" + side: 150, "shoulder_2_" + side: 150, "upperarm_" + side: 80,
                   "elbow_" + side: 80, "underarm_" + side: 40, "wrist_1_" + side: 30,
                   "wrist_2_" + side: 30})

# The hand is one rigid link in the URDF: its mass is the sum of the masses in the hand's Simox
# subtree (in the data: two palm segments of 0.8 kg and ten finger links of 0.5 kg, 6.6 kg; the
# README's "about 0.8 plus 0.5 per finger link" counts only one palm segment).
HAND_ROOT = "Hand Palm 1 %s"


def subtree_mass(nodes, name):
    """Total mass of node `name` and everything below it (nodes without a mass count 0)."""
    node = nodes[name]
    return (node.mass or 0.0) + sum(subtree_mass(nodes, c) for c in node.children)


SMALL_MASS = 0.1  # links the data gives no mass for (cameras, eyes, wrist 2)


def geometry_spec(nodes):
    """Collision primitives per URDF link, in the Simox platform frame at q = 0 (mm).

    ('box', centre, size) is aligned with the platform axes unless a frame is given;
    ('cyl', p0, p1, radius) runs between two points; ('sphere', centre, radius).
    Hand shapes are given in the Simox hand frame (('hbox', centre, size, name)); the name is
    written as the URDF <collision name>, which the end-effector file's contact_shapes refer to.
    """
    p = lambda n: [pose_in_platform(nodes, n, {})[i][3] for i in range(3)]
    g = {
        # Holonomic platform with the lower body: a cylinder up to 0.7 m.
        "base_link": [("cyl", [0, 0, 0], [0, 0, 700], 350.0)],
        # Hip joint housing around the three hip axes.
        "hip_pitch_link": [("box", [0, 150, 870], [300, 200, 160])],
        # Torso from the hip to the shoulders, centred on the arms' centre (y = 123).
        "hip_yaw_link": [("box", [0, 123, 1210], [300, 220, 500])],
        # Neck base on top of the torso.
        "head_base": [("cyl", [0, 123, 1460], [0, 123, 1500], 60.0)],
        # Neck from the neck joints to the head tilt axis.
        "neck_3_yaw_link": [("cyl", p("Neck_3_Yaw"), p("Head_Tilt"), 40.0)],
        # Head with the eyes (eyes at y = 223, z = 1667.5).
        "head_tilt_link": [("box", [0, 160, 1660], [220, 200, 200])],
    }
    for side, s, sx in SIDES:
        sh, el, ua, wr = (p("Shoulder 1 " + s), p("Elbow " + s), p("Underarm " + s),
                          p("Wrist 1 " + s))
        g["shoulder_1_%s_link" % side] = [("sphere", sh, 70.0)]
        g["upperarm_%s_link" % side] = [("cyl", sh, el, 50.0)]
        g["elbow_%s_link" % side] = [("sphere", el, 55.0)]
        g["underarm_%s_link" % side] = [("cyl", ua, wr, 45.0)]
        # Hand in the Simox hand frame: z out of the hand, fingers along +z at q = 0, palm facing
        # -x (fingers curl towards -x, the thumb sits at -x). The fingers lie on y in
        # [-59.5, 13.5] (left) and mirrored for the right hand.
        sy = 1.0 if side == "left" else -1.0
        g["hand_" + side] = [
            ("hbox", [-9, sy * -23, 52], [42, 96, 104], "palm"),
            ("hbox", [-9, sy * -23, 148], [26, 96, 88], "fingers"),  # four fingers, straight
            ("hbox", [-82, 0, 65.25], [104, 24, 24], "thumb"),       # opened towards -x
        ]
    return g


# ---------------------------------------------------------------- geometry helpers


def shapes_in_link(spec, link_pose_platform, hand_pose_platform=None):
    """Converts geometry_spec entries into (type, size, origin 4x4 in link frame)."""
    inv = inverse(link_pose_platform)
    out = []
    for entry in spec:
        kind = entry[0]
        if kind == "box":
            m = mat_mul(inv, trans(*entry[1]))
            out.append(("box", [v / 1000.0 for v in entry[2]], m))
        elif kind == "hbox":
            m = mat_mul(mat_mul(inv, hand_pose_platform), trans(*entry[1]))
            out.append(("box", [v / 1000.0 for v in entry[2]], m))
        elif kind == "sphere":
            m = mat_mul(inv, trans(*entry[1]))
            out.append(("sphere", [entry[2] / 1000.0], m))
        elif kind == "cyl":
            a, b, r = entry[1], entry[2], entry[3]
            d = [b[i] - a[i] for i in range(3)]
            length = math.sqrt(sum(v * v for v in d))
            z = [v / length for v in d]
            # Any rotation whose z is the segment direction.
            helper = [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0]
            x = [helper[1] * z[2] - helper[2] * z[1], helper[2] * z[0] - helper[0] * z[2],
                 helper[0] * z[1] - helper[1] * z[0]]
            nx = math.sqrt(sum(v * v for v in x))
            x = [v / nx for v in x]
            y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]]
            frame = identity()
            for i in range(3):
                frame[i][0], frame[i][1], frame[i][2] = x[i], y[i], z[i]
                frame[i][3] = 0.5 * (a[i] + b[i])
            out.append(("cylinder", [r / 1000.0, length / 1000.0], mat_mul(inv, frame)))
    # The transforms are in mm: convert the translations to metres.
    result = []
    for kind, size, m in out:
        mm = [row[:] for row in m]
        for i in range(3):
            mm[i][3] /= 1000.0
        result.append((kind, size, mm))
    return result


def volume(kind, size):
    if kind == "box":
        return size[0] * size[1] * size[2]
    if kind == "sphere":
        return 4.0 / 3.0 * math.pi * size[0] ** 3
    return math.pi * size[0] ** 2 * size[1]


def inertia_about_centre(kind, size, mass):
    if kind == "box":
        x, y, z = size
        return [mass / 12.0 * (y * y + z * z), mass / 12.0 * (x * x + z * z),
                mass / 12.0 * (x * x + y * y)]
    if kind == "sphere":
        i = 0.4 * mass * size[0] ** 2
        return [i, i, i]
    r, h = size
    ixx = mass / 12.0 * (3 * r * r + h * h)
    return [ixx, ixx, 0.5 * mass * r * r]


def link_inertial(shapes, mass):
    """Mass spread over the shapes by volume; returns (com, 3x3 inertia about com, link axes)."""
    if not shapes:
        shapes = [("sphere", [0.03], identity())]
    vols = [volume(k, s) for k, s, _ in shapes]
    total = sum(vols)
    masses = [mass * v / total for v in vols]
    com = [sum(masses[i] * shapes[i][2][j][3] for i in range(len(shapes))) / mass
           for j in range(3)]
    inertia = [[0.0] * 3 for _ in range(3)]
    for (kind, size, m), mi in zip(shapes, masses):
        diag = inertia_about_centre(kind, size, mi)
        r = [[m[i][j] for j in range(3)] for i in range(3)]
        d = [m[i][3] - com[i] for i in range(3)]
        dd = sum(v * v for v in d)
        for i in range(3):
            for j in range(3):
                rot = sum(r[i][k] * diag[k] * r[j][k] for k in range(3))
                inertia[i][j] += rot + mi * ((dd if i == j else 0.0) - d[i] * d[j])
    return com, inertia


# ---------------------------------------------------------------- oriented boxes (for --pairs)


def obb_of(kind, size, m):
    """Oriented bounding box (centre, axes as columns, half extents) of a shape, link frame."""
    if kind == "box":
        half = [0.5 * v for v in size]
    elif kind == "sphere":
        half = [size[0]] * 3
    else:
        half = [size[0], size[0], 0.5 * size[1]]
    return m, half


def obb_overlap(m1, h1, m2, h2):
    a = [[m1[i][k] for i in range(3)] for k in range(3)]  # axes
    b = [[m2[i][k] for i in range(3)] for k in range(3)]
    t = [m2[i][3] - m1[i][3] for i in range(3)]
    dot = lambda u, v: u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
    cross = lambda u, v: [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                          u[0] * v[1] - u[1] * v[0]]
    axes = a + b + [cross(u, v) for u in a for v in b]
    for ax in axes:
        n = dot(ax, ax)
        if n < 1e-12:
            continue
        ra = sum(h1[k] * abs(dot(a[k], ax)) for k in range(3))
        rb = sum(h2[k] * abs(dot(b[k], ax)) for k in range(3))
        if abs(dot(t, ax)) > ra + rb:
            return False
    return True


# ---------------------------------------------------------------- main


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    repo = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--simox", default=os.path.join(repo, "robots/armar3/simox"))
    ap.add_argument("--out", default=os.path.join(repo, "robots/armar3/armar3.urdf"))
    ap.add_argument("--eef-out", default=os.path.join(repo, "robots/armar3/armar3.eef.yaml"))
    ap.add_argument("--samples", type=int, default=20000,
                    help="random configurations for the 'never' collision pairs")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    nodes = {}
    load_simox(args.simox, "ArmarIII.xml", nodes)
    link_tree(nodes)

    # base_link = Platform x Rz(90 deg): x_base = y_simox, y_base = -x_simox.
    base_in_platform = rot_z(math.pi / 2)
    simox_of_link = {"base_link": "Platform"}
    pose0 = {"base_link": base_in_platform}  # link poses in the platform frame at q = 0
    for jname, sname in JOINTS:
        simox_of_link[jname + "_link"] = sname
        pose0[jname + "_link"] = pose_in_platform(nodes, sname, {})
    for lname, sname, _ in FIXED:
        simox_of_link[lname] = sname
        pose0[lname] = pose_in_platform(nodes, sname, {})
    link_of_simox = {v: k for k, v in simox_of_link.items()}

    def urdf_parent(sname):
        n = nodes[sname].parent
        while n not in link_of_simox:
            n = nodes[n].parent
        return link_of_simox[n]

    spec = geometry_spec(nodes)
    shapes = {}
    for link in pose0:
        hand = pose0[link] if link.startswith("hand_") else None
        shapes[link] = shapes_in_link(spec.get(link, []), pose0[link], hand)

    masses = {"base_link": nodes["Platform"].mass, "head_base": nodes["Head Base"].mass}
    for jname, sname in JOINTS:
        masses[jname + "_link"] = nodes[sname].mass or SMALL_MASS
    for side, letter, _ in SIDES:
        masses["hand_" + side] = subtree_mass(nodes, HAND_ROOT % letter)

    # ---- write the URDF
    out = []
    w = out.append
    w('<?xml version="1.0"?>')
    w("<!-- ARMAR-III for Ambidex. GENERATED by tools/armar3/generate_urdf.py from the Simox")
    w("     description in robots/armar3/simox/ (LGPL-2.1-or-later, see its README): do not edit")
    w("     by hand. REP-103 axes (base_link: x forward, y left, z up), metres, radians. Each")
    w("     link frame is the frame of its Simox node, so joint zeros and directions are Simox's;")
    w("     tcp_left / tcp_right are Simox's TCP L / TCP R (z = approach direction). Collision")
    w("     geometry: primitives enclosing each link; inertias from those primitives. -->")
    w('<robot name="armar3">')

    def write_link(name):
        w('  <link name="%s">' % name)
        m = masses.get(name)
        if m is not None:
            com, inertia = link_inertial(shapes[name], m)
            w("    <inertial>")
            w('      <origin xyz="%s" rpy="0 0 0"/>' % fmt(com))
            w('      <mass value="%s"/>' % fmt([m]))
            w('      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/>' % tuple(
                fmt([v]) for v in (inertia[0][0], inertia[0][1], inertia[0][2], inertia[1][1],
                                   inertia[1][2], inertia[2][2])))
            w("    </inertial>")
        names = [e[3] if e[0] == "hbox" else None for e in spec.get(name, [])]
        for (kind, size, mm), shape_name in zip(shapes[name], names):
            w('    <collision name="%s">' % shape_name if shape_name else "    <collision>")
            w('      <origin xyz="%s" rpy="%s"/>' % (fmt([mm[i][3] for i in range(3)]),
                                                      fmt(rpy_of(mm))))
            if kind == "box":
                w('      <geometry><box size="%s"/></geometry>' % fmt(size))
            elif kind == "sphere":
                w('      <geometry><sphere radius="%s"/></geometry>' % fmt(size))
            else:
                w('      <geometry><cylinder radius="%s" length="%s"/></geometry>'
                  % (fmt([size[0]]), fmt([size[1]])))
            w("    </collision>")
        w("  </link>")

    def origin_of(parent_link, sname):
        """Joint origin: parent link frame -> Simox node frame before its joint rotation."""
        parent_pose = pose0[parent_link]
        return mat_mul(inverse(parent_pose), pose_in_platform(nodes, sname, {}))

    write_link("base_link")
    order = []  # (kind, urdf name, child link, parent link, simox)
    for jname, sname in JOINTS:
        order.append(("joint", jname, jname + "_link", urdf_parent(sname), sname))
    for lname, sname, parent in FIXED:
        order.append(("fixed", lname + "_joint", lname, parent, sname))
    # Parents before children.
    done, sorted_order = {"base_link"}, []
    while order:
        for item in order:
            if item[3] in done:
                sorted_order.append(item)
                done.add(item[2])
                order.remove(item)
                break
        else:
            raise RuntimeError("unresolved parents: %s" % order)

    for kind, jname, child, parent, sname in sorted_order:
        write_link(child)
        o = origin_of(parent, sname)
        xyz = [o[i][3] / 1000.0 for i in range(3)]
        if kind == "fixed":
            w('  <joint name="%s" type="fixed">' % jname)
        else:
            w('  <joint name="%s" type="revolute">' % jname)
        w('    <parent link="%s"/>' % parent)
        w('    <child link="%s"/>' % child)
        w('    <origin xyz="%s" rpy="%s"/>' % (fmt(xyz), fmt(rpy_of(o))))
        if kind != "fixed":
            j = nodes[sname].joint
            w('    <axis xyz="%s"/>' % fmt(j["axis"]))
            w('    <limit lower="%s" upper="%s" velocity="1" effort="%s"/>'
              % (fmt([j["lo"]]), fmt([j["hi"]]), EFFORT[jname]))
        w("  </joint>")
    w("</robot>")
    with open(args.out, "w") as f:
        f.write("\n".join(out) + "\n")
    print("wrote %s" % args.out, file=sys.stderr)

    lines = print_pairs(nodes, sorted_order, shapes, simox_of_link, args)
    write_eef(args.eef_out, lines, args.samples)
    print("wrote %s" % args.eef_out, file=sys.stderr)


EEF_HEADER = """\
# End effectors of ARMAR-III. GENERATED by tools/armar3/generate_urdf.py (--samples %d): the
# disabled pairs come from the collision primitives of armar3.urdf.
#
# Format (robot-agnostic; read by framework/robotics/model/end_effector_set.hpp, like an SRDF):
#   robot: NAME                  optional; must equal the URDF's <robot name> when given
#   end_effectors:               a map: end-effector name -> its definition
#     NAME:
#       chain: [J1, ..., Jn]     the movable joints from the chain's root to the hand, in order
#                                (they must lie on the URDF path from the first one to `tcp`)
#       prefix_joints: [...]     optional; joints a planner may put in front of `chain` (here the
#                                hip); prefix_joints + chain must again be such a path
#       tcp: LINK                the tool centre point (z out of the hand = approach direction)
#       hand_links: [...]        the links of the hand: the links below the last chain joint's
#                                child link; they may touch the grasped object unless
#                                contact_shapes is given
#       contact_shapes: {LINK: [NAME, ...], ...}
#                                optional; the hand's contact geometry (fingers, thumb): URDF
#                                <collision name="NAME"> elements of hand links. When given, only
#                                these shapes may touch the grasped object; every other shape of
#                                the hand (the palm) and of the wrist must keep clear of it, so
#                                planning refuses a grasp that puts the palm into the object.
#                                Without it every shape of the hand links may touch.
#       marker: {link: L, offset: [x, y, z]}
#                                optional; the visual marker the head tracks (paper V-E), a point
#                                in a hand link's frame [m]
#   platform:                    optional; the holonomic base (MoveIt's planar virtual joint,
#                                framework/robotics/model/planar_base.hpp): joints x, y [m] and
#                                yaw [rad] above the root link, moving it in parent_frame
#     parent_frame: F
#     x: {joint: J, lower: L, upper: U, velocity: V}   (the same for y and yaw)
#   disabled_collisions:         link pairs that are never checked against each other
#     - {link1: A, link2: B, reason: R}
#                                R: adjacent (joined by a joint, also through links without
#                                geometry), default (overlap at q = 0), never (cannot touch),
#                                user (any other reason)
"""


# The hand's contact geometry (names of geometry_spec's hand boxes): the fingers and the thumb
# close on the object; the palm box stays clear of it.
HAND_CONTACT = ["fingers", "thumb"]

# The palm box is mirrored between the hands (y of its centre is -0.023 left, +0.023 right).
MARKER_OFFSET = {"left": "[0.0, -0.023, 0.06]", "right": "[0.0, 0.023, 0.06]"}


# The platform of ArmarIII_withPlatformJoints.xml: X_Platform 5 m and Y_Platform 10 m of travel
# (there from a room's corner; here centred on the start pose, odom's origin), Yaw_Platform
# +-360 deg at 1 rad/s. Simox gives no translational velocity: 1 m/s, the platform's top speed.
PLATFORM = [
    "platform:",
    "  parent_frame: odom",
    "  x: {joint: platform_x, lower: -2.5, upper: 2.5, velocity: 1.0}",
    "  y: {joint: platform_y, lower: -5.0, upper: 5.0, velocity: 1.0}",
    "  yaw: {joint: platform_yaw, lower: -6.283185307179586, upper: 6.283185307179586, "
    "velocity: 1.0}",
]


def write_eef(path, pair_lines, samples):
    out = [EEF_HEADER % samples, "robot: armar3"] + PLATFORM + ["end_effectors:"]
    for side, _, _ in SIDES:
        chain = ", ".join(j % side for j in ("shoulder_1_%s", "shoulder_2_%s", "upperarm_%s",
                                             "elbow_%s", "underarm_%s", "wrist_1_%s",
                                             "wrist_2_%s"))
        out += ["  %s:" % side,
                "    chain: [%s]" % chain,
                "    prefix_joints: [hip_pitch, hip_roll, hip_yaw]",
                "    tcp: tcp_%s" % side,
                "    hand_links: [hand_%s, tcp_%s]" % (side, side),
                "    contact_shapes: {hand_%s: [%s]}" % (side, ", ".join(HAND_CONTACT)),
                # On the back of the palm box, where the head's cameras see it during a grasp.
                "    marker: {link: hand_%s, offset: %s}" % (side, MARKER_OFFSET[side])]
    out.append("disabled_collisions:")
    out += pair_lines
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def print_pairs(nodes, sorted_order, shapes, simox_of_link, args):
    parent_of = {child: parent for _, _, child, parent, _ in sorted_order}
    links = ["base_link"] + [item[2] for item in sorted_order]
    geo = [l for l in links if shapes[l]]

    def nearest_geo_ancestor(link):
        p = parent_of.get(link)
        while p is not None and not shapes[p]:
            p = parent_of.get(p)
        return p

    adjacent = set()
    for l in geo:
        p = nearest_geo_ancestor(l)
        if p is not None:
            adjacent.add(tuple(sorted((l, p))))
    joints = [(jn, sn) for kind, jn, _, _, sn in sorted_order if kind == "joint"]
    rng = random.Random(args.seed)

    def link_poses(q):
        return {l: pose_in_platform(nodes, simox_of_link[l], q) if l != "base_link" else
                identity() for l in geo}

    def obbs(poses):
        out = {}
        for l in geo:
            lst = []
            for kind, size, m in shapes[l]:
                mm = [row[:] for row in m]
                for i in range(3):
                    mm[i][3] *= 1000.0
                c, h = obb_of(kind, [v * 1000.0 for v in size], mat_mul(poses[l], mm))
                lst.append((c, h))
            out[l] = lst
        return out

    def colliding(boxes, a, b):
        return any(obb_overlap(m1, h1, m2, h2) for m1, h1 in boxes[a] for m2, h2 in boxes[b])

    pairs = [(a, b) for i, a in enumerate(geo) for b in geo[i + 1:]
             if tuple(sorted((a, b))) not in adjacent]
    boxes0 = obbs(link_poses({}))
    default = {p for p in pairs if colliding(boxes0, *p)}
    ever = set()
    for _ in range(args.samples):
        q = {sn: rng.uniform(nodes[sn].joint["lo"], nodes[sn].joint["hi"]) for _, sn in joints}
        boxes = obbs(link_poses(q))
        for p in pairs:
            if p not in ever and p not in default and colliding(boxes, *p):
                ever.add(p)
    side = lambda l: "left" if l.endswith("left") or "_left_" in l else (
        "right" if l.endswith("right") or "_right_" in l else None)

    def may_touch(a, b):
        # Sampling misses rare contacts: the hands and the two arms are never excluded by it
        # (bimanual work brings them together).
        if a.startswith("hand_") or b.startswith("hand_"):
            return True
        return side(a) is not None and side(b) is not None and side(a) != side(b)

    lines = []
    for a, b in sorted(adjacent):
        lines.append("  - {link1: %s, link2: %s, reason: adjacent}" % (a, b))
    for a, b in sorted(default):
        lines.append("  - {link1: %s, link2: %s, reason: default}" % (a, b))
    never = [(a, b) for a, b in pairs
             if (a, b) not in ever and (a, b) not in default and not may_touch(a, b)]
    for a, b in never:
        lines.append("  - {link1: %s, link2: %s, reason: never}" % (a, b))
    enabled = len(pairs) - len(default) - len(never)
    print("pairs: %d adjacent, %d default, %d never, %d checked (%d samples)"
          % (len(adjacent), len(default), len(never), enabled, args.samples), file=sys.stderr)
    return lines


if __name__ == "__main__":
    main()
