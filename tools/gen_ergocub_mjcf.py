#!/usr/bin/python3
"""Writes models/ergocub/ergocub.xml from the reduced ergoCub facts (numbers only).

Usage: tools/gen_ergocub_mjcf.py [FACTS_JSON] [OUT_XML]
Defaults: ../shared/robot/ergocub_reduced_facts.json and models/ergocub/ergocub.xml
(relative to the project root). Standard library only; the generated XML is committed,
so neither the build nor the tests need Python.

Choices (the reasoning is in models/ergocub/README.md):
  * inertias: the `alt_inertia_ergoCubSN001` set (CAD values; the other set has Gazebo placeholders);
  * each foot is one welded `*_foot` body whose box bottom face is the sole rectangle, with the
    sole frame (site `*_sole`) on that face, so its four bottom corners are the contact vertices;
  * position servos per joint group (kp, torque limit) + joint damping and armature (reflected rotor inertia).
"""
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# group: (kp [Nm/rad], torque limit [Nm], damping [Nm s/rad], armature [kg m^2])
GROUPS = {
    "hip_pitch": (8000, 150, 200, 0.10), "hip_roll": (8000, 150, 200, 0.10),
    "hip_yaw": (4000, 80, 60, 0.06), "knee": (8000, 150, 200, 0.10),
    "ankle_pitch": (8000, 100, 300, 0.08), "ankle_roll": (6000, 60, 200, 0.06),
    "torso_pitch": (4000, 100, 100, 0.10), "torso_roll": (4000, 100, 100, 0.10),
    "torso_yaw": (2000, 60, 40, 0.06),
    "neck_pitch": (60, 10, 1, 0.01), "neck_roll": (60, 10, 1, 0.01), "neck_yaw": (60, 10, 1, 0.01),
    "shoulder_pitch": (300, 50, 6, 0.03), "shoulder_roll": (300, 50, 6, 0.03),
    "shoulder_yaw": (200, 30, 4, 0.02), "elbow": (200, 30, 4, 0.02),
}

MAX_JOINT_SPEED = 4.18879  # rad/s, 240 deg/s (ergoCub firmware jntVelMax)

# collision groups (contype, conaffinity): ground collides with all; the legs with each other; no other
# self-collision (the upper body is kept apart by the controllers' posture tasks).
GROUND, LEFT_LEG, RIGHT_LEG, UPPER = (1, 1), (2, 1 | 4), (4, 1 | 2), (8, 1)

RGBA = {"leg": "0.75 0.77 0.80 1", "foot": "0.25 0.27 0.30 1", "upper": "0.85 0.86 0.88 1",
        "joint": "0.30 0.45 0.70 1", "head": "0.20 0.22 0.25 1"}


def fmt(v):
    return " ".join(f"{x:.9g}" for x in v)


def group_of(joint):
    return joint[2:] if side_of(joint) else joint


def side_of(name):
    return name[:2] if name[:2] in ("l_", "r_") else ""


def collision(body_name):
    side = side_of(body_name)
    leg = any(k in body_name for k in ("hip", "leg", "ankle", "foot"))
    if leg:
        return LEFT_LEG if side == "l_" else RIGHT_LEG
    return UPPER


def capsule(frm, to, r, body_name, rgba, visual=False):
    ct, ca = (0, 0) if visual else collision(body_name)
    return (f'<geom type="capsule" fromto="{fmt(frm)} {fmt(to)}" size="{r}" '
            f'contype="{ct}" conaffinity="{ca}" rgba="{rgba}"/>')


# capsule radius per body (m) for the links drawn from their origin to each child origin
RADIUS = {"hip_1": 0.045, "hip_2": 0.045, "upper_leg": 0.055, "lower_leg": 0.045, "ankle_1": 0.03,
          "torso_1": 0.06, "torso_2": 0.05, "neck_2": 0.03, "neck_3": 0.03, "shoulder_1": 0.04,
          "shoulder_2": 0.04, "upper_arm": 0.04, "forearm": 0.035}


def body_geoms(b, children, facts):
    name = b["name"]
    out = []
    key = name[2:] if side_of(name) else name
    if name == "root_link":
        ct, ca = UPPER
        out.append(f'<geom type="box" pos="0 0 0.01" size="0.06 0.10 0.06" contype="{ct}" conaffinity="{ca}" '
                   f'rgba="{RGBA["upper"]}"/>')
    elif name == "chest":
        ct, ca = UPPER
        out.append(f'<geom type="box" pos="-0.02 0 0.11" size="0.09 0.12 0.11" contype="{ct}" conaffinity="{ca}" '
                   f'rgba="{RGBA["upper"]}"/>')
    elif name == "head":
        ct, ca = UPPER
        out.append(f'<geom type="sphere" pos="0.0 0 0.07" size="0.10" contype="{ct}" conaffinity="{ca}" '
                   f'rgba="{RGBA["head"]}"/>')
    elif key == "ankle_2":
        # the ankle housing is drawn but does not collide: only the sole box touches the ground
        sole = facts["frames"][name[:2] + "sole"]["xyz"]
        out.append(capsule([0, 0, 0], [sole[0] * 0.5, 0, sole[2] + 0.03], 0.03, name, RGBA["joint"], visual=True))
    elif key == "forearm":
        palm = facts["frames"][name[:2] + "hand_palm"]["xyz"]
        out.append(capsule([0, 0, 0], palm, RADIUS[key], name, RGBA["upper"]))
        ct, ca = UPPER
        out.append(f'<geom type="sphere" pos="{fmt(palm)}" size="0.045" contype="{ct}" conaffinity="{ca}" '
                   f'rgba="{RGBA["head"]}"/>')
    if key in RADIUS:
        rgba = RGBA["leg"] if collision(name) != UPPER else RGBA["upper"]
        for c in children:
            if c["name"] in ("chest", "head"):
                continue
            out.append(capsule([0, 0, 0], c["origin_xyz"], RADIUS[key], name, rgba, visual=key == "ankle_1"))
    return out


def foot_body(side, facts):
    sole_frame = facts["frames"][side + "sole"]
    rect = facts["soles"][side + "sole"]["union_rectangle_corners_xy"]
    xs = [c[0] for c in rect]
    ys = [c[1] for c in rect]
    cx, cy = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2
    hx, hy, hz = (max(xs) - min(xs)) / 2, (max(ys) - min(ys)) / 2, 0.01
    ct, ca = LEFT_LEG if side == "l_" else RIGHT_LEG
    return [
        f'<body name="{side}foot" pos="{fmt(sole_frame["xyz"])}" quat="{fmt(sole_frame["quat_wxyz"])}">',
        f'  <geom name="{side}foot" type="box" pos="{cx:.6g} {cy:.6g} {hz}" size="{hx:.6g} {hy:.6g} {hz}" mass="0" '
        f'contype="{ct}" conaffinity="{ca}" friction="1.0 0.02 0.001" rgba="{RGBA["foot"]}"/>',
        f'  <site name="{side}sole" pos="0 0 0"/>',
        f'  <site name="{side}foot_ft" pos="0 0 0"/>',
        "</body>",
    ]


def arm_ft_site(side, facts, upper_arm):
    """The arm F/T sits between shoulder roll and yaw; it is placed on the upper arm at the yaw joint side."""
    f = facts["frames"][side + "arm_ft"]
    o = upper_arm["origin_xyz"]  # upper-arm origin in shoulder_2 (origin rotation is identity)
    pos = [f["xyz"][i] - o[i] for i in range(3)]
    return f'<site name="{side}arm_ft" pos="{fmt(pos)}" quat="{fmt(f["quat_wxyz"])}"/>'


def emit_body(b, by_parent, facts, depth, lines):
    ind = "  " * depth
    name = b["name"]
    inertia = b["alt_inertia_ergoCubSN001"]
    attrs = f'name="{name}"'
    if b["parent"] is not None:
        attrs += f' pos="{fmt(b["origin_xyz"])}" quat="{fmt(b["origin_quat_wxyz"])}"'
    else:
        attrs += ' pos="0 0 0.78"'
    lines.append(f"{ind}<body {attrs}>")
    lines.append(f'{ind}  <inertial pos="{fmt(b["com"])}" mass="{b["mass"]:.9g}" '
                 f'diaginertia="{fmt(inertia["principal_moments"])}" quat="{fmt(inertia["principal_axes_quat_wxyz"])}"/>')
    if b["parent"] is None:
        lines.append(f'{ind}  <freejoint name="root"/>')
        lines.append(f'{ind}  <site name="root_link" pos="0 0 0"/>')
        lines.append(f'{ind}  <site name="imu" pos="0 0 0"/>')
    else:
        kp, tau, damp, arm = GROUPS[group_of(b["joint"])]
        lines.append(f'{ind}  <joint name="{b["joint"]}" type="hinge" axis="{fmt(b["axis"])}" limited="true" '
                     f'range="{b["limit_lower"]:.9g} {b["limit_upper"]:.9g}" damping="{damp}" armature="{arm}"/>')
    children = by_parent.get(name, [])
    for g in body_geoms(b, children, facts):
        lines.append(f"{ind}  {g}")
    if name == "chest":
        lines.append(f'{ind}  <site name="chest" pos="0 0 0"/>')
    if name.endswith("upper_arm"):
        lines.append(f"{ind}  {arm_ft_site(name[:2], facts, b)}")
    if name.endswith("ankle_2"):
        for l in foot_body(name[:2], facts):
            lines.append(f"{ind}  {l}")
    for c in children:
        emit_body(c, by_parent, facts, depth + 1, lines)
    lines.append(f"{ind}</body>")


def main():
    facts_path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "..", "shared", "robot",
                                                                     "ergocub_reduced_facts.json")
    out_path = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "models", "ergocub", "ergocub.xml")
    with open(facts_path) as f:
        facts = json.load(f)
    bodies = facts["bodies"]
    by_parent = {}
    for b in bodies:
        by_parent.setdefault(b["parent"], []).append(b)
    joints = sorted((b for b in bodies if b["q_index"] is not None), key=lambda b: b["q_index"])

    lines = [
        "<!-- Generated by tools/gen_ergocub_mjcf.py from ergocub_reduced_facts.json. Do not edit by hand. -->",
        "<!-- Facts from icub-tech-iit/ergocub-software (BSD-3-Clause); see PROVENANCE.md beside this file. -->",
        '<mujoco model="ergocub_reduced">',
        '  <compiler angle="radian" inertiafromgeom="auto"/>',
        '  <option timestep="0.001" integrator="Euler" cone="pyramidal" noslip_iterations="4"/>',
        '  <size njmax="600" nconmax="150"/>',
        # 12 x 6 facets per round surface instead of MuJoCo's 28 x 16: the same picture at this size, and half the
        # render time of the overlays' trails on a software renderer (docs/benchmarks.md, "Viewer")
        '  <visual><global offwidth="1280" offheight="960"/><quality shadowsize="2048" numslices="12" numstacks="6"/>'
        '</visual>',
        "  <asset>",
        '    <texture name="grid" type="2d" builtin="checker" rgb1="0.32 0.35 0.38" rgb2="0.42 0.45 0.48" '
        'width="512" height="512"/>',
        '    <material name="grid" texture="grid" texrepeat="20 20" reflectance="0.05"/>',
        '    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.68 0.85" rgb2="0.95 0.95 0.97" '
        'width="256" height="256"/>',
        "  </asset>",
        "  <worldbody>",
        '    <light name="sun" pos="0 0 6" dir="0.2 0.3 -1" directional="true" diffuse="0.8 0.8 0.8"/>',
        f'    <geom name="ground" type="plane" size="0 0 0.05" material="grid" contype="{GROUND[0]}" '
        f'conaffinity="{GROUND[1]}" friction="1.0 0.02 0.001"/>',
        '    <camera name="track" mode="trackcom" pos="1.6 -2.4 1.3" xyaxes="0.83 0.55 0 -0.2 0.3 0.93"/>',
    ]
    body_lines = []
    emit_body(by_parent[None][0], by_parent, facts, 2, body_lines)
    lines += body_lines
    lines.append("  </worldbody>")
    lines.append("  <actuator>")
    for b in joints:
        kp, tau, _, _ = GROUPS[group_of(b["joint"])]
        lines.append(f'    <position name="{b["joint"]}" joint="{b["joint"]}" kp="{kp}" ctrllimited="true" '
                     f'ctrlrange="{b["limit_lower"]:.9g} {b["limit_upper"]:.9g}" forcelimited="true" '
                     f'forcerange="{-tau} {tau}"/>')
    # velocity feed-forward of the servo: damping * dq_ref (the joint damping supplies -damping * dq implicitly),
    # so that servo = kp (q_ref - q) + damping (dq_ref - dq), stable at 1 kHz with large damping. Its range is
    # damping * the 240 deg/s joint speed limit: the two damping terms cancel while the joint tracks.
    for b in joints:
        _, tau, damp, _ = GROUPS[group_of(b["joint"])]
        ff = damp * MAX_JOINT_SPEED
        lines.append(f'    <motor name="{b["joint"]}_ff" joint="{b["joint"]}" ctrllimited="true" '
                     f'ctrlrange="{-ff:.6g} {ff:.6g}"/>')
    lines.append("  </actuator>")
    lines.append("  <sensor>")
    for b in joints:
        lines.append(f'    <jointpos name="enc_{b["joint"]}" joint="{b["joint"]}"/>')
    lines += [
        '    <gyro name="imu_gyro" site="imu"/>',
        '    <accelerometer name="imu_acc" site="imu"/>',
        '    <framequat name="imu_quat" objtype="site" objname="imu"/>',
    ]
    for ft in ("l_foot_ft", "r_foot_ft", "l_arm_ft", "r_arm_ft"):
        lines.append(f'    <force name="{ft}_force" site="{ft}"/>')
        lines.append(f'    <torque name="{ft}_torque" site="{ft}"/>')
    lines.append("  </sensor>")
    lines.append("</mujoco>")
    tmp = out_path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, out_path)
    print(f"wrote {out_path}")


if __name__ == "__main__":
    main()
