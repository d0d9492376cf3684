#!/usr/bin/python3
"""Generate the URDF models of SimSpark's Nao (rcssserver3d 0.7.3, robot types 0..4).

One parametric description -> models/nao_type0.urdf .. nao_type4.urdf and
models/nao_joint_map.csv. All numbers follow /work/shared/reference/nao_simspark.md
(sections 0.1, 1.1-1.6, 1.9, 1.10).

Usage:
  gen_nao_urdf.py --out DIR      write all generated files into DIR
  gen_nao_urdf.py --check DIR    exit 1 (listing them) if files in DIR differ from the output
  gen_nao_urdf.py --selftest     verify masses, heights and CoM of the generated models

Python 3 standard library only; the output is deterministic (fixed float formatting).
"""

import argparse
import math
import os
import sys
import xml.etree.ElementTree as ET

# --------------------------------------------------------------------------------------------
# Parameters (reference §1.2-§1.5). Positions are in the SimSpark model frame
# (x right, y forward, z up), right side (LR = +1); the left side is mirrored (x negated).
# --------------------------------------------------------------------------------------------

ROBOT_TYPES = {
    # Hip1RelTorso_X, Hip1RelTorso_Z, ThighRelHip2_Z, AnkleRelShank_Z, ElbowRelUpperArm_Y,
    # lj5 / lj6 max speed (rad/s), toe length (None: no toe)
    0: dict(hip_x=0.055, hip_z=-0.115, thigh_z=-0.04, ankle_z=-0.055, elbow_y=0.07,
            lj5_speed=6.1395, lj6_speed=6.1395, toe=None),
    1: dict(hip_x=0.055, hip_z=-0.115, thigh_z=-0.05832, ankle_z=-0.07332, elbow_y=0.10664,
            lj5_speed=6.1395, lj6_speed=6.1395, toe=None),
    2: dict(hip_x=0.055, hip_z=-0.115, thigh_z=-0.04, ankle_z=-0.055, elbow_y=0.07,
            lj5_speed=8.80667, lj6_speed=3.47234, toe=None),
    3: dict(hip_x=0.072954143, hip_z=-0.115, thigh_z=-0.067868424, ankle_z=-0.082868424,
            elbow_y=0.125736848, lj5_speed=6.1395, lj6_speed=6.1395, toe=None),
    4: dict(hip_x=0.055, hip_z=-0.115, thigh_z=-0.04, ankle_z=-0.055, elbow_y=0.07,
            lj5_speed=6.1395, lj6_speed=6.1395, toe=0.035517656),
}

MAX_SPEED = 6.1395      # rad/s, every joint unless the type table says otherwise (§1.3, §1.7)
MAX_EFFORT = 10.0       # N m, dParamFMax (§1.7)
FOOT_MASS = 0.2         # kg, foot (+ toe in type 4)
FOOT_SIZE_Y = 0.16      # m, SimSpark foot length (model y)
MASS_ONLY_RADIUS = 0.01  # m, sphere used for the mass of collider-less bodies

# Materials per body part (visual only).
MATERIALS = [
    ("nao_torso", "0.85 0.85 0.85 1"),
    ("nao_head", "0.95 0.95 0.95 1"),
    ("nao_neck", "0.3 0.3 0.3 1"),
    ("nao_arm", "0.2 0.4 0.8 1"),
    ("nao_leg", "0.8 0.5 0.2 1"),
    ("nao_foot", "0.2 0.6 0.3 1"),
]

# Joint table (§1.3, §1.10): (urdf joint, perceptor suffix, effector suffix, side-specific
# SimSpark limits in degrees, SimSpark axis (model frame), real-Nao axis (ROS frame)).
# Real-Nao axes in ROS: sign = +1 when the mapped SimSpark axis equals it, -1 when opposite.


def fmt(x):
    """Fixed float formatting for geometry and inertia."""
    if x == 0.0:
        x = 0.0  # no "-0"
    s = "%.10g" % x
    return "0" if s in ("-0", "0") else s


def fmt_full(x):
    """Full-precision formatting for joint limits (round-trips the double)."""
    if x == 0.0:
        x = 0.0
    return "%.17g" % x


def vec(v, f=fmt):
    return " ".join(f(c) for c in v)


def ss_to_ros(v):
    """SimSpark model frame -> ROS frame: x_ros = y_ss, y_ros = -x_ss, z_ros = z_ss."""
    x, y, z = v
    return (y, -x, z)


def add(a, b):
    return tuple(p + q for p, q in zip(a, b))


def sub(a, b):
    return tuple(p - q for p, q in zip(a, b))


def neg(a):
    return tuple(-p for p in a)


# --------------------------------------------------------------------------------------------
# Inertia of ODE primitives with a given total mass (ODE mass.cpp)
# --------------------------------------------------------------------------------------------

def box_inertia(m, lx, ly, lz):
    """dMassSetBoxTotal."""
    return (m / 12.0 * (ly * ly + lz * lz), m / 12.0 * (lx * lx + lz * lz),
            m / 12.0 * (lx * lx + ly * ly))


def sphere_inertia(m, r):
    """dMassSetSphereTotal."""
    i = 0.4 * m * r * r
    return (i, i, i)


def capsule_inertia(m, r, length):
    """dMassSetCapsuleTotal along z: radius r, cylinder length `length`."""
    m1 = math.pi * r * r * length          # cylinder (density 1)
    m2 = 4.0 / 3.0 * math.pi * r * r * r   # the two hemispheres
    ia = m1 * (0.25 * r * r + length * length / 12.0) + \
        m2 * (0.4 * r * r + 0.375 * r * length + 0.25 * length * length)
    ib = (0.5 * m1 + 0.4 * m2) * r * r
    scale = m / (m1 + m2)
    return (ia * scale, ia * scale, ib * scale)


# --------------------------------------------------------------------------------------------
# Model construction
# --------------------------------------------------------------------------------------------

class Body:
    def __init__(self, name, parent, centre_ss, mass, shape, size_ros, collider, material):
        self.name = name
        self.parent = parent          # parent body name (None for the torso)
        self.centre_ss = centre_ss    # body centre, torso frame, SimSpark axes
        self.mass = mass
        self.shape = shape            # "box" (size_ros = (lx, ly, lz) ROS), "sphere" (r,), "capsule" (r, L)
        self.size = size_ros
        self.collider = collider
        self.material = material
        self.anchor_ss = centre_ss    # joint anchor (link frame origin); torso: its centre
        self.joint = None             # Joint leading to this body


class Joint:
    def __init__(self, name, perceptor, effector, axis_ros, sign, lo_deg, hi_deg, speed):
        self.name = name
        self.perceptor = perceptor
        self.effector = effector
        self.axis_ros = axis_ros      # real-Nao convention axis in ROS frame
        self.sign = sign              # q_urdf = sign * q_simspark
        self.lo_deg = lo_deg          # SimSpark limits (degrees)
        self.hi_deg = hi_deg
        self.speed = speed


def mapped_sign(axis_ss, axis_ros):
    m = ss_to_ros(axis_ss)
    d = sum(p * q for p, q in zip(m, axis_ros))
    if abs(abs(d) - 1.0) > 1e-9:
        raise ValueError("axis mismatch %r vs %r" % (axis_ss, axis_ros))
    return 1 if d > 0 else -1


S2 = 0.7071067812  # 1/sqrt(2), as written in the rsg files


def build(robot_type):
    """Return (bodies in chain order, dict name -> Body) for one robot type."""
    p = ROBOT_TYPES[robot_type]
    toe_len = p["toe"]
    bodies = []

    def body(*a, **k):
        b = Body(*a, **k)
        bodies.append(b)
        return b

    def joint(b, anchor_ss, name, perc, eff, axis_ss, axis_ros, lo, hi, speed=MAX_SPEED):
        b.anchor_ss = anchor_ss
        b.joint = Joint(name, perc, eff, axis_ros, mapped_sign(axis_ss, axis_ros), lo, hi, speed)

    # Torso, neck, head (§1.2, §1.3)
    body("torso", None, (0.0, 0.0, 0.0), 1.2171, "box", (0.10, 0.10, 0.18), True, "nao_torso")
    neck = body("neck", "torso", (0.0, 0.0, 0.09), 0.050, "capsule", (0.015, 0.08), True,
                "nao_neck")
    joint(neck, neck.centre_ss, "HeadYaw", "hj1", "he1", (0, 0, 1), (0, 0, 1), -120, 120)
    head = body("head", "neck", add(neck.centre_ss, (0, 0, 0.065)), 0.350, "sphere", (0.065,),
                True, "nao_head")
    joint(head, add(head.centre_ss, (0, 0, -0.005)), "HeadPitch", "hj2", "he2",
          (1, 0, 0), (0, 1, 0), -45, 45)

    for side in ("l", "r"):
        lr = 1.0 if side == "r" else -1.0
        S = side.upper()

        def mirror(lo_r, hi_r):
            # limits of the right side given; left side mirrored (§1.3)
            return (lo_r, hi_r) if side == "r" else (-hi_r, -lo_r)

        # Arm (§1.2, §1.3)
        sh = body(side + "shoulder", "torso", (lr * 0.098, 0.0, 0.075), 0.070, "sphere",
                  (MASS_ONLY_RADIUS,), False, "nao_arm")
        joint(sh, sh.centre_ss, S + "ShoulderPitch", side + "aj1", side + "ae1",
              (1, 0, 0), (0, 1, 0), -120, 120)
        ua = body(side + "upperarm", sh.name, add(sh.centre_ss, (lr * 0.01, 0.02, 0.0)), 0.150,
                  "box", (0.08, 0.07, 0.06), True, "nao_arm")
        joint(ua, add(ua.centre_ss, (-lr * 0.01, -0.02, 0.0)), S + "ShoulderRoll",
              side + "aj2", side + "ae2", (0, 0, 1), (0, 0, 1), *mirror(-95, 1))
        el = body(side + "elbow", ua.name, add(ua.centre_ss, (-lr * 0.01, p["elbow_y"], 0.009)),
                  0.035, "sphere", (MASS_ONLY_RADIUS,), False, "nao_arm")
        joint(el, el.centre_ss, S + "ElbowYaw", side + "aj3", side + "ae3",
              (0, 1, 0), (1, 0, 0), -120, 120)
        la = body(side + "lowerarm", el.name, add(el.centre_ss, (0.0, 0.05, 0.0)), 0.200, "box",
                  (0.11, 0.05, 0.05), True, "nao_arm")
        joint(la, add(la.centre_ss, (0.0, -0.05, 0.0)), S + "ElbowRoll", side + "aj4",
              side + "ae4", (0, 0, 1), (0, 0, 1), *mirror(-1, 90))

    for side in ("l", "r"):
        lr = 1.0 if side == "r" else -1.0
        S = side.upper()

        def mirror(lo_r, hi_r):
            return (lo_r, hi_r) if side == "r" else (-hi_r, -lo_r)

        # Leg (§1.2-§1.5)
        h1 = body(side + "hip1", "torso", (lr * p["hip_x"], -0.01, p["hip_z"]), 0.090, "sphere",
                  (MASS_ONLY_RADIUS,), False, "nao_leg")
        joint(h1, h1.centre_ss, S + "HipYawPitch", side + "lj1", side + "le1",
              (-S2, 0, lr * S2), (0, S2, lr * S2), -90, 1)
        h2 = body(side + "hip2", h1.name, h1.centre_ss, 0.125, "sphere", (MASS_ONLY_RADIUS,),
                  False, "nao_leg")
        joint(h2, h2.centre_ss, S + "HipRoll", side + "lj2", side + "le2",
              (0, 1, 0), (1, 0, 0), *mirror(-45, 25))
        th = body(side + "thigh", h2.name, add(h2.centre_ss, (0.0, 0.01, p["thigh_z"])), 0.275,
                  "box", (0.07, 0.07, 0.14), True, "nao_leg")
        joint(th, add(th.centre_ss, (0.0, -0.01, -p["thigh_z"])), S + "HipPitch", side + "lj3",
              side + "le3", (1, 0, 0), (0, 1, 0), -25, 100)
        sk = body(side + "shank", th.name, add(th.centre_ss, (0.0, 0.005, -0.125)), 0.225, "box",
                  (0.07, 0.08, 0.11), True, "nao_leg")
        joint(sk, add(sk.centre_ss, (0.0, -0.01, 0.045)), S + "KneePitch", side + "lj4",
              side + "le4", (1, 0, 0), (0, 1, 0), -130, 1)
        an = body(side + "ankle", sk.name, add(sk.centre_ss, (0.0, -0.01, p["ankle_z"])), 0.125,
                  "sphere", (MASS_ONLY_RADIUS,), False, "nao_leg")
        joint(an, an.centre_ss, S + "AnklePitch", side + "lj5", side + "le5",
              (1, 0, 0), (0, 1, 0), -45, 75, p["lj5_speed"])
        if toe_len is None:
            foot_y, foot_mass, foot_off = FOOT_SIZE_Y, FOOT_MASS, 0.03
        else:
            foot_y = FOOT_SIZE_Y - toe_len
            foot_mass = (1.0 - toe_len / FOOT_SIZE_Y * 0.5) * FOOT_MASS
            foot_off = foot_y / 2.0 - 0.05
        ft = body(side + "foot", an.name, add(an.centre_ss, (0.0, foot_off, -0.04)), foot_mass,
                  "box", (foot_y, 0.08, 0.02), True, "nao_foot")
        joint(ft, add(ft.centre_ss, (0.0, -0.03, 0.035)), S + "AnkleRoll", side + "lj6",
              side + "le6", (0, 1, 0), (1, 0, 0), *mirror(-25, 45), speed=p["lj6_speed"])
        if toe_len is not None:
            to = body(side + "toe", ft.name, add(ft.centre_ss, (0.0, 0.08, -0.005)),
                      FOOT_MASS - foot_mass, "box", (toe_len, 0.08, 0.01), True, "nao_foot")
            # ToePitch: real-Nao pitch convention (axis +y, positive = toe flexes down),
            # i.e. the opposite of SimSpark's sense (SimSpark positive = toe up).
            joint(to, add(to.centre_ss, (0.0, -0.5 * toe_len, -0.005)), S + "ToePitch",
                  side + "lj7", side + "le7", (1, 0, 0), (0, 1, 0), -1, 70)

    by_name = {b.name: b for b in bodies}
    return bodies, by_name


def body_inertia(b):
    if b.shape == "box":
        return box_inertia(b.mass, *b.size)
    if b.shape == "sphere":
        return sphere_inertia(b.mass, b.size[0])
    return capsule_inertia(b.mass, *b.size)


def geometry_xml(b):
    if b.shape == "box":
        return '<box size="%s"/>' % vec(b.size)
    if b.shape == "sphere":
        return '<sphere radius="%s"/>' % fmt(b.size[0])
    # urdfdom has no capsule: a cylinder named "capsule" (radius, cylinder length)
    return '<cylinder radius="%s" length="%s"/>' % (fmt(b.size[0]), fmt(b.size[1]))


def urdf_limits(j):
    """URDF limits in radians, in the real-Nao sign: [-hi, -lo] when sign = -1."""
    lo = j.lo_deg * math.pi / 180.0
    hi = j.hi_deg * math.pi / 180.0
    return (lo, hi) if j.sign > 0 else (-hi, -lo)


def gen_urdf(robot_type):
    bodies, by_name = build(robot_type)
    out = []
    w = out.append
    w('<?xml version="1.0"?>')
    w('<!-- generated by tools/scripts/gen_nao_urdf.py: do not edit -->')
    w('<!-- SimSpark (rcssserver3d 0.7.3) Nao, robot type %d. ROS frame (x forward, y left, '
      'z up); link frame = joint anchor, torso frame = torso box centre. Collision named '
      '"capsule" = ODE capsule (cylinder radius, cylinder length). -->' % robot_type)
    w('<robot name="nao_simspark_type%d">' % robot_type)
    for name, rgba in MATERIALS:
        w('  <material name="%s"><color rgba="%s"/></material>' % (name, rgba))
    for b in bodies:
        centre = ss_to_ros(sub(b.centre_ss, b.anchor_ss))
        ixx, iyy, izz = body_inertia(b)
        w('  <link name="%s">' % b.name)
        w('    <inertial>')
        w('      <origin xyz="%s" rpy="0 0 0"/>' % vec(centre))
        w('      <mass value="%s"/>' % fmt(b.mass))
        w('      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>'
          % (fmt(ixx), fmt(iyy), fmt(izz)))
        w('    </inertial>')
        if b.collider:
            gname = "capsule" if b.shape == "capsule" else b.name
            w('    <visual name="%s">' % gname)
            w('      <origin xyz="%s" rpy="0 0 0"/>' % vec(centre))
            w('      <geometry>%s</geometry>' % geometry_xml(b))
            w('      <material name="%s"/>' % b.material)
            w('    </visual>')
            w('    <collision name="%s">' % gname)
            w('      <origin xyz="%s" rpy="0 0 0"/>' % vec(centre))
            w('      <geometry>%s</geometry>' % geometry_xml(b))
            w('    </collision>')
        w('  </link>')
    for b in bodies:
        j = b.joint
        if j is None:
            continue
        parent = by_name[b.parent]
        origin = ss_to_ros(sub(b.anchor_ss, parent.anchor_ss))
        lo, hi = urdf_limits(j)
        w('  <joint name="%s" type="revolute">' % j.name)
        w('    <!-- SimSpark %s / %s, sign %+d, SimSpark range %s..%s deg -->'
          % (j.perceptor, j.effector, j.sign, fmt(j.lo_deg), fmt(j.hi_deg)))
        w('    <parent link="%s"/>' % parent.name)
        w('    <child link="%s"/>' % b.name)
        w('    <origin xyz="%s" rpy="0 0 0"/>' % vec(origin))
        w('    <axis xyz="%s"/>' % vec(j.axis_ros))
        w('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>'
          % (fmt_full(lo), fmt_full(hi), fmt(MAX_EFFORT), fmt(j.speed)))
        w('  </joint>')
    w('</robot>')
    return "\n".join(out) + "\n"


def gen_joint_map():
    """One row per joint of the type-4 superset (toe rows lle7/rle7 exist in type 4 only)."""
    bodies, _ = build(4)
    rows = ["joint,effector,perceptor,sign,lower_deg_simspark,upper_deg_simspark"]
    for b in bodies:
        j = b.joint
        if j is None:
            continue
        rows.append("%s,%s,%s,%d,%s,%s" % (j.name, j.effector, j.perceptor, j.sign,
                                           fmt(j.lo_deg), fmt(j.hi_deg)))
    return "\n".join(rows) + "\n"


def generate_all():
    files = {}
    for t in sorted(ROBOT_TYPES):
        files["nao_type%d.urdf" % t] = gen_urdf(t)
    files["nao_joint_map.csv"] = gen_joint_map()
    return files


# --------------------------------------------------------------------------------------------
# Self-test: parse the generated URDF text and check the reference numbers (§1.1, §1.4, §1.5)
# --------------------------------------------------------------------------------------------

def parse_xyz(s):
    return tuple(float(c) for c in s.split())


def zero_pose(urdf_text):
    """Return links {name: (frame position in torso frame, mass, com, collision elems)}, joints."""
    root = ET.fromstring(urdf_text)
    joints = {}
    parent_of = {}
    for j in root.findall("joint"):
        parent = j.find("parent").get("link")
        child = j.find("child").get("link")
        joints[j.get("name")] = j
        parent_of[child] = (parent, parse_xyz(j.find("origin").get("xyz")))
    frames = {}

    def frame(name):
        if name not in frames:
            if name not in parent_of:
                frames[name] = (0.0, 0.0, 0.0)
            else:
                par, org = parent_of[name]
                frames[name] = add(frame(par), org)
        return frames[name]

    links = {}
    for link in root.findall("link"):
        name = link.get("name")
        inert = link.find("inertial")
        links[name] = dict(
            frame=frame(name),
            mass=float(inert.find("mass").get("value")),
            com=add(frame(name), parse_xyz(inert.find("origin").get("xyz"))),
            collisions=link.findall("collision"))
    return root, links, joints


def selftest():
    failures = []
    report = []

    def check(cond, msg):
        if not cond:
            failures.append(msg)

    def near(a, b, tol):
        return abs(a - b) <= tol

    expect_com = {0: (0.0163, 0.0, -0.0788), 1: (0.0200, 0.0, -0.0880),
                  2: (0.0163, 0.0, -0.0788), 3: (0.0220, 0.0, -0.0928),
                  4: (0.0155, 0.0, -0.0789)}
    # torso centre, hip joint and knee above the sole (§1.4; type 3 given to 5 decimals there)
    expect_heights = {0: (0.385, 0.270, 0.150), 1: (0.42164, 0.30664, 0.16832),
                      2: (0.385, 0.270, 0.150), 3: (0.44074, 0.32574, 0.177868),
                      4: (0.385, 0.270, 0.150)}
    no_collider = ("shoulder", "elbow", "hip1", "hip2", "ankle")

    files = generate_all()
    for t in sorted(ROBOT_TYPES):
        text = files["nao_type%d.urdf" % t]
        root, links, joints = zero_pose(text)
        nl, nj = (25, 24) if t == 4 else (23, 22)
        check(root.get("name") == "nao_simspark_type%d" % t, "type %d: robot name" % t)
        check(len(links) == nl, "type %d: %d links (want %d)" % (t, len(links), nl))
        check(len(joints) == nj, "type %d: %d joints (want %d)" % (t, len(joints), nj))
        check(all(j.get("type") == "revolute" for j in joints.values()),
              "type %d: non-revolute joint" % t)
        mass = sum(l["mass"] for l in links.values())
        com = tuple(sum(l["mass"] * l["com"][i] for l in links.values()) / mass
                    for i in range(3))
        check(near(mass, 4.6071, 1e-9), "type %d: total mass %.6f" % (t, mass))
        check(all(near(c, e, 1e-4) for c, e in zip(com, expect_com[t])),
              "type %d: COM (%.5f, %.5f, %.5f) != %r" % (t, com[0], com[1], com[2],
                                                        expect_com[t]))
        for side in ("l", "r"):
            foot = links[side + "foot"]
            sole = foot["com"][2] - 0.01
            hip = links[side + "hip1"]["frame"][2] - sole
            knee = links[side + "shank"]["frame"][2] - sole
            apitch = links[side + "ankle"]["frame"][2] - sole
            aroll = links[side + "foot"]["frame"][2] - sole
            th, hh, kh = expect_heights[t]
            check(near(-sole, th, 5e-6), "type %d %s: sole %.6f below torso" % (t, side, -sole))
            check(near(hip, hh, 5e-6), "type %d %s: hip %.6f above sole" % (t, side, hip))
            check(near(knee, kh, 5e-6), "type %d %s: knee %.6f above sole" % (t, side, knee))
            check(near(aroll, 0.045, 1e-9), "type %d %s: ankle roll %.6f" % (t, side, aroll))
            check(near(apitch, 0.050, 1e-9), "type %d %s: ankle pitch %.6f" % (t, side, apitch))
            # footprint (§1.5): x from -0.055 to +0.105 in the torso frame for every type
            back = foot["com"][0] - float(
                foot["collisions"][0].find("geometry/box").get("size").split()[0]) / 2
            front_link = links[side + "toe"] if t == 4 else foot
            front = front_link["com"][0] + float(
                front_link["collisions"][0].find("geometry/box").get("size").split()[0]) / 2
            check(near(back, -0.055, 1e-9) and near(front, 0.105, 1e-9),
                  "type %d %s: footprint %.6f..%.6f" % (t, side, back, front))
            if t == 4:
                toe = links[side + "toe"]
                check(near(toe["com"][2] - 0.005, sole, 1e-9), "type 4 %s: toe sole" % side)
            for part in no_collider:
                check(not links[side + part]["collisions"],
                      "type %d: %s%s has a collision" % (t, side, part))
            if side == "l":
                hip_l, hip_r = links["lhip1"]["frame"], links["rhip1"]["frame"]
                check(near(hip_l[1], -hip_r[1], 1e-12) and near(hip_l[0], hip_r[0], 1e-12),
                      "type %d: hips not mirrored" % t)
        com = tuple(round(c, 6) + 0.0 for c in com)
        report.append("type %d: links %d joints %d mass %.4f kg COM (%.5f, %.5f, %.5f) "
                      "sole %.4f below torso, hip %.4f knee %.4f ankle pitch %.4f "
                      "ankle roll %.4f above sole"
                      % (t, len(links), len(joints), mass, com[0], com[1], com[2], -sole,
                         hip, knee, apitch, aroll))

    # Inertia of the primitives against §1.2 (SimSpark axes there; ROS swaps x and y)
    bodies, by_name = build(0)
    inert = {b: body_inertia(by_name[b]) for b in by_name}
    ref = {"torso": (4.300e-3, 4.300e-3, 2.029e-3), "neck": (4.498e-5, 4.498e-5, 5.40e-6),
           "head": (5.915e-4,) * 3, "rupperarm": (1.0625e-4, 1.250e-4, 1.4125e-4),
           "rlowerarm": (8.333e-5, 2.433e-4, 2.433e-4), "rthigh": (5.615e-4, 5.615e-4, 2.246e-4),
           "rshank": (3.469e-4, 3.1875e-4, 2.119e-4), "rfoot": (1.133e-4, 4.333e-4, 5.333e-4),
           "rhip2": (5.0e-6,) * 3}
    for name, val in sorted(ref.items()):
        for got, want in zip(inert[name], val):
            check(abs(got - want) <= 1e-3 * want + 1e-9,
                  "inertia %s %.6g vs %.6g" % (name, got, want))

    # Joint map: signs and the knee example of the brief
    m = {r.split(",")[0]: r.split(",") for r in gen_joint_map().splitlines()[1:]}
    check(len(m) == 24, "joint map rows %d" % len(m))
    for n in ("HeadPitch", "LShoulderPitch", "RHipPitch", "LKneePitch", "RAnklePitch"):
        check(m[n][3] == "-1", "sign of %s" % n)
    root, _, joints = zero_pose(files["nao_type0.urdf"])
    lim = joints["LKneePitch"].find("limit")
    check(near(float(lim.get("lower")), -math.pi / 180, 1e-15) and
          near(float(lim.get("upper")), 130 * math.pi / 180, 1e-15), "knee limits")
    _, _, joints2 = zero_pose(files["nao_type2.urdf"])
    check(joints2["LAnklePitch"].find("limit").get("velocity") == "8.80667" and
          joints2["RAnkleRoll"].find("limit").get("velocity") == "3.47234", "type 2 speeds")

    for line in report:
        print(line)
    if failures:
        for f in failures:
            print("FAIL: " + f)
        return 1
    print("selftest OK")
    return 0


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--out", metavar="DIR", help="write the generated files into DIR")
    g.add_argument("--check", metavar="DIR", help="exit 1 if files in DIR differ")
    g.add_argument("--selftest", action="store_true", help="verify the reference numbers")
    args = ap.parse_args(argv)
    if args.selftest:
        return selftest()
    files = generate_all()
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        for name in sorted(files):
            with open(os.path.join(args.out, name), "w", encoding="utf-8", newline="\n") as f:
                f.write(files[name])
        return 0
    stale = []
    for name in sorted(files):
        path = os.path.join(args.check, name)
        try:
            with open(path, "r", encoding="utf-8", newline="") as f:
                same = f.read() == files[name]
        except OSError:
            same = False
        if not same:
            stale.append(path)
    if stale:
        print("out of date (regenerate with tools/scripts/gen_nao_urdf.py --out %s):" % args.check)
        for p in stale:
            print("  " + p)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
