#!/usr/bin/env python3
"""The evolved controller outside gaitevo: a numpy reference of `gaitevo export --controller`'s
JSON (issue 15). Runs the Elman network (mirrored or not) and the output low-pass over the
recorded inputs of the file's "trace", then the output mapping, the balance reflex (from the
recorded torso rotation, angular velocity, CoM velocity and contacts), the steering reflex
(from the recorded goal and ray inputs and contacts) and the servo law (from
the recorded joint angles), and compares outputs, targets and servo speeds with the recorded ones.
It also recomputes every input it can from the recorded state (contacts, hinge angles, hip
rates, heading, torso tilt and its rates, the clock) by the file's input definitions and
compares them with the inputs the controller read.

usage: scripts/controller_reference.py CONTROLLER.json [--tolerance 1e-12]
Exit 0 when every output is within the tolerance, 1 otherwise, 2 for a file without a trace.
"""
import argparse
import json
import math
import sys

try:
    import numpy as np
except ImportError:
    sys.exit(print("controller_reference: needs numpy (Debian: apt-get install python3-numpy; run it with "
                   "/usr/bin/python3)", file=sys.stderr) or 2)


def sigmoid(c, alpha):
    return 2.0 / (1.0 + np.exp(-alpha * c)) - 1.0


class Elman:
    def __init__(self, net):
        self.alpha = net["alpha"]
        self.w_in, self.w_ctx = np.array(net["w_in"]), np.array(net["w_ctx"])
        self.b_h, self.w_out, self.b_o = np.array(net["b_h"]), np.array(net["w_out"]), np.array(net["b_o"])
        self.context = np.zeros(len(self.b_h))

    def step(self, x):
        hidden = sigmoid(self.w_in @ x + self.w_ctx @ self.context + self.b_h, self.alpha)
        self.context = hidden
        return sigmoid(self.w_out @ hidden + self.b_o, self.alpha)


class Controller:
    """Inputs in the file's order -> one output per axis (after the low-pass)."""

    def __init__(self, c):
        net = c["network"]
        self.left = Elman(net)
        self.mirrored = net["mirrored"]
        self.right = Elman(net) if self.mirrored else None
        self.mirror = np.array([i["mirror"] for i in c["inputs"]])
        self.mirror_sign = np.array([i["mirror_sign"] for i in c["inputs"]])
        self.axes = c["outputs"]["axes"]
        self.left_axes = [k for k, a in enumerate(self.axes) if a["side"] == 0]
        tau = c["outputs"]["low_pass_tau_s"]
        self.smooth = 1.0 - math.exp(-c["time_steps"]["control_dt_s"] / tau) if tau > 0 else 1.0
        self.tau = tau
        self.out = np.zeros(len(self.axes))

    def act(self, x):
        x = np.asarray(x)
        o = self.left.step(x)
        raw = np.zeros(len(self.axes))
        if not self.mirrored:
            raw[:] = o
        else:
            o_r = self.right.step(self.mirror_sign * x[self.mirror])
            for j, k in enumerate(self.left_axes):
                raw[k] = o[j]
                raw[self.axes[k]["mirror"]] = o_r[j]
        if self.tau > 0:
            self.out = self.out + self.smooth * (raw - self.out)
        else:
            self.out = raw
        return self.out

    def targets(self, mapping):
        """The joint targets before the balance reflex, rad."""
        t = []
        for o, a in zip(self.out.tolist(), self.axes):
            if mapping == "range":
                t.append(a["min_rad"] + 0.5 * (o + 1) * (a["max_rad"] - a["min_rad"]))
            else:
                t.append(a["rest_rad"] + (o * (a["max_rad"] - a["rest_rad"]) if o >= 0 else o * (a["rest_rad"] - a["min_rad"])))
        return t


def clamp1(x):
    return min(max(x, -1.0), 1.0)


def torso_angles(R, heading):
    """pitch, roll of the torso (the reflex's and the tilt inputs' formulas)."""
    if heading:
        yaw = math.atan2(R[3], R[0])
        return (math.atan2(math.cos(yaw) * R[2] + math.sin(yaw) * R[5], R[8]),
                math.atan2(math.sin(yaw) * R[2] - math.cos(yaw) * R[5], R[8]))
    return math.atan2(R[2], R[8]), math.atan2(-R[5], R[8])


def pitch_rate(R, w):
    return R[1] * w[0] + R[4] * w[1] + R[7] * w[2]


def roll_rate(R, w):
    return R[0] * w[0] + R[3] * w[1] + R[6] * w[2]


class Reflex:
    """The balance reflex: nudges each side's hip flexion and abduction targets."""

    def __init__(self, c):
        r = c["reflex"]
        self.active = r["active"]
        self.kp, self.kd, self.kv, self.heading = r["posture_kp"], r["posture_kd"], r["step_kv"], r["heading_frame"]
        self.axes = c["outputs"]["axes"]
        find = lambda role, side: next(k for k, a in enumerate(self.axes) if a["role"] == role and a["side"] == side)
        self.flex = [find("hip_flexion", s) for s in (0, 1)]
        self.abd = [find("hip_abduction", s) for s in (0, 1)]

    def nudge(self, t, k, d):
        a = self.axes[k]
        t[k] = min(max(t[k] + d, a["min_rad"]), a["max_rad"])

    def apply(self, t, R, w, v, touch):
        if not self.active:
            return t
        pitch, roll = torso_angles(R, self.heading)
        if self.heading:
            yaw = math.atan2(R[3], R[0])
            v_fwd = math.cos(yaw) * v[0] + math.sin(yaw) * v[1]
            v_left = -math.sin(yaw) * v[0] + math.cos(yaw) * v[1]
        else:
            v_fwd, v_left = v[0], v[1]
        p_rate, r_rate = pitch_rate(R, w), roll_rate(R, w)
        for side in (0, 1):
            away = 1.0 if side == 0 else -1.0
            if touch[side]:
                df = -(self.kp * pitch + self.kd * p_rate)
                da = away * (self.kp * roll + self.kd * r_rate)
            else:
                df = self.kv * v_fwd
                da = away * self.kv * v_left
            self.nudge(t, self.flex[side], df)
            self.nudge(t, self.abd[side], da)
        return t


def proximity(x, i):
    """What ray input i reads as a proximity: 0 (nothing within its length) to 1 (at the torso)."""
    return (x[i] + 1.0) / 2.0


class Steering:
    """The steering reflex: nudges each side's hip rotation target toward the goal, away from rays."""

    def __init__(self, c):
        r = c.get("steering", {"active": False})
        self.active = r["active"]
        if not self.active:
            return
        self.kh, self.ka, self.max = r["steer_gain"], r["avoid_gain"], math.radians(r["steer_max_deg"])
        rate = r.get("steer_rate_deg_s", 0.0)
        self.step = math.radians(rate) * c["time_steps"]["control_dt_s"] if rate > 0 else math.inf
        self.turn = 0.0
        tau = r.get("steer_yield_s", 0.0)
        self.decay = math.exp(-c["time_steps"]["control_dt_s"] / tau) if tau > 0 else None
        self.seen = [0.0, 0.0]  # left, right
        names = [d["name"] for d in c["inputs"]]
        self.goal = (names.index("goal_sin"), names.index("goal_cos")) if "goal_sin" in names else None
        self.rays = [(names.index("ray_%d" % k), a) for k, a in enumerate(r["ray_angles_rad"])]
        self.axes = c["outputs"]["axes"]
        self.rot = [next(k for k, a in enumerate(self.axes) if a["role"] == "hip_rotation" and a["side"] == s)
                    for s in (0, 1)]

    def apply(self, t, x, touch):
        if not self.active:
            return t
        e = math.atan2(x[self.goal[0]], x[self.goal[1]]) if self.goal else 0.0
        toward = self.kh * e
        if self.decay is not None:
            now = [0.0, 0.0]
            for i, a in self.rays:
                if a != 0:
                    side = 0 if a > 0 else 1
                    now[side] = max(now[side], proximity(x, i))
            self.seen = [max(self.seen[s] * self.decay, now[s]) for s in (0, 1)]
            toward *= 1.0 - self.seen[0 if toward > 0 else 1]
        away = 0.0
        for i, a in self.rays:
            side = 1.0 if a < 0 else -1.0 if a > 0 else (1.0 if e >= 0 else -1.0)
            away += proximity(x, i) * side * math.cos(a)
        asked = min(max(toward + self.ka * away, -self.max), self.max)
        self.turn = asked if math.isinf(self.step) else self.turn + min(max(asked - self.turn, -self.step), self.step)
        turn = self.turn
        for side in (0, 1):
            foot_yaw = -turn if touch[side] else turn
            k = self.rot[side]
            ax = self.axes[k]
            t[k] = min(max(t[k] + (foot_yaw if side == 0 else -foot_yaw), ax["min_rad"]), ax["max_rad"])
        return t


def input_value(c, d, t, k):
    """Input d (the file's definition) at trace step k, or None when the trace lacks its source."""
    kind, i, scale = d["kind"], d["index"], d["scale"]
    R, w = t["torso_rot"][k], t["torso_omega"][k]
    if kind == "contact":
        return 1.0 if t["touch"][k][i] else -1.0
    if kind == "hinge_angle":
        a = c["outputs"]["axes"][i]
        return clamp1(2 * (t["angles"][k][i] - a["min_rad"]) / (a["max_rad"] - a["min_rad"]) - 1)
    if kind == "hip_rate":
        return clamp1(t["rates"][k][i] * scale)
    if kind in ("heading_sin", "heading_cos"):
        yaw = math.atan2(R[3], R[0])
        return math.sin(yaw) if kind == "heading_sin" else math.cos(yaw)
    if kind in ("torso_pitch", "torso_roll"):
        pitch, roll = torso_angles(R, c["input_settings"]["heading_frame"])
        return clamp1((pitch if kind == "torso_pitch" else roll) * scale)
    if kind == "torso_pitch_rate":
        return clamp1(pitch_rate(R, w) * scale)
    if kind == "torso_roll_rate":
        return clamp1(roll_rate(R, w) * scale)
    if kind in ("clock_sin", "clock_cos"):
        phase = scale * t["time"][k]
        return math.sin(phase) if kind == "clock_sin" else math.cos(phase)
    return None  # foot angles, the goal, range rays: not in the trace


def servo(c, targets, angles):
    """speed = clamp(gain (target - angle), -max, max), rad/s."""
    g, vmax = c["servo"]["gain_per_s"], c["servo"]["max_joint_speed_rad_s"]
    return [min(max(g * (t - q), -vmax), vmax) for t, q in zip(targets, angles)]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("controller")
    p.add_argument("--tolerance", type=float, default=1e-12)
    a = p.parse_args()
    c = json.load(open(a.controller))
    if c.get("format") != "gaitevo-controller":
        sys.exit("controller_reference: %s is not a gaitevo controller file" % a.controller)
    if "trace" not in c:
        print("controller_reference: %s has no trace (gaitevo export --controller F --genome G --trace-s S)" % a.controller,
              file=sys.stderr)
        return 2
    ctrl, reflex, steering, tr = Controller(c), Reflex(c), Steering(c), c["trace"]
    mapping = c["outputs"]["mapping"]
    worst = {"outputs": 0.0, "targets": 0.0, "speeds": 0.0}
    diff = lambda got, want: float(np.max(np.abs(np.asarray(got) - np.asarray(want))))
    steps = zip(tr["inputs"], tr["outputs"], tr["torso_rot"], tr["torso_omega"], tr["com_vel"], tr["touch"],
                tr["angles"], tr["targets"], tr["speeds"])
    n = 0
    recomputed = [d["name"] for d in c["inputs"] if input_value(c, d, tr, 0) is not None] if tr["inputs"] else []
    worst["inputs"] = 0.0
    for x, out, R, w, v, touch, angles, targets, speeds in steps:
        for j, d in enumerate(c["inputs"]):
            got = input_value(c, d, tr, n)
            if got is not None:
                worst["inputs"] = max(worst["inputs"], abs(got - x[j]))
        worst["outputs"] = max(worst["outputs"], diff(ctrl.act(x), out))
        t = steering.apply(reflex.apply(ctrl.targets(mapping), R, w, v, touch), x, touch)
        worst["targets"] = max(worst["targets"], diff(t, targets))
        worst["speeds"] = max(worst["speeds"], diff(servo(c, t, angles), speeds))
        n += 1
    print("controller_reference: %d control steps, %d axes: largest difference in inputs %.3g (%d of %d recomputed "
          "from the state), outputs %.3g, targets %.3g, servo speeds %.3g (tolerance %.3g)"
          % (n, len(ctrl.axes), worst["inputs"], len(recomputed), len(c["inputs"]), worst["outputs"], worst["targets"],
             worst["speeds"], a.tolerance))
    return 0 if max(worst.values()) <= a.tolerance and n > 0 else 1

if __name__ == "__main__":
    sys.exit(main())
