#!/usr/bin/env python3
"""Generate the two EBBA robot models (URDF + robot.yaml + README) and check them.

    python3 tools/gen_robots.py            # write resources/robots/** and run all checks
    python3 tools/gen_robots.py --check    # only check that the committed files are up to date
                                           # and valid (no file is written)

Python 3 standard library only. The generated files are committed, so the C++ build never
needs Python; rerun this script after changing a parameter below and commit its output.

What the script does for each robot:
  * builds the kinematic tree (body + legs) from the parameters below; every link's inertia
    tensor is computed from its collision shape with the link's mass, its COM is the shape's
    centre (mid-segment for the leg segments);
  * solves the stand pose with the leg's planar inverse kinematics so that every foot sphere
    touches the ground plane z = -stand_height (body frame) at the chosen horizontal position,
    and verifies it with forward kinematics (< 1 mm);
  * computes the static joint torques of the stand pose (weight shared equally by the stance
    feet, tau = J^T f with f the force the foot pushes onto the ground) and checks that they
    stay below 40 % of the effort limit;
  * re-reads the written URDF (xml.etree) and checks total mass, positive definite inertia
    tensors obeying the triangle inequality, allowed shapes, limits, and the robot.yaml legs;
  * runs `check_urdf` (Debian package liburdfdom-tools) when it is installed.

Frames: body frame x forward, y left, z up, origin at the centre of the body box.
"""

import argparse
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

G = 9.81
ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
OUT_DIR = os.path.join(ROOT, "resources", "robots")
TORQUE_RATIO_LIMIT = 0.40
# Contact softness of feet and body against the terrain (spring-damper, ODE manual's
# ERP = h k / (h k + c), CFM = 1 / (h k + c)): ERP 0.2 and CFM 1e-5 at the 1 ms step the gaits
# were tuned with: a few micrometres of static sinkage under the robots' weight, overdamped.
CONTACT_STIFFNESS = 2.0e7  # N/m
CONTACT_DAMPING = 8.0e4  # N s/m

# ----------------------------------------------------------------------------------------------
# Small linear algebra (3x3 matrices as nested lists, vectors as lists)
# ----------------------------------------------------------------------------------------------


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def mat_vec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def vadd(a, b):
    return [a[i] + b[i] for i in range(3)]


def vsub(a, b):
    return [a[i] - b[i] for i in range(3)]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def rpy_matrix(r, p, y):
    """URDF convention: R = Rz(yaw) * Ry(pitch) * Rx(roll)."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]


def axis_angle(axis, q):
    n = math.sqrt(dot(axis, axis))
    x, y, z = (a / n for a in axis)
    c, s, t = math.cos(q), math.sin(q), 1 - math.cos(q)
    return [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]


def sym_eigenvalues(m):
    """Eigenvalues of a symmetric 3x3 matrix (closed form), ascending."""
    p1 = m[0][1] ** 2 + m[0][2] ** 2 + m[1][2] ** 2
    if p1 < 1e-30:
        return sorted([m[0][0], m[1][1], m[2][2]])
    q = (m[0][0] + m[1][1] + m[2][2]) / 3.0
    p2 = sum((m[i][i] - q) ** 2 for i in range(3)) + 2 * p1
    p = math.sqrt(p2 / 6.0)
    b = [[(m[i][j] - (q if i == j else 0.0)) / p for j in range(3)] for i in range(3)]
    detb = (b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
            - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
            + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]))
    r = max(-1.0, min(1.0, detb / 2.0))
    phi = math.acos(r) / 3.0
    e1 = q + 2 * p * math.cos(phi)
    e3 = q + 2 * p * math.cos(phi + 2 * math.pi / 3)
    e2 = 3 * q - e1 - e3
    return sorted([e1, e2, e3])


# ----------------------------------------------------------------------------------------------
# Model description
# ----------------------------------------------------------------------------------------------


class Shape:
    """A collision/visual shape in the link frame. Cylinders are along their local z axis."""

    def __init__(self, kind, dims, xyz=(0, 0, 0), rpy=(0, 0, 0)):
        self.kind, self.dims, self.xyz, self.rpy = kind, tuple(dims), tuple(xyz), tuple(rpy)

    def inertia_about_com(self, m):
        """Inertia tensor (in the link frame axes) of a solid shape of mass m about its centre."""
        if self.kind == "box":
            sx, sy, sz = self.dims
            local = [m * (sy * sy + sz * sz) / 12, m * (sx * sx + sz * sz) / 12, m * (sx * sx + sy * sy) / 12]
        elif self.kind == "cylinder":
            r, length = self.dims
            side = m * (3 * r * r + length * length) / 12
            local = [side, side, m * r * r / 2]
        elif self.kind == "sphere":
            (r,) = self.dims
            local = [2 * m * r * r / 5] * 3
        else:
            raise ValueError(self.kind)
        rot = rpy_matrix(*self.rpy)
        diag = [[local[i] if i == j else 0.0 for j in range(3)] for i in range(3)]
        rt = [[rot[j][i] for j in range(3)] for i in range(3)]
        full = mat_mul(mat_mul(rot, diag), rt)
        return [[0.0 if abs(x) < 1e-12 else x for x in row] for row in full]  # drop round-off


class Link:
    def __init__(self, name, mass, shape, material, note=""):
        self.name, self.mass, self.shape, self.material, self.note = name, mass, shape, material, note
        self.com = shape.xyz  # the link's COM is the centre of its (uniform) collision shape
        self.inertia = shape.inertia_about_com(mass)


class Joint:
    def __init__(self, name, jtype, parent, child, xyz, rpy=(0, 0, 0), axis=None,
                 lower=0.0, upper=0.0, effort=0.0, velocity=0.0, damping=0.0):
        self.name, self.type, self.parent, self.child = name, jtype, parent, child
        self.xyz, self.rpy, self.axis = tuple(xyz), tuple(rpy), axis
        self.lower, self.upper, self.effort, self.velocity, self.damping = lower, upper, effort, velocity, damping


class Robot:
    def __init__(self, name):
        self.name = name
        self.links, self.joints, self.legs = [], [], []
        self.stand_pose = {}
        self.foot_targets = {}
        self.materials = {}
        self.yaml_extra = {}

    def link(self, name):
        return next(l for l in self.links if l.name == name)

    def joint(self, name):
        return next(j for j in self.joints if j.name == name)

    def total_mass(self):
        return sum(l.mass for l in self.links)


def cylinder_along_x(r, length):
    """Cylinder from the link origin to (length, 0, 0)."""
    return Shape("cylinder", (r, length), (length / 2, 0, 0), (0, math.pi / 2, 0))


def cylinder_down(r, length):
    """Cylinder from the link origin to (0, 0, -length)."""
    return Shape("cylinder", (r, length), (0, 0, -length / 2), (0, 0, 0))


# ----------------------------------------------------------------------------------------------
# Hexapod (SpaceClimber-like)
# ----------------------------------------------------------------------------------------------

HEX = dict(
    total_mass=23.0,
    body_size=(0.50, 0.30, 0.12),
    stand_height=0.22,
    foot_radius=0.02,
    foot_reach=0.30,          # horizontal hip-to-foot distance in the stand pose (m), coxa angle 0
    tarsus_stand_angle=-math.pi / 2,  # absolute tarsus direction in the leg plane (pointing down)
    # leg: name, hip position in the body frame, mount yaw (direction of the zero-angle leg)
    legs=[("fl", (0.20, 0.15, 0.0), 60.0), ("fr", (0.20, -0.15, 0.0), -60.0),
          ("ml", (0.00, 0.15, 0.0), 90.0), ("mr", (0.00, -0.15, 0.0), -90.0),
          ("rl", (-0.20, 0.15, 0.0), 120.0), ("rr", (-0.20, -0.15, 0.0), -120.0)],
    # segment: length (m), mass (kg), shape
    coxa=dict(length=0.07, mass=0.60, box=(0.07, 0.08, 0.08)),
    femur=dict(length=0.18, mass=0.70, radius=0.030),
    tibia=dict(length=0.18, mass=0.45, radius=0.025),
    tarsus=dict(length=0.10, mass=0.20, radius=0.015),
    foot_mass=0.05,
    # joint: lower, upper (rad), effort (N m), velocity (rad/s)
    limits=dict(coxa=(-1.0, 1.0, 30.0, 4.0), femur=(-1.5, 1.5, 50.0, 4.0),
                tibia=(-2.6, 0.6, 40.0, 5.0), tarsus=(-1.8, 1.2, 20.0, 6.0)),
    damping=0.05,
)


def build_hexapod():
    p = HEX
    rb = Robot("hexapod")
    rb.materials = {"body": "0.55 0.57 0.60 1", "leg": "0.85 0.55 0.15 1", "foot": "0.15 0.15 0.15 1"}
    leg_mass = p["coxa"]["mass"] + p["femur"]["mass"] + p["tibia"]["mass"] + p["tarsus"]["mass"] + p["foot_mass"]
    body_mass = p["total_mass"] - 6 * leg_mass
    rb.links.append(Link("body", body_mass, Shape("box", p["body_size"]), "body",
                         "frame, electronics, batteries, sensor head"))
    lim = p["limits"]
    for leg, hip, yaw_deg in p["legs"]:
        left = leg.endswith("l")
        c, f, t, s = p["coxa"], p["femur"], p["tibia"], p["tarsus"]
        rb.links += [
            Link(leg + "_coxa_link", c["mass"], Shape("box", c["box"], (c["length"] / 2, 0, 0)), "leg",
                 "coxa housing with the femur drive"),
            Link(leg + "_femur_link", f["mass"], cylinder_along_x(f["radius"], f["length"]), "leg",
                 "femur with the tibia drive"),
            Link(leg + "_tibia_link", t["mass"], cylinder_along_x(t["radius"], t["length"]), "leg",
                 "tibia with the tarsus drive"),
            Link(leg + "_tarsus_link", s["mass"], cylinder_along_x(s["radius"], s["length"]), "leg",
                 "tarsus (lower leg tip)"),
            Link(leg + "_foot", p["foot_mass"], Shape("sphere", (p["foot_radius"],)), "foot",
                 "point foot (sphere)"),
        ]
        coxa_axis = (0, 0, -1) if left else (0, 0, 1)  # positive = foot moves forward on both sides
        pitch_axis = (0, -1, 0)                         # positive = distal end moves up
        d = p["damping"]
        rb.joints += [
            Joint(leg + "_coxa", "revolute", "body", leg + "_coxa_link", hip, (0, 0, math.radians(yaw_deg)),
                  coxa_axis, *lim["coxa"], d),
            Joint(leg + "_femur", "revolute", leg + "_coxa_link", leg + "_femur_link", (c["length"], 0, 0), (0, 0, 0),
                  pitch_axis, *lim["femur"], d),
            Joint(leg + "_tibia", "revolute", leg + "_femur_link", leg + "_tibia_link", (f["length"], 0, 0), (0, 0, 0),
                  pitch_axis, *lim["tibia"], d),
            Joint(leg + "_tarsus", "revolute", leg + "_tibia_link", leg + "_tarsus_link", (t["length"], 0, 0),
                  (0, 0, 0), pitch_axis, *lim["tarsus"], d),
            Joint(leg + "_foot_fixed", "fixed", leg + "_tarsus_link", leg + "_foot", (s["length"], 0, 0)),
        ]
        rb.legs.append(dict(name=leg, joints=[leg + "_coxa", leg + "_femur", leg + "_tibia", leg + "_tarsus"],
                            foot_link=leg + "_foot"))

        # ---- stand pose: foot along the mount direction, sphere bottom on z = -stand_height
        yaw = math.radians(yaw_deg)
        target = [hip[0] + p["foot_reach"] * math.cos(yaw), hip[1] + p["foot_reach"] * math.sin(yaw),
                  -p["stand_height"] + p["foot_radius"]]
        rb.foot_targets[leg] = target
        rb.stand_pose.update(hexapod_leg_ik(leg, hip, yaw, left, target))

    rb.yaml_extra = dict(
        description="SpaceClimber-like hexapod: 6 legs x 4 revolute joints (coxa yaw, femur, tibia, tarsus "
                    "pitch), point feet, 23 kg, body 0.50 x 0.30 m",
        stand_height=p["stand_height"],
        position_gain=40.0,
        # The physics the fidelity study of docs/physics.md ("The sweep order") measured the
        # hexapod at: within 5 % of the exact stepper on every walking figure at 2.4x the
        # generation throughput of 40 cold sweeps with the rigid loop.
        physics=[("servo_damping", "30.0", "N m s/rad: the drives' velocity loop as a damper"),
                 ("warm_start", "true", "the hinges' rows start from the last step's wrench"),
                 ("iterations", "10", "quickstep sweeps"),
                 ("sweep_order", "trunk", "every leg's chain swept alike, trunk to foot")],
        # Range sensor (thesis 3.2: SpaceClimber's sensor head sweeps a horizontal 2D laser
        # scanner with a servo): a Hokuyo URG-04LX-class scanner on the body front, nodding
        # 5-60 deg down; the figures are justified in resources/robots/README.md.
        range_sensors=[
            "  range:                   # range sensors (sim/range_sensor.h); README: Range sensors",
            "    - name: head_laser",
            "      type: laser",
            "      link: body",
            "      xyz: [0.27, 0.0, 0.09]",
            "      rpy: [0.0, 0.0, 0.0]",
            "      fov_deg: 240.0",
            "      resolution_deg: 0.352",
            "      rate_hz: 10.0",
            "      range_m: [0.06, 4.0]",
            "      noise_sigma_m: 0.005",
            "      noise_sigma_per_m: 0.005",
            "      dropout: 0.01",
            "      tilt: {min_deg: 5.0, max_deg: 60.0, rate_hz: 0.25}"],
        range_sensors_md=[
            "One range sensor, `head_laser`: SpaceClimber's sensor head carries a horizontal 2D laser scanner that a "
            "servo sweeps to build 3D point clouds (thesis 3.2). Modelled as a Hokuyo URG-04LX-class scanner: "
            "240 deg field of view at 0.352 deg (682 rays, the scanner's 1024 steps per turn), 10 scans/s, "
            "0.06-4.0 m; range noise sigma = 5 mm + 0.5 % of the range (datasheet accuracy +-10 mm up to 1 m, "
            "+-1 % of the distance beyond), 1 % dropouts (dark or grazing surfaces). Mounted on the body front "
            "0.09 m above the body origin (0.31 m above the ground standing) and nodded about its y axis from "
            "5 deg (centre ray on the ground 3.5 m ahead) to 60 deg down (0.18 m ahead of the sensor, 0.1 m "
            "ahead of the front feet) and back at 0.25 Hz: a sweep down takes 2 s, 20 scans 2.75 deg apart, while the "
            "robot walks 0.1-0.2 m."],
        tip_over=(50, 50),
        # The 19 behavior parameters (thesis Appendix) as (min, max, default). Chosen for this
        # model: step_base_x/y from the stand pose (front-rear and left-right foot distance),
        # body_shift_z = stand height, a tripod (phase_shift 0) with a 2 s cycle as default.
        behavior=[
            ("body_rot_roll", -0.2, 0.2, 0.0), ("body_rot_pitch", -0.3, 0.3, 0.0),
            ("body_rot_yaw", -0.2, 0.2, 0.0), ("body_shift_x", -0.1, 0.1, 0.0),
            ("body_shift_y", -0.1, 0.1, 0.0), ("body_shift_z", 0.12, 0.30, 0.22),
            ("com_cpg_scale", 0.0, 1.0, 0.0), ("phase_shift", 0.0, 1.0, 0.0),
            ("phase_shortage", 0.0, 0.9, 0.0), ("step_length_x", -0.25, 0.25, 0.0),
            ("step_length_y", -0.15, 0.15, 0.0), ("step_length_z", 0.02, 0.2, 0.08),
            ("step_base_x", 0.55, 0.85, 0.7), ("step_base_y", 0.65, 1.0, 0.82),
            ("t_cycle", 1.0, 6.0, 2.0), ("t_down", 0.02, 0.3, 0.1), ("t_lift", 0.02, 0.3, 0.1),
            ("t_shift", 0.05, 0.8, 0.3), ("turn_rate", -0.35, 0.35, 0.0)],
    )
    return rb


def hexapod_leg_ik(leg, hip, yaw, left, target):
    """Coxa yaw + planar 3-link IK with the tarsus direction fixed (pointing down)."""
    p = HEX
    dx, dy, dz = target[0] - hip[0], target[1] - hip[1], target[2] - hip[2]
    rel = math.atan2(dy, dx) - yaw
    rel = math.atan2(math.sin(rel), math.cos(rel))
    q_coxa = -rel if left else rel  # axis -z on the left, +z on the right
    radial = math.hypot(dx, dy)
    lc, l1, l2, l3 = p["coxa"]["length"], p["femur"]["length"], p["tibia"]["length"], p["tarsus"]["length"]
    beta3 = p["tarsus_stand_angle"]
    # ankle (tibia-tarsus joint) in the leg plane, relative to the femur axis: (r outward, z up)
    ar = radial - lc - l3 * math.cos(beta3)
    az = dz - l3 * math.sin(beta3)
    q_f, q_t = two_link_ik(ar, az, l1, l2, elbow_up=True)
    q_s = beta3 - (q_f + q_t)
    return {leg + "_coxa": q_coxa, leg + "_femur": q_f, leg + "_tibia": q_t, leg + "_tarsus": q_s}


def two_link_ik(x, z, l1, l2, elbow_up):
    """Planar 2-link IK; angles measured from the +x direction, positive towards +z.

    Returns (absolute angle of link 1, relative angle of link 2). elbow_up: the middle joint lies
    on the +z side of the line from the base to the target (a spider-like knee)."""
    d = math.hypot(x, z)
    if d > l1 + l2 - 1e-6 or d < abs(l1 - l2) + 1e-6:
        raise ValueError("target out of reach: d=%.4f" % d)
    gamma = math.atan2(z, x)
    delta = math.acos((l1 * l1 + d * d - l2 * l2) / (2 * l1 * d))
    bend = math.pi - math.acos((l1 * l1 + l2 * l2 - d * d) / (2 * l1 * l2))
    if elbow_up:
        return gamma + delta, -bend
    return gamma - delta, bend


# ----------------------------------------------------------------------------------------------
# Quadruped (Charlie-like)
# ----------------------------------------------------------------------------------------------

QUAD = dict(
    total_mass=28.0,
    body_size=(0.65, 0.25, 0.14),
    stand_height=0.42,        # thesis Table 7.1: body_shift_z 0.40 .. 0.44, default 0.42
    foot_radius=0.025,
    stand_feet_x=0.275,       # thesis Table 7.1: step_base_x default 0.55 (front-to-rear feet)
    stand_feet_y=0.18,        # step_base_y 0.36
    legs=[("fl", (0.28, 0.125, 0.0)), ("fr", (0.28, -0.125, 0.0)),
          ("rl", (-0.28, 0.125, 0.0)), ("rr", (-0.28, -0.125, 0.0))],
    hip=dict(offset=0.04, mass=0.80, box=(0.08, 0.04, 0.08)),   # abduction link: axis -> pitch axis (lateral)
    thigh=dict(length=0.18, mass=1.40, radius=0.035),
    shank=dict(length=0.18, mass=0.90, radius=0.028),
    ankle=dict(length=0.08, mass=0.30, radius=0.020),
    foot_mass=0.10,
    limits=dict(hip_abad=(-0.6, 0.6, 40.0, 4.0), hip_pitch=(-1.6, 1.6, 60.0, 5.0),
                knee_front=(-0.1, 2.4, 60.0, 5.0), knee_rear=(-2.4, 0.1, 60.0, 5.0),
                ankle=(-1.2, 1.2, 30.0, 6.0)),
    damping=0.05,
)


def build_quadruped():
    p = QUAD
    rb = Robot("quadruped")
    rb.materials = {"body": "0.30 0.32 0.36 1", "leg": "0.20 0.45 0.80 1", "foot": "0.15 0.15 0.15 1"}
    h, th, sh, an = p["hip"], p["thigh"], p["shank"], p["ankle"]
    leg_mass = h["mass"] + th["mass"] + sh["mass"] + an["mass"] + p["foot_mass"]
    body_mass = p["total_mass"] - 4 * leg_mass
    rb.links.append(Link("body", body_mass, Shape("box", p["body_size"]), "body",
                         "torso, electronics, batteries, head"))
    lim = p["limits"]
    for leg, hip in p["legs"]:
        left = leg.endswith("l")
        front = leg.startswith("f")
        side = 1.0 if left else -1.0
        rb.links += [
            Link(leg + "_hip_link", h["mass"], Shape("box", h["box"], (0, side * h["offset"] / 2, 0)), "leg",
                 "hip housing with the hip pitch drive"),
            Link(leg + "_thigh_link", th["mass"], cylinder_down(th["radius"], th["length"]), "leg",
                 "thigh / upper arm with the knee drive"),
            Link(leg + "_shank_link", sh["mass"], cylinder_down(sh["radius"], sh["length"]), "leg",
                 "shank / forearm with the ankle drive"),
            Link(leg + "_ankle_link", an["mass"], cylinder_down(an["radius"], an["length"]), "leg",
                 "ankle segment (foot / hand)"),
            Link(leg + "_foot", p["foot_mass"], Shape("sphere", (p["foot_radius"],)), "foot",
                 "point foot (sphere)"),
        ]
        abad_axis = (1, 0, 0) if left else (-1, 0, 0)  # positive = foot moves outward (abduction)
        pitch_axis = (0, -1, 0)                         # positive = distal end swings forward
        d = p["damping"]
        knee_lim = lim["knee_front"] if front else lim["knee_rear"]
        rb.joints += [
            Joint(leg + "_hip_abad", "revolute", "body", leg + "_hip_link", hip, (0, 0, 0), abad_axis,
                  *lim["hip_abad"], d),
            Joint(leg + "_hip_pitch", "revolute", leg + "_hip_link", leg + "_thigh_link", (0, side * h["offset"], 0),
                  (0, 0, 0), pitch_axis, *lim["hip_pitch"], d),
            Joint(leg + "_knee", "revolute", leg + "_thigh_link", leg + "_shank_link", (0, 0, -th["length"]),
                  (0, 0, 0), pitch_axis, *knee_lim, d),
            Joint(leg + "_ankle", "revolute", leg + "_shank_link", leg + "_ankle_link", (0, 0, -sh["length"]),
                  (0, 0, 0), pitch_axis, *lim["ankle"], d),
            Joint(leg + "_foot_fixed", "fixed", leg + "_ankle_link", leg + "_foot", (0, 0, -an["length"])),
        ]
        rb.legs.append(dict(name=leg, joints=[leg + "_hip_abad", leg + "_hip_pitch", leg + "_knee", leg + "_ankle"],
                            foot_link=leg + "_foot"))
        target = [p["stand_feet_x"] * (1 if front else -1), p["stand_feet_y"] * side,
                  -p["stand_height"] + p["foot_radius"]]
        rb.foot_targets[leg] = target
        rb.stand_pose.update(quadruped_leg_ik(leg, hip, left, front, target))

    rb.yaml_extra = dict(
        description="Charlie-like quadruped: 4 legs x 4 revolute joints (hip abduction, hip pitch, knee, "
                    "ankle pitch), point feet, 28 kg, body 0.65 x 0.25 m, no spine joint",
        stand_height=p["stand_height"],
        position_gain=40.0,
        # Range sensor (thesis 3.2: Charlie's head carries a time-of-flight camera): a
        # SwissRanger SR4000-class camera looking ahead and down; figures justified in
        # resources/robots/README.md.
        range_sensors=[
            "  range:                   # range sensors (sim/range_sensor.h); README: Range sensors",
            "    - name: head_tof",
            "      type: tof_camera",
            "      link: body",
            "      xyz: [0.36, 0.0, 0.1]",
            "      rpy: [0.0, 0.610865, 0.0]",
            "      fov_deg: [43.6, 34.6]",
            "      image: [88, 72]",
            "      rate_hz: 2.5",
            "      range_m: [0.1, 5.0]",
            "      noise_sigma_m: 0.004",
            "      noise_sigma_per_m: 0.003",
            "      dropout: 0.02"],
        range_sensors_md=[
            "One range sensor, `head_tof`: Charlie's head carries a time-of-flight camera (thesis 3.2). Modelled as "
            "a SwissRanger SR4000 / PMD-class camera: 43.6 x 34.6 deg field of view, its 176 x 144 pixels binned "
            "2 x 2 to 88 x 72 (0.5 deg per pixel: rows 5 cm apart on the ground at the far edge of the image, "
            "below the 8 cm map cells of thesis 3.5; 1 deg would leave 10 cm there), 2.5 images/s (the camera "
            "gives up to 50; the robot walks at most 5 cm, less than a map cell, per image at 0.12 m/s, and the "
            "ray casting stays near 5 % of the physics time, `ebba bench scan`), 0.1-5.0 m; range noise sigma = 4 mm + 0.3 % of the range "
            "(datasheet repeatability 4 mm, absolute accuracy +-10 mm at 2 m), 2 % dropouts (low-amplitude and "
            "mixed pixels). Mounted at the head, 0.36 m ahead of and 0.10 m above the body origin (0.52 m above "
            "the ground standing), pitched 35 deg down: the image sees the ground from 0.40 m to 1.63 m ahead of "
            "the sensor, just beyond the front feet."],
        tip_over=(45, 45),
        # Measured (README, ebba run: the follower's hold): on drc the case-based quadruped fell
        # 6 times in 5 seeds with its commands held half a step cycle, once with 2 cycles.
        follow_hold_cycles=2,
        # The 19 behavior parameters as (min, max, default): thesis Table 7.1 (Charlie) where it
        # gives them, except step_length_z (0.1-0.4 m there; this model's legs are 0.44 m long,
        # so 0.04-0.2 m) and the lower end of body_shift_z: Table 7.1's 0.40 - 0.44 m is the
        # range of its flat-ground generation (quadruped_walk_grid.yaml keeps it), not how low
        # the legs can carry the body; at 0.30 m (knees bent to 1.6 rad) the legs keep 0.14 m
        # of stretch for a foot stepping down and the knees room to step up, which the DRC
        # track's bricks and ridge need (resources/behaviors/quadruped_drc.yaml). The rest
        # chosen for this model. Default: single-leg walk, 4 s cycle.
        behavior=[
            ("body_rot_roll", -0.2, 0.2, 0.0), ("body_rot_pitch", -0.2, 0.2, 0.0),
            ("body_rot_yaw", -0.2, 0.2, 0.0), ("body_shift_x", -0.06, 0.0, -0.03),
            ("body_shift_y", -0.06, 0.06, 0.0), ("body_shift_z", 0.30, 0.44, 0.42),
            ("com_cpg_scale", 0.0, 0.5, 0.5), ("phase_shift", 0.2, 1.0, 1.0),
            ("phase_shortage", 0.0, 0.9, 0.0), ("step_length_x", -0.25, 0.25, 0.0),
            ("step_length_y", -0.1, 0.1, 0.0), ("step_length_z", 0.04, 0.2, 0.08),
            ("step_base_x", 0.5, 0.6, 0.55), ("step_base_y", 0.3, 0.45, 0.36),
            ("t_cycle", 2.0, 8.0, 4.0), ("t_down", 0.02, 0.2, 0.03), ("t_lift", 0.02, 0.2, 0.03),
            ("t_shift", 0.05, 0.6, 0.09), ("turn_rate", -0.17, 0.17, 0.0)],
    )
    return rb


def quadruped_leg_ik(leg, hip, left, front, target):
    """Abduction from the lateral offset, then sagittal 3-link IK with a vertical ankle segment.

    Front legs: knee (elbow) points backward; rear legs: knee points forward (mammal-like)."""
    p = QUAD
    side = 1.0 if left else -1.0
    lo = p["hip"]["offset"]
    dx, dy, dz = target[0] - hip[0], target[1] - hip[1], target[2] - hip[2]
    dist = math.hypot(dy, dz)
    hgt = math.sqrt(dist * dist - lo * lo)  # leg length projected into the (abducted) leg plane
    phi = math.atan2(dz, dy) - math.atan2(-hgt, side * lo)  # rotation about +x (body)
    q_abad = side * phi
    l1, l2, l3 = p["thigh"]["length"], p["shank"]["length"], p["ankle"]["length"]
    # Sagittal leg plane: coordinates (x forward, w = along the abducted 'down' direction, up positive).
    # Pitch angles alpha are measured from straight down, positive forward, i.e. the segment
    # direction is (sin a, -cos a). Map to two_link_ik's frame: X = -w (down), Z = x (forward).
    ax, aw = dx, -hgt + l3  # ankle joint with the ankle segment pointing straight down
    a1, k = two_link_ik(-aw, ax, l1, l2, elbow_up=not front)
    q_ankle = -(a1 + k)
    return {leg + "_hip_abad": q_abad, leg + "_hip_pitch": a1, leg + "_knee": k, leg + "_ankle": q_ankle}


# ----------------------------------------------------------------------------------------------
# Power model (thesis 3.4, eq. 3.14) and scoring limits (thesis 5.3.1)
# ----------------------------------------------------------------------------------------------
#
# Per joint: a brushless DC motor with a harmonic drive and its own joint electronics (thesis 3.2:
# SpaceClimber's joints each have a motor, an FPGA and position, velocity and current sensors;
# Charlie's 39 DOF are locally position controlled the same way). The C++ evaluator
# (adaptation/performance_evaluator.cpp) computes, per joint with output torque tau and speed w,
#   e + max(0, tau w) / eta + R (tau / (k_t N eta))^2 + tau_0 N |w|
# plus the central electronics. The drive classes follow the effort limits of the URDF: the
# values are those of the datasheet class named in `source` (frameless BLDC motors of 38 and
# 50 mm and harmonic drive component sets of size 14, 17 and 20 at ratio 100, as DFKI's joints
# of that era use); `note` says where a value is an estimate.

# Motor classes (frameless BLDC, 48 V windings; datasheet class values at 25 C): torque
# constant k_t (N m/A), terminal resistance R (ohm), peak torque (N m).
MOTORS = {
    "M30": dict(k_t=0.025, r=1.9, peak=0.30, text="30 mm frameless BLDC (k_t 0.025 N m/A, R 1.9 ohm)"),
    "M38S": dict(k_t=0.04, r=1.8, peak=0.50, text="38 mm frameless BLDC, short stack (k_t 0.04 N m/A, R 1.8 ohm)"),
    "M38L": dict(k_t=0.08, r=2.8, peak=0.90, text="38 mm frameless BLDC, long stack (k_t 0.08 N m/A, R 2.8 ohm)"),
    "M50": dict(k_t=0.07, r=1.2, peak=1.30, text="50 mm frameless BLDC (k_t 0.07 N m/A, R 1.2 ohm)"),
}
# Harmonic drive component sets, ratio 100: repeated peak torque (N m) and no-load running torque
# at the input (N m, at about 1000 rpm, motor bearings and iron losses included).
GEARS = {
    "HD14": dict(peak=28.0, no_load=0.015, text="size-14 harmonic drive 100:1"),
    "HD17": dict(peak=54.0, no_load=0.025, text="size-17 harmonic drive 100:1"),
    "HD20": dict(peak=82.0, no_load=0.035, text="size-20 harmonic drive 100:1"),
}
# The two uncertain factors of the datasheet values, both calibrated against SpaceClimber's figures
# (thesis 5.3.1: its standard efficiency 0.7 Wh/m, walking at 150 to 300 W) within their
# physical ranges: the gear efficiency at partial load (harmonic drives reach 70-80 % at rated
# torque; the joints of a walking robot run at 10-30 % of it and at low speed, where the
# catalogs' efficiency correction gives 40-60 %) and the winding temperature (the terminal
# resistance is given at 25 C; copper's +0.39 %/K makes it 20 % higher at 75 C).
GEAR_EFFICIENCY = 0.50
GEAR_EFFICIENCY_RATED = 0.75  # at the peak torque (only for the check that a drive is strong enough)
GEAR_RATIO = 100
WINDING_TEMPERATURE_C = 75.0
COPPER_TEMPERATURE_COEFFICIENT = 0.00393  # 1/K
JOINT_ELECTRONICS_W = 2.0  # FPGA joint controller, driver quiescent draw, encoders, current sensing


def hot_resistance(r25):
    return r25 * (1.0 + COPPER_TEMPERATURE_COEFFICIENT * (WINDING_TEMPERATURE_C - 25.0))


def drive(motor, gear):
    m, g = MOTORS[motor], GEARS[gear]
    return dict(electronics_w=JOINT_ELECTRONICS_W, torque_constant_nm_per_a=m["k_t"],
                resistance_ohm=round(hot_resistance(m["r"]), 4),
                gear_ratio=GEAR_RATIO, gear_efficiency=GEAR_EFFICIENCY, no_load_torque_nm=g["no_load"],
                source="%s, %s" % (m["text"], g["text"]),
                peak_nm=min(m["peak"] * GEAR_RATIO * GEAR_EFFICIENCY_RATED, g["peak"]))


# Per robot: the central electronics and one drive class per joint type (name, joint suffixes,
# drive), each chosen to reach the joint's effort limit of the URDF (checked below).
POWER = {
    "hexapod": dict(
        electronics_w=40.0,
        electronics_note="embedded computer ~15 W, laser scanner with its sweeping servo ~10 W, camera, IMU, "
                         "six leg force-torque sensors, communication, DC/DC conversion losses",
        drives=[("coxa", ("coxa",), drive("M38S", "HD14")), ("femur", ("femur",), drive("M38L", "HD17")),
                ("tibia", ("tibia",), drive("M38L", "HD17")), ("tarsus", ("tarsus",), drive("M30", "HD14"))],
    ),
    "quadruped": dict(
        electronics_w=45.0,
        electronics_note="two embedded computers, head cameras, IMU, force-torque sensors in wrists and "
                         "ankles, communication, DC/DC conversion losses",
        drives=[("hip_abad", ("hip_abad",), drive("M38L", "HD17")), ("hip_pitch", ("hip_pitch",), drive("M50", "HD20")),
                ("knee", ("knee",), drive("M50", "HD20")), ("ankle", ("ankle",), drive("M38S", "HD14"))],
    ),
}

# Thesis 5.3.1: SpaceClimber's specific energy, 100 % below 0.7 Wh/m and 0 % above 1.4 Wh/m, and
# the power variant, 150 W (100 %) to 300 W (0 %). The thesis gives neither for Charlie: the
# quadruped's efficiency limits put this model's default walk (0.05 m/s on flat) where the
# hexapod's default tripod lies in its limits, 20 % above the 100 % end (an estimate), and it
# has no power variant.
SCORING = {
    "hexapod": dict(efficiency_wh_per_m=(0.7, 1.4), power_w=(150, 300)),
    "quadruped": dict(efficiency_wh_per_m=(1.15, 2.3)),
}

SCORING_NOTE = {
    "hexapod": "These are SpaceClimber's: 0.7 Wh/m is its standard efficiency.",
    "quadruped": "The thesis gives none for Charlie: these put this model's default walk (0.05 m/s) 20 % "
                 "above the 100 % end, where the hexapod's default tripod lies in its limits (an estimate); "
                 "no power variant.",
}


def normalize(value, best_worst):
    """Score in [0, 1] between [value scoring 100 %, value scoring 0 %] (as the C++ RunScorer)."""
    best, worst = best_worst
    return min(1.0, max(0.0, (value - worst) / (best - worst)))


def drive_joints(rb, suffixes):
    return [j for leg in rb.legs for j in leg["joints"] if any(j.endswith("_" + s) for s in suffixes)]


def copper_coefficient(d):
    """W per (N m)^2 of output torque: R / (k_t N eta)^2."""
    return d["resistance_ohm"] / (d["torque_constant_nm_per_a"] * d["gear_ratio"] * d["gear_efficiency"]) ** 2


def drive_of(rb, joint):
    for name, suffixes, d in POWER[rb.name]["drives"]:
        if joint in drive_joints(rb, suffixes):
            return name, d
    raise KeyError(joint)


def static_power(rb, taus):
    """Power model at rest (w = 0) with the given joint torques: electronics and copper losses."""
    pw = POWER[rb.name]
    p = pw["electronics_w"]
    for leg in rb.legs:
        for jn in leg["joints"]:
            _, d = drive_of(rb, jn)
            p += d["electronics_w"] + copper_coefficient(d) * taus.get(jn, 0.0) ** 2
    return p


def power_yaml(rb):
    pw, sc = POWER[rb.name], SCORING[rb.name]
    o = ["power:                     # thesis 3.4, eq. 3.14; sources: resources/robots/README.md",
         "  electronics_w: %s        # central electronics (W)" % fy(pw["electronics_w"]),
         "  drives:                   # per drive class: its joints and datasheet values"]
    for name, suffixes, d in pw["drives"]:
        o += ["    %s:" % name,
              "      joints: [%s]" % ", ".join(drive_joints(rb, suffixes)),
              "      electronics_w: %s          # joint controller, driver, sensors (W)" % fy(d["electronics_w"]),
              "      torque_constant_nm_per_a: %s  # k_t" % fy(d["torque_constant_nm_per_a"]),
              "      resistance_ohm: %s         # terminal resistance R" % fy(d["resistance_ohm"]),
              "      gear_ratio: %s            # N" % fy(d["gear_ratio"]),
              "      gear_efficiency: %s       # eta" % fy(d["gear_efficiency"]),
              "      no_load_torque_nm: %s     # motor + gear no-load running torque at the motor" % fy(
                  d["no_load_torque_nm"])]
    o += ["scoring:                   # thesis 5.3.1: [value scoring 100 %, value scoring 0 %]",
          "  efficiency_wh_per_m: [%s, %s]" % tuple(fy(v) for v in sc["efficiency_wh_per_m"])]
    if "power_w" in sc:
        o.append("  power_w: [%s, %s]" % tuple(fy(v) for v in sc["power_w"]))
    return o


# ----------------------------------------------------------------------------------------------
# Kinematics on the model (independent of the IK above)
# ----------------------------------------------------------------------------------------------


def forward_kinematics(rb, q):
    """World (= body) pose of every link and every joint frame, body at the origin."""
    poses = {"body": ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0.0, 0.0, 0.0])}
    joint_frames = {}
    pending = list(rb.joints)
    while pending:
        for j in list(pending):
            if j.parent not in poses:
                continue
            rp, pp = poses[j.parent]
            rj = mat_mul(rp, rpy_matrix(*j.rpy))
            pj = vadd(pp, mat_vec(rp, list(j.xyz)))
            joint_frames[j.name] = (rj, pj)
            rc = rj if j.type == "fixed" else mat_mul(rj, axis_angle(j.axis, q.get(j.name, 0.0)))
            poses[j.child] = (rc, pj)
            pending.remove(j)
    return poses, joint_frames


def static_torques(rb, q, stance_legs):
    """Joint torques holding the robot: each stance foot pushes (0, 0, -m g / n) onto the ground."""
    poses, frames = forward_kinematics(rb, q)
    fz = -rb.total_mass() * G / len(stance_legs)
    out = {}
    for leg in rb.legs:
        if leg["name"] not in stance_legs:
            continue
        pfoot = poses[leg["foot_link"]][1]
        for jn in leg["joints"]:
            j = rb.joint(jn)
            rj, pj = frames[jn]
            axis_w = mat_vec(rj, list(j.axis))
            col = cross(axis_w, vsub(pfoot, pj))  # d p_foot / d q
            out[jn] = round(dot(col, [0.0, 0.0, fz]), 4) + 0.0
    return out


def robot_com(rb, q):
    poses, _ = forward_kinematics(rb, q)
    acc = [0.0, 0.0, 0.0]
    for l in rb.links:
        r, p = poses[l.name]
        acc = vadd(acc, [l.mass * c for c in vadd(p, mat_vec(r, list(l.com)))])
    return [round(a / rb.total_mass(), 6) + 0.0 for a in acc]


def convex_hull(points):
    pts = sorted(set((round(x, 9), round(y, 9)) for x, y in points))
    if len(pts) < 3:
        return pts

    def turn(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for pt in pts:
        while len(lower) >= 2 and turn(lower[-2], lower[-1], pt) <= 0:
            lower.pop()
        lower.append(pt)
    for pt in reversed(pts):
        while len(upper) >= 2 and turn(upper[-2], upper[-1], pt) <= 0:
            upper.pop()
        upper.append(pt)
    return lower[:-1] + upper[:-1]  # counter-clockwise


def stability_margin(hull, pt):
    """Smallest distance from pt to the hull edges, negative if outside."""
    m = float("inf")
    for i in range(len(hull)):
        a, b = hull[i], hull[(i + 1) % len(hull)]
        ex, ey = b[0] - a[0], b[1] - a[1]
        m = min(m, (ex * (pt[1] - a[1]) - ey * (pt[0] - a[0])) / math.hypot(ex, ey))
    return m


# ----------------------------------------------------------------------------------------------
# Writers
# ----------------------------------------------------------------------------------------------


def f6(x):
    s = "%.6f" % x
    s = s.rstrip("0").rstrip(".") if "." in s else s
    return "0" if s in ("-0", "") else s


def fy(x):
    """A YAML float: like f6 but always with a decimal point (40.0, 0.0)."""
    s = f6(x)
    return s if "." in s or "e" in s else s + ".0"


def vec(v):
    return " ".join(f6(x) for x in v)


def shape_xml(shape, indent):
    pad = " " * indent
    if shape.kind == "box":
        g = '<box size="%s"/>' % vec(shape.dims)
    elif shape.kind == "cylinder":
        g = '<cylinder radius="%s" length="%s"/>' % (f6(shape.dims[0]), f6(shape.dims[1]))
    else:
        g = '<sphere radius="%s"/>' % f6(shape.dims[0])
    return ('%s<origin xyz="%s" rpy="%s"/>\n%s<geometry>\n%s  %s\n%s</geometry>\n'
            % (pad, vec(shape.xyz), vec(shape.rpy), pad, pad, g, pad))


def urdf_text(rb):
    out = ['<?xml version="1.0"?>',
           "<!-- Generated by tools/gen_robots.py - do not edit by hand; edit the script and rerun it. -->",
           "<!-- Frames: body x forward, y left, z up. Units: m, kg, rad, N m, rad/s. -->",
           '<robot name="%s">' % rb.name]
    for name, rgba in rb.materials.items():
        out.append('  <material name="%s">\n    <color rgba="%s"/>\n  </material>' % (name, rgba))
    for l in rb.links:
        i = l.inertia
        out.append('  <link name="%s">  <!-- %s -->' % (l.name, l.note))
        out.append("    <inertial>")
        out.append('      <origin xyz="%s" rpy="0 0 0"/>' % vec(l.com))
        out.append('      <mass value="%s"/>' % f6(l.mass))
        out.append('      <inertia ixx="%.6g" ixy="%.6g" ixz="%.6g" iyy="%.6g" iyz="%.6g" izz="%.6g"/>'
                   % (i[0][0], i[0][1] + 0.0, i[0][2] + 0.0, i[1][1], i[1][2] + 0.0, i[2][2]))
        out.append("    </inertial>")
        for tag in ("visual", "collision"):
            out.append("    <%s>" % tag)
            out.append(shape_xml(l.shape, 6).rstrip("\n"))
            if tag == "visual":
                out.append('      <material name="%s"/>' % l.material)
            out.append("    </%s>" % tag)
        out.append("  </link>")
    for j in rb.joints:
        out.append('  <joint name="%s" type="%s">' % (j.name, j.type))
        out.append('    <parent link="%s"/>\n    <child link="%s"/>' % (j.parent, j.child))
        out.append('    <origin xyz="%s" rpy="%s"/>' % (vec(j.xyz), vec(j.rpy)))
        if j.type == "revolute":
            out.append('    <axis xyz="%s"/>' % vec(j.axis))
            out.append('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>'
                       % (f6(j.lower), f6(j.upper), f6(j.effort), f6(j.velocity)))
            out.append('    <dynamics damping="%s" friction="0"/>' % f6(j.damping))
        out.append("  </joint>")
    out.append("</robot>")
    return "\n".join(out) + "\n"


def yaml_text(rb):
    e = rb.yaml_extra
    o = ["# Generated by tools/gen_robots.py - do not edit by hand; edit the script and rerun it.",
         "# Joint conventions and the derivation of every value: resources/robots/README.md",
         "name: %s" % rb.name,
         'description: "%s"' % e["description"],
         "urdf: robot.urdf",
         "base_link: body",
         "legs:                      # order = leg index everywhere (front to rear, left then right)"]
    for leg in rb.legs:
        o.append("  - name: %s" % leg["name"])
        o.append("    joints: [%s]" % ", ".join(leg["joints"]))
        o.append("    foot_link: %s" % leg["foot_link"])
    o.append("stand_pose:                # joint name -> angle (rad); all feet on z = -stand_height")
    for leg in rb.legs:
        for jn in leg["joints"]:
            o.append("  %s: %s" % (jn, fy(rb.stand_pose[jn])))
    o += ["stand_height: %s         # body origin height above ground in the stand pose (m)" % fy(e["stand_height"]),
          "servo:",
          "  position_gain: %s      # 1/s" % fy(e["position_gain"]),
          ]
    if e.get("physics"):
        o.append("physics:                   # the solver settings measured for this robot (docs/physics.md);"
                 " the PHYSICS options override them")
        for key, value, note in e["physics"]:
            o.append("  %s %s# %s" % ((key + ":").ljust(15), value.ljust(8), note))
    o += power_yaml(rb)
    o += ["sensors:                   # standard deviation of additive Gaussian noise (0 = exact)",
          "  joint_position_rad: 0.0005",
          "  joint_velocity_rad_s: 0.005",
          "  joint_torque_nm: 0.05",
          "  foot_force_n: 0.5",
          "  imu_orientation_deg: 0.2",
          "  imu_gyro_rad_s: 0.002",
          "  imu_accel_m_s2: 0.02"]
    o += e.get("range_sensors", [])
    o += ["contact:                   # normal softness as a spring-damper: stiffness N/m, damping N s/m",
          "  foot: {mu: 1.0, stiffness: %s, damping: %s}" % (fy(CONTACT_STIFFNESS), fy(CONTACT_DAMPING)),
          "  body: {mu: 0.5, stiffness: %s, damping: %s}" % (fy(CONTACT_STIFFNESS), fy(CONTACT_DAMPING)),
          "tip_over:",
          "  max_roll_deg: %d" % e["tip_over"][0],
          "  max_pitch_deg: %d" % e["tip_over"][1],
]
    if "follow_hold_cycles" in e:
        o += ["follower:                  # the trajectory follower's hold while nothing is kept",
              "  hold_cycles: %s           # step cycles per command (default 0.5)" % fy(e["follow_hold_cycles"])]
    o += [
          "behavior:                  # thesis Appendix, 19 parameters: [min, max, default]"]
    for name, lo, hi, default in e["behavior"]:
        o.append("  %s: [%s, %s, %s]" % (name, fy(lo), fy(hi), fy(default)))
    return "\n".join(o) + "\n"


# ----------------------------------------------------------------------------------------------
# Analysis (shared by the checks and the README)
# ----------------------------------------------------------------------------------------------


def rounded_pose(rb):
    return {k: float(f6(v)) for k, v in rb.stand_pose.items()}


def analyse(rb):
    q = rounded_pose(rb)  # exactly the values written into robot.yaml
    poses, _ = forward_kinematics(rb, q)
    r_foot = {leg["name"]: rb.link(leg["foot_link"]).shape.dims[0] for leg in rb.legs}
    feet = {leg["name"]: poses[leg["foot_link"]][1] for leg in rb.legs}
    errors = {n: feet[n][2] - r_foot[n] + rb.yaml_extra["stand_height"] for n in feet}
    com = robot_com(rb, q)
    hull = convex_hull([(p[0], p[1]) for p in feet.values()])
    ssm = stability_margin(hull, com)
    all_legs = [l["name"] for l in rb.legs]
    tau_all = static_torques(rb, q, all_legs)
    if rb.name == "hexapod":
        reduced_name, reduced = "tripod (3 feet: fl, mr, rl)", ["fl", "mr", "rl"]
    else:
        reduced_name, reduced = "trot (2 feet: fl, rr)", ["fl", "rr"]
    tau_red = static_torques(rb, q, reduced)
    power_stand = static_power(rb, tau_all)
    power_red = static_power(rb, tau_red)
    max_ratio = max(abs(t) / rb.joint(jn).effort for jn, t in tau_all.items())
    return dict(q=q, feet=feet, errors=errors, com=com, hull=hull, ssm=ssm, tau_all=tau_all,
                tau_red=tau_red, reduced_name=reduced_name, power_stand=power_stand,
                power_red=power_red, max_ratio=max_ratio)


def print_report(rb, a):
    print("== %s: %d links, %d revolute joints, total mass %.3f kg, stand height %.3f m"
          % (rb.name, len(rb.links), sum(j.type == "revolute" for j in rb.joints), rb.total_mass(),
             rb.yaml_extra["stand_height"]))
    print("   foot sphere centres in the stand pose (body frame, m) and sphere-bottom error:")
    for n, p in a["feet"].items():
        print("     %-3s x=%+.4f y=%+.4f z=%+.4f   bottom error %+.2e m" % (n, p[0], p[1], p[2], a["errors"][n]))
    print("   COM (%.4f, %.4f, %.4f) m, static stability margin %.3f m" % (*a["com"], a["ssm"]))
    print("   static torques: joint, all feet [N m], %s [N m], effort [N m], ratio (all feet)" % a["reduced_name"])
    for leg in rb.legs:
        for jn in leg["joints"]:
            eff = rb.joint(jn).effort
            tr = a["tau_red"].get(jn)
            print("     %-14s %+7.2f   %s   %5.1f   %.3f" % (jn, a["tau_all"][jn],
                  ("%+7.2f" % tr) if tr is not None else "  swing", eff, abs(a["tau_all"][jn]) / eff))
    print("   max static torque ratio %.3f (limit %.2f); standing power %.1f W, %s %.1f W"
          % (a["max_ratio"], TORQUE_RATIO_LIMIT, a["power_stand"], a["reduced_name"], a["power_red"]))


# ----------------------------------------------------------------------------------------------
# Checks on the written files
# ----------------------------------------------------------------------------------------------


def check_urdf_file(path, rb, expected_mass):
    problems = []
    tree = ET.parse(path).getroot()
    links = {l.get("name"): l for l in tree.findall("link")}
    total = 0.0
    for name, l in links.items():
        inertial = l.find("inertial")
        if inertial is None:
            problems.append("%s: no inertial" % name)
            continue
        m = float(inertial.find("mass").get("value"))
        total += m
        it = inertial.find("inertia").attrib
        t = [[float(it["ixx"]), float(it["ixy"]), float(it["ixz"])],
             [float(it["ixy"]), float(it["iyy"]), float(it["iyz"])],
             [float(it["ixz"]), float(it["iyz"]), float(it["izz"])]]
        ev = sym_eigenvalues(t)
        if m <= 0 or ev[0] <= 0:
            problems.append("%s: mass or inertia not positive definite (%s)" % (name, ev))
        if ev[0] + ev[1] < ev[2] * (1 - 1e-9):
            problems.append("%s: principal moments violate the triangle inequality (%s)" % (name, ev))
        cols = l.findall("collision")
        if len(cols) != 1:
            problems.append("%s: expected exactly one collision" % name)
        for c in cols:
            kinds = [g.tag for g in c.find("geometry")]
            if any(k not in ("box", "cylinder", "sphere", "capsule") for k in kinds):
                problems.append("%s: unsupported collision geometry %s" % (name, kinds))
    if abs(total - expected_mass) > 1e-6:
        problems.append("total mass %.6f != %.6f" % (total, expected_mass))
    joints = {j.get("name"): j for j in tree.findall("joint")}
    children = {j.find("child").get("link"): j for j in joints.values()}
    roots = [n for n in links if n not in children]
    if roots != ["body"]:
        problems.append("root links %s (expected ['body'])" % roots)
    for n, j in joints.items():
        if j.get("type") == "revolute":
            lim = j.find("limit")
            if j.find("axis") is None or lim is None or j.find("dynamics") is None:
                problems.append("%s: revolute joint needs axis, limit and dynamics" % n)
            elif not (float(lim.get("lower")) < float(lim.get("upper")) and float(lim.get("effort")) > 0
                      and float(lim.get("velocity")) > 0):
                problems.append("%s: bad limit" % n)
        elif j.get("type") != "fixed":
            problems.append("%s: unexpected joint type %s" % (n, j.get("type")))
    # Legs from robot.yaml: the joint chain from the body to the foot in the given order.
    q = rounded_pose(rb)
    for leg in rb.legs:
        chain, link = [], leg["foot_link"]
        if link not in children or children[link].get("type") != "fixed":
            problems.append("%s: foot link must hang on a fixed joint" % leg["name"])
        while link in children:
            j = children[link]
            if j.get("type") == "revolute":
                chain.append(j.get("name"))
            link = j.find("parent").get("link")
        chain.reverse()
        if chain != leg["joints"]:
            problems.append("%s: joint chain %s != %s" % (leg["name"], chain, leg["joints"]))
        for jn in leg["joints"]:
            lim = joints[jn].find("limit")
            if not float(lim.get("lower")) <= q[jn] <= float(lim.get("upper")):
                problems.append("%s: stand angle %.3f outside the limits" % (jn, q[jn]))
    return problems, total


def run_check_urdf(path):
    exe = shutil.which("check_urdf")
    if not exe:
        print("   check_urdf not installed (apt-get install -y liburdfdom-tools): skipped")
        return []
    res = subprocess.run([exe, path], capture_output=True, text=True)
    if res.returncode != 0 or "Successfully Parsed" not in res.stdout:
        return ["check_urdf failed:\n" + res.stdout + res.stderr]
    print("   check_urdf: OK (%s)" % res.stdout.splitlines()[1].strip())
    return []


def check_robot(rb, a, udir):
    problems = []
    for n, err in a["errors"].items():
        if abs(err) > 1e-3:
            problems.append("%s: foot bottom %.4f m off the ground plane" % (n, err))
    if a["max_ratio"] > TORQUE_RATIO_LIMIT:
        problems.append("static torque ratio %.3f above %.2f" % (a["max_ratio"], TORQUE_RATIO_LIMIT))
    if a["ssm"] < 0.1:
        problems.append("stand pose static stability margin %.3f m too small" % a["ssm"])
    # Every joint has a drive class of the power model, strong enough for its effort limit.
    for leg in rb.legs:
        for jn in leg["joints"]:
            try:
                _, d = drive_of(rb, jn)
            except KeyError:
                problems.append("%s: no drive class in POWER" % jn)
                continue
            if d["peak_nm"] < 0.9 * rb.joint(jn).effort:
                problems.append("%s: drive peak %.1f N m below 90 %% of the effort limit %.1f N m"
                                % (jn, d["peak_nm"], rb.joint(jn).effort))
    urdf = os.path.join(udir, "robot.urdf")
    p, total = check_urdf_file(urdf, rb, rb.total_mass())
    problems += p
    print("   URDF re-read: total mass %.3f kg, inertia tensors positive definite + triangle inequality: %s"
          % (total, "OK" if not p else "FAILED"))
    problems += run_check_urdf(urdf)
    return problems


# ----------------------------------------------------------------------------------------------
# README
# ----------------------------------------------------------------------------------------------


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def robot_section(rb, a, title, intro, conventions):
    e = rb.yaml_extra
    body = rb.link("body")
    out = ["## " + title, "", intro, ""]
    out += ["### Dimensions and masses", ""]
    bx = body.shape.dims
    out.append("Body box %.2f m long x %.2f m wide x %.2f m high, body origin at its centre. "
               "Total mass **%.2f kg**." % (bx[0], bx[1], bx[2], rb.total_mass()))
    out.append("")
    rows, seen = [], set()
    for l in rb.links:
        key = l.name.split("_", 1)[1] if "_" in l.name else l.name
        if key in seen:
            continue
        seen.add(key)
        count = 1 if l.name == "body" else len(rb.legs)
        sh = l.shape
        if sh.kind == "box":
            shape = "box %s" % " x ".join("%.3f" % d for d in sh.dims)
        elif sh.kind == "cylinder":
            shape = "cylinder r %.3f, length %.3f" % sh.dims
        else:
            shape = "sphere r %.3f" % sh.dims
        rows.append(["`%s`" % (l.name if l.name == "body" else "*_" + key), count, "%.3f" % l.mass, shape,
                     "(%s)" % ", ".join("%.3f" % c for c in l.com), l.note])
    out.append(md_table(["link", "count", "mass (kg)", "collision shape", "COM in link frame (m)", "content"], rows))
    out += ["", "### Joints", ""]
    out.append(conventions)
    out.append("")
    rows = []
    leg0 = rb.legs[0]
    for leg in rb.legs:
        for jn in leg["joints"]:
            j = rb.joint(jn)
            rows.append(["`%s`" % jn, "(%s)" % vec(j.axis), "%.2f .. %.2f" % (j.lower, j.upper),
                         "%.0f" % j.effort, "%.1f" % j.velocity, "%+.4f" % a["q"][jn]])
    out.append(md_table(["joint", "axis (joint frame)", "limits (rad)", "effort (N m)", "velocity (rad/s)",
                         "stand angle (rad)"], rows))
    out += ["", "All revolute joints have `damping=\"%s\"` N m s/rad. The drives are modelled as position "
            "servos: commanded velocity = %.0f 1/s x (target - angle), clamped to the velocity limit, torque "
            "clamped to the effort limit." % (f6(rb.joint(leg0["joints"][0]).damping), e["position_gain"]), ""]
    if e.get("physics"):
        ph = dict((k, v) for k, v, _ in e["physics"])
        out += ["Simulated at its own physics (robot.yaml `physics:`, chosen by the fidelity study of "
                "docs/physics.md): the velocity loop is a damper of %s N m s/rad rather than rigid, so a "
                "loaded joint lags its target by torque / (%s x %.0f 1/s) (about 1 mm of sag standing), "
                "and quickstep runs %s warm-started sweeps ordered from the trunk. `--physics rigid` "
                "simulates it at the defaults (rigid loop, 40 cold sweeps)."
                % (ph["servo_damping"], ph["servo_damping"], e["position_gain"], ph["iterations"]), ""]
    out += ["### Stand pose", ""]
    out.append("Body origin at **%.3f m** above the ground, body level; every foot sphere touches the ground "
               "(checked by forward kinematics, error < 1 mm). Foot sphere centres in the body frame:"
               % e["stand_height"])
    out.append("")
    out.append(md_table(["leg", "x (m)", "y (m)", "z (m)"],
                        [[n, "%+.3f" % p[0], "%+.3f" % p[1], "%+.3f" % p[2]] for n, p in a["feet"].items()]))
    ys = [p[1] for p in a["feet"].values()]
    xs = [p[0] for p in a["feet"].values()]
    out += ["", "Foot spread: %.3f m front to rear, %.3f m left to right (`body_width`). Whole-robot COM at "
            "(%.3f, %.3f, %.3f) m; static stability margin of the support polygon %.3f m."
            % (max(xs) - min(xs), max(ys) - min(ys), *a["com"], a["ssm"]), ""]
    out += ["### Static joint torques in the stand pose", ""]
    out.append("Weight %.1f N shared equally by the stance feet, tau = J^T f with f = (0, 0, -m g / n) the force "
               "a foot pushes onto the ground; the weight of the leg segments themselves is neglected (it is "
               "carried by the feet too and slightly relieves the joints, so the figures are conservative). "
               "The last column is the ratio for all feet on the ground; the script requires it to stay below "
               "%.0f %%." % (rb.total_mass() * G, TORQUE_RATIO_LIMIT * 100))
    out.append("")
    rows = []
    for leg in rb.legs:
        for jn in leg["joints"]:
            tr = a["tau_red"].get(jn)
            eff = rb.joint(jn).effort
            rows.append(["`%s`" % jn, "%+.2f" % a["tau_all"][jn], "%+.2f" % tr if tr is not None else "swing",
                         "%.0f" % eff, "%.3f" % (abs(a["tau_all"][jn]) / eff)])
    out.append(md_table(["joint", "all feet (N m)", a["reduced_name"] + " (N m)", "effort (N m)",
                         "ratio (all feet)"], rows))
    out += ["", "Maximum ratio **%.3f**." % a["max_ratio"], ""]
    out += power_section_md(rb, a)
    out += ["### Range sensors", ""]
    out += e.get("range_sensors_md", [])
    out += [""]
    out += ["### Sensors, contacts", ""]
    out.append("Sensor noise, contact parameters and the tip-over limits (roll/pitch %d/%d deg) are listed in "
               "`%s/robot.yaml`." % (e["tip_over"][0], e["tip_over"][1], rb.name))
    out.append("")
    return "\n".join(out)


# Figures measured with the C++ power model: `ebba walk --robot R --track flat --velocity V
# --duration 60 [--behavior FILE]` (its `energy` block; seed 0). They cannot be computed here:
# rerun the commands and update this table when the power model, the drives or the locomotion
# change. Rows: (behavior, behavior file or None, velocity command, measured dict).
MEASURED = {
    "hexapod": [
        ('standing', None, '0,0,0', {'mean_power_w': 148.9, 'wh_per_m': None, 'velocity': 0.0, 'terms_w': {'copper': 51.8, 'drive_electronics': 48.0, 'electronics': 40.0, 'friction': 3.2, 'mechanical': 5.9}, 'before_power_w': 45.0, 'before_wh_per_m': None}),
        ('default tripod', None, '0.1,0,0', {'mean_power_w': 298.3, 'wh_per_m': 0.825, 'velocity': 0.1, 'terms_w': {'copper': 171.4, 'drive_electronics': 48.0, 'electronics': 40.0, 'friction': 18.1, 'mechanical': 20.8}, 'before_power_w': 64.4, 'before_wh_per_m': 0.178}),
        ('`hexapod_climb.yaml` (ripple, shipped)', 'hexapod_climb.yaml', '0.1,0,0', {'mean_power_w': 306.1, 'wh_per_m': 0.85, 'velocity': 0.1, 'terms_w': {'copper': 164.4, 'drive_electronics': 48.0, 'electronics': 40.0, 'friction': 25.1, 'mechanical': 28.7}, 'before_power_w': 69.0, 'before_wh_per_m': 0.19}),
        ('`hexapod_cautious.yaml` (slow wave gait)', 'hexapod_cautious.yaml', '0.05,0,0', {'mean_power_w': 212.6, 'wh_per_m': 1.187, 'velocity': 0.05, 'terms_w': {'copper': 101.0, 'drive_electronics': 48.0, 'electronics': 40.0, 'friction': 11.8, 'mechanical': 11.9}, 'before_power_w': 51.7, 'before_wh_per_m': 0.283}),
        ('`hexapod_fast.yaml` (1.2 s tripod)', 'hexapod_fast.yaml', '0.15,0,0', {'mean_power_w': 348.1, 'wh_per_m': 0.642, 'velocity': 0.151, 'terms_w': {'copper': 203.6, 'drive_electronics': 48.0, 'electronics': 40.0, 'friction': 27.4, 'mechanical': 29.1}, 'before_power_w': 70.6, 'before_wh_per_m': 0.13}),
    ],
    "quadruped": [
        ('standing', None, '0,0,0', {'mean_power_w': 90.4, 'wh_per_m': None, 'velocity': 0.0, 'terms_w': {'copper': 12.3, 'drive_electronics': 32.0, 'electronics': 45.0, 'friction': 0.6, 'mechanical': 0.5}, 'before_power_w': 43.0, 'before_wh_per_m': None}),
        ('default single-leg walk', None, '0.05,0,0', {'mean_power_w': 255.0, 'wh_per_m': 1.377, 'velocity': 0.051, 'terms_w': {'copper': 109.2, 'drive_electronics': 32.0, 'electronics': 45.0, 'friction': 26.6, 'mechanical': 42.2}, 'before_power_w': 83.6, 'before_wh_per_m': 0.143}),
        ('`quadruped_trot.yaml` (shipped)', 'quadruped_trot.yaml', '0.1,0,0', {'mean_power_w': 390.5, 'wh_per_m': 0.924, 'velocity': 0.117, 'terms_w': {'copper': 217.0, 'drive_electronics': 32.0, 'electronics': 45.0, 'friction': 36.5, 'mechanical': 60.1}, 'before_power_w': 113.5, 'before_wh_per_m': 0.15}),
    ],
}
MEASURED_NOTE = ("`energy` of `ebba walk --robot R --track flat --velocity V --duration 60 [--behavior "
                 "resources/behaviors/FILE]`, Wh/m per metre of net displacement; the former model, 35 W (hexapod) "
                 "or 40 W (quadruped) + 0.03 W/(N m)^2 x tau^2 + positive tau w, measured the same way, for "
                 "comparison")


def power_section_md(rb, a):
    pw, sc = POWER[rb.name], SCORING[rb.name]
    out = ["### Power model (thesis 3.4, eq. 3.14)", ""]
    out.append("P = %s W central electronics (%s) + per joint: joint electronics e + max(0, tau w) / eta "
               "+ R (tau / (k_t N eta))^2 + tau_0 N |w|. Drive classes:" % (fy(pw["electronics_w"]),
                                                                          pw["electronics_note"]))
    out.append("")
    rows = []
    for name, suffixes, d in pw["drives"]:
        rows.append(["`%s`" % name, ", ".join("`*_%s`" % x for x in suffixes), fy(d["electronics_w"]),
                     fy(d["torque_constant_nm_per_a"]), fy(d["resistance_ohm"]), fy(d["gear_ratio"]),
                     fy(d["gear_efficiency"]), fy(d["no_load_torque_nm"]), "%.4f" % copper_coefficient(d),
                     "%.0f" % d["peak_nm"], d["source"]])
    out.append(md_table(["class", "joints", "e (W)", "k_t (N m/A)", "R (ohm, hot)", "N", "eta", "tau_0 (N m)",
                         "R/(k_t N eta)^2 (W/(N m)^2)", "peak (N m)", "datasheet class"], rows))
    out += ["", "R is the datasheet's 25 C terminal resistance raised to a winding temperature of %.0f C "
            "(+%.0f %%), eta = %.2f the harmonic drive's efficiency at the partial load and low speed of walking "
            "(catalog: 70-80 %% at rated torque, 40-60 %% at 10-30 %% of it); these two factors are the calibrated "
            "ones (above). Peak: the drive's peak output torque (motor peak x N x 0.75, at most the gear's "
            "repeated peak), checked against the URDF effort limit." % (
                WINDING_TEMPERATURE_C, 100 * (hot_resistance(1.0) - 1.0), GEAR_EFFICIENCY)]
    n = sum(len(l["joints"]) for l in rb.legs)
    base = pw["electronics_w"] + sum(d["electronics_w"] * len(drive_joints(rb, sx)) for _, sx, d in pw["drives"])
    out += ["", "Constant part (electronics of the body and of the %d joints): %.1f W. At rest in the stand pose "
            "(static torques above, copper losses only): all feet %.1f W, %s %.1f W." % (
                n, base, a["power_stand"], a["reduced_name"], a["power_red"]), ""]
    rows = []
    for behavior, path, vel, m in MEASURED[rb.name]:
        t = m["terms_w"]
        whpm = m.get("wh_per_m")
        eff = "-" if whpm is None else "%.0f %%" % (100 * normalize(whpm, sc["efficiency_wh_per_m"]))
        before = "%.0f W" % m["before_power_w"]
        if m.get("before_wh_per_m") is not None:
            before += ", %.2f Wh/m" % m["before_wh_per_m"]
        rows.append([behavior, "`%s`" % vel, "%.3f" % m["velocity"], "%.0f" % m["mean_power_w"],
                     "-" if whpm is None else "%.2f" % whpm, eff,
                     "%.0f / %.0f / %.0f / %.0f / %.0f" % (t["electronics"], t["drive_electronics"], t["mechanical"],
                                                         t["copper"], t["friction"]), before])
    if rows:
        out.append("Measured on `flat` (60 s from standing, seed 0; %s):" % MEASURED_NOTE)
        out.append("")
        out.append(md_table(["behavior", "--velocity", "velocity (m/s)", "mean power (W)", "Wh/m",
                             "efficiency score", "electronics / joint electronics / mechanical / copper / no-load (W)",
                             "former model"], rows))
        out.append("")
    text = "Scoring limits (`scoring`, thesis 5.3.1): efficiency 100 %% at %s Wh/m or less, 0 %% at %s Wh/m or more" % (
        fy(sc["efficiency_wh_per_m"][0]), fy(sc["efficiency_wh_per_m"][1]))
    if "power_w" in sc:
        text += "; power variant %s W (100 %%) to %s W (0 %%)" % (fy(sc["power_w"][0]), fy(sc["power_w"][1]))
    out += [text + ". " + SCORING_NOTE[rb.name], ""]
    return out


HEX_INTRO = (
    "Directory `resources/robots/hexapod/`. Modelled after DFKI's SpaceClimber (thesis 3.2): six legs with "
    "four joints each, a 23 kg robot whose legs carry their own drives (brushless DC motor + harmonic drive "
    "per joint, local position control), point feet and the electronics, batteries and sensor head in the "
    "body. The leg segment lengths are coxa 0.07 m, femur 0.18 m, tibia 0.18 m, tarsus 0.10 m (joint axis to "
    "foot sphere centre), foot sphere radius 0.02 m. Hips sit on the long sides of the body at x = +0.20, 0, "
    "-0.20 m, y = +-0.15 m; the front legs point 30 deg forward, the middle legs straight sideways, the rear "
    "legs 30 deg backward (mount yaw +-60, +-90, +-120 deg). Leg order: fl, fr, ml, mr, rl, rr.")

HEX_CONV = """Joint frames of one leg (the *leg frame*): origin at the hip on the body, rotated about the body
z axis by the mount yaw, so that the leg frame x axis points outward along the zero-angle leg, z is up and
y = z x x. All six legs share this frame layout; left and right legs are mirror images:

* **zero pose**: all angles 0 = leg stretched horizontally outward along the mount direction, foot at the
  hip height (z = 0 in the body frame). Reach of the stretched leg from the coxa axis: 0.53 m.
* **coxa** (yaw, axis -z on the left legs, +z on the right legs): a **positive** angle swings the foot
  **forward** (towards +x of the body) on both sides.
* **femur, tibia, tarsus** (pitch, axis (0, -1, 0) of the leg frame, the same on both sides): a
  **positive** angle rotates the distal part **upward** (positive femur lifts the leg). The pitch angles add
  up: the absolute direction of the tibia in the leg plane is femur + tibia, of the tarsus femur + tibia +
  tarsus (0 = horizontal outward, -pi/2 = pointing straight down).
* The stand pose has the knee up (spider-like: femur raised, tibia bent down, tarsus vertical)."""

QUAD_INTRO = (
    "Directory `resources/robots/quadruped/`. Modelled after DFKI's Charlie (thesis 3.2): an ape-like "
    "quadruped with active ankles. Each leg has hip abduction/adduction, hip pitch, knee (elbow on the front "
    "legs) and ankle pitch; Charlie's active spine is **not** modelled (the body is one rigid link), nor are "
    "the head and the other of Charlie's 39 DOF. Segments: hip abduction link 0.04 m lateral offset, thigh "
    "0.18 m, shank 0.18 m, ankle segment 0.08 m (ankle axis to foot sphere centre), foot sphere radius "
    "0.025 m. Hips at x = +-0.28 m, y = +-0.125 m. The stand pose follows the thesis' Table 7.1 defaults: "
    "body height 0.42 m (`body_shift_z`: Table 7.1 varies it over 0.40 .. 0.44; the limits reach down to 0.30 m, where the bent legs keep room to step down and up, as the DRC track needs), front-to-rear foot distance 0.55 m (`step_base_x`). "
    "Leg order: fl, fr, rl, rr.")

QUAD_CONV = """Joint frames: all joint frames of a leg are parallel to the body frame (no rotation in the
origins):

* **zero pose**: all angles 0 = leg hanging straight down below the hip (foot sphere centre
  0.44 m below the hip pitch axis, 0.04 m outward of the hip).
* **hip_abad** (roll, axis +x on the left legs, -x on the right legs): a **positive** angle moves the foot
  **outward** (abduction) on both sides.
* **hip_pitch, knee, ankle** (pitch, axis (0, -1, 0), the same on all legs): a **positive** angle swings
  the distal part **forward** (towards +x). The pitch angles add up: the absolute direction of the shank is
  hip_pitch + knee, of the ankle segment hip_pitch + knee + ankle (0 = straight down).
* Front legs bend like elbows (knee joint behind the hip-foot line, knee angle >= 0, limits -0.1 .. 2.4);
  rear legs bend like knees (knee in front, knee angle <= 0, limits -2.4 .. 0.1). The stand pose keeps the
  ankle segment vertical."""


def readme_text(sections):
    head = """# Robot models

<!-- Generated by tools/gen_robots.py - do not edit by hand; edit the script and rerun it. -->

EBBA ships two robots. Each folder holds a `robot.urdf` (kinematics, masses, inertias, collision shapes,
joint limits) and a `robot.yaml` (leg list, stand pose, servo, power, sensor noise, contact and tip-over
parameters) read by the simulator. Both are generated, together with this page, by
`python3 tools/gen_robots.py`, which also checks them (run it with `--check` to verify the committed files
without writing; needs only the Python 3 standard library, plus `check_urdf` from the Debian package
`liburdfdom-tools` if installed).

Common conventions:

* Units: m, kg, rad, N m, rad/s. Body frame: x forward, y left, z up, origin at the centre of the body box.
  The root link is `body`.
* Links: every moving link has its COM at the centre of its uniform collision shape (mid-segment for leg
  segments) and the inertia tensor of that solid shape with the link's mass. Collision shapes are boxes,
  cylinders (rotated with the origin rpy to lie along the segment) and spheres; visuals mirror them.
* Feet: a `*_foot` link on a fixed joint at the end of the last segment, whose sphere collision is the
  foot (point contact). The foot force sensor and the contact parameters `contact.foot` refer to it.
* Each leg in `robot.yaml` lists its joints from the body to the foot; the leg order is the leg index used
  everywhere (gait generator, plots): front to rear, left before right.
* Joint limits: `effort` is the drive's peak output torque, `velocity` its maximum output speed. The
  static torques needed to hold the stand pose stay below 40 % of the effort limit (tables below).
* Power model (thesis 3.4, the `power` feature of eq. 3.14: "the overall power needed by all joints as
  well as all sensor and processing units"), in `robot.yaml` `power`: the central electronics plus, per
  joint, the drive class it belongs to, a brushless DC motor on a harmonic drive with its own joint
  electronics, as SpaceClimber's and Charlie's joints are built (thesis 3.2). Per joint at output torque
  tau and speed w: joint electronics `e` + mechanical power through the gear max(0, tau w) / eta (braking
  is dissipated in the drive, not regenerated) + copper losses R I^2 with I = tau / (k_t N eta) + no-load
  losses tau_0 N |w|. The values are datasheet-class figures of the motor and gear sizes that reach the
  joint's effort limit (the script checks it); two uncertain factors, the gear efficiency at partial load
  and the winding temperature, are calibrated against SpaceClimber's figures in the thesis (5.3.1: walking
  at 150 to 300 W, 0.7 Wh/m its standard efficiency) within their physical ranges. Figures per behavior:
  the robots' sections below.
* Scoring limits (thesis 5.3.1), in `robot.yaml` `scoring`: the energy a robot spends per metre is the
  robot's, so its efficiency limits live here, not in the track files (a track that sets them is an error
  saying so). A robot without `scoring.efficiency_wh_per_m` loads and walks, but a run of it cannot be
  scored: `ebba run`, `ebba record` and the station stop with an error naming its `robot.yaml` and the
  field.

### `robot.yaml`: `power` and `scoring`

```yaml
power:
  electronics_w: 40.0              # central electronics (W), default 0
  drives:                          # drive classes by name; every driven joint in exactly one
    femur:
      joints: [fl_femur, fr_femur]  # driven joints of the URDF
      electronics_w: 2.0            # per joint: joint controller, driver, sensors (W), default 0
      torque_constant_nm_per_a: 0.08  # k_t (> 0, required)
      resistance_ohm: 3.35          # terminal resistance R at winding temperature (>= 0, default 0)
      gear_ratio: 100               # N (> 0, required)
      gear_efficiency: 0.5          # eta in (0, 1] (required)
      no_load_torque_nm: 0.025      # motor + gear no-load running torque at the motor (>= 0, default 0)
scoring:
  efficiency_wh_per_m: [0.7, 1.4]  # [Wh/m scoring 100 %, Wh/m scoring 0 %]; needed to score a run
  power_w: [150, 300]              # optional: the power variant [W scoring 100 %, W scoring 0 %]
```

Without a `power` section the robot spends nothing (test robots). Errors name the file, the line and the
field, e.g. `robot.yaml:57: field 'power.drives': driven joint 'fl_coxa' has no drive class`; the former
`copper_loss_w_per_nm2` is rejected with a pointer to `power.drives`.

### `robot.yaml`: the follower's hold (`follower`)

`follower: {hold_cycles: C}` (0 - 10, default 0.5) is how many step cycles the trajectory follower holds each
of its commands for (plus the behavior blend) while no experience is kept: autonomous runs without learning
and fixed behaviors walked for their score (`ebba run`, `ebba walk --follow-path`, `ebba experiment`).
Recording and learning always hold 2 cycles, so that whole cycles of one behavior are evaluated, and
`--follow-hold C` overrides the robot's. Each command change blends the behavior anew; the hexapod keeps the
default, and the quadruped declares 2: on `drc` its case-based runs fell 6 times in 5 seeds at 0.5 cycles and
once at 2 (the main README, *The follower's hold*).

### `robot.yaml`: mesh collisions (`collision_meshes`)

`collision_meshes: trimesh` (the default) collides a URDF `<collision>` mesh (STL binary or
ASCII, OBJ, PLY ASCII or binary little-endian, COLLADA: the visual scene's triangles, polylists
and polygons with the node transforms and the asset's unit; at most 2,000,000 triangles) as an
ODE trimesh;
`collision_meshes: convex_hull` by the convex hull of its vertices (an ODE convex; a flat mesh
has none and is an error), and `collision_meshes: box` by its axis-aligned bounding box in the
mesh's frame (a fitted primitive). Any other value is an error naming the field. A mesh that cannot be read is an error naming the URDF line, the link and the mesh
file's own line.

### `robot.yaml`: range sensors (`sensors.range`)

Range sensors of the simulation (`sim/range_sensor.h`), the input of the terrain map and state context of
thesis 3.5: a 2D laser scanner, fixed or tilting, or a time-of-flight depth camera. Their rays are cast
(ODE ray geometries, `dCollide`) against exactly the terrain geometries the feet touch (ground plane,
boxes, ramps, heightfields), never against the robot's own links. Range noise and dropouts come from a
generator of each sensor's own, seeded from the simulation seed; `ebba scan` writes the points as CSV and
`ebba bench scan` measures their cost.

```yaml
sensors:
  joint_position_rad: 0.0005       # ... the noise of the proprioceptive sensors, as above
  range:
    - name: head_laser             # unique, no spaces or commas (the CSV's sensor column)
      type: laser                  # laser | tof_camera
      link: body                   # mount link of the URDF
      xyz: [0.27, 0.0, 0.09]       # sensor frame on the link (m; default 0): x = centre ray, y left, z up
      rpy: [0.0, 0.0, 0.0]         # roll, pitch, yaw (rad, URDF convention; default 0)
      fov_deg: 240.0               # laser: fan width in the sensor's x-y plane, (0, 360]
      resolution_deg: 0.352        # laser: angle between rays (rays = floor(fov / resolution) + 1)
      tilt: {min_deg: 5.0, max_deg: 60.0, rate_hz: 0.25}  # laser, optional: nodding about y
      rate_hz: 10.0                # scans (images) per simulated second, (0, 1000]
      range_m: [0.06, 4.0]         # [min, max]: surfaces outside give no return
      noise_sigma_m: 0.005         # Gaussian range noise along the ray: sigma = noise_sigma_m
      noise_sigma_per_m: 0.005     #   + noise_sigma_per_m * range (both default 0)
      dropout: 0.01                # probability of no return per ray, [0, 0.99] (default 0)
    - name: head_tof
      type: tof_camera
      link: body
      fov_deg: [43.6, 34.6]        # camera: [horizontal, vertical], each in (0, 170)
      image: [88, 72]              # camera: [width, height] pixels (pinhole through pixel centres)
      rate_hz: 2.5
      range_m: [0.1, 5.0]
```

The tilt is a triangle wave from `min_deg` to `max_deg` (positive: looking down) and back `rate_hz` times a
second; every ray of one scan uses the tilt at the scan's time. Every field is checked: an unknown key (or
a key of the other sensor type), a missing field, a value outside its range, an unknown link or a repeated
name is an error naming the file, the line and the field, e.g.
`robot.yaml:91: field 'sensors.range[0].dropout': must be in [0, 0.99] (a probability)`.

"""
    return head + "\n".join(sections)


# ----------------------------------------------------------------------------------------------
# Main
# ----------------------------------------------------------------------------------------------


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", help="check the committed files, write nothing")
    args = ap.parse_args()

    robots = [(build_hexapod(), "Hexapod (SpaceClimber-like)", HEX_INTRO, HEX_CONV),
              (build_quadruped(), "Quadruped (Charlie-like)", QUAD_INTRO, QUAD_CONV)]
    files, sections, analyses = {}, [], []
    for rb, title, intro, conv in robots:
        a = analyse(rb)
        analyses.append(a)
        udir = os.path.join(OUT_DIR, rb.name)
        files[os.path.join(udir, "robot.urdf")] = urdf_text(rb)
        files[os.path.join(udir, "robot.yaml")] = yaml_text(rb)
        sections.append(robot_section(rb, a, title, intro, conv))
    files[os.path.join(OUT_DIR, "README.md")] = readme_text(sections)

    problems = []
    for path, text in files.items():
        rel = os.path.relpath(path, ROOT)
        if args.check:
            try:
                with open(path) as fh:
                    if fh.read() != text:
                        problems.append("%s is out of date: rerun tools/gen_robots.py" % rel)
            except FileNotFoundError:
                problems.append("%s is missing" % rel)
        else:
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as fh:
                fh.write(text)
            print("wrote", rel)

    for (rb, *_), a in zip(robots, analyses):
        print_report(rb, a)
        if os.path.exists(os.path.join(OUT_DIR, rb.name, "robot.urdf")):
            problems += ["%s: %s" % (rb.name, p) for p in check_robot(rb, a, os.path.join(OUT_DIR, rb.name))]
    if problems:
        print("\nPROBLEMS:\n  " + "\n  ".join(problems))
        return 1
    print("\nall checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
