#!/usr/bin/env python3
"""The evolved controller outside gaitevo: a numpy reference of `gaitevo export --controller`'s
JSON (issue 15). Runs the Elman network (mirrored or not) and the output low-pass over the
recorded inputs of the file's "trace" and compares its outputs with the recorded ones.

usage: scripts/controller_reference.py CONTROLLER.json [--tolerance 1e-12]
Exit 0 when every output is within the tolerance, 1 otherwise, 2 for a file without a trace.
"""
import argparse
import json
import math
import sys

import numpy as np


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
        for o, a in zip(self.out, self.axes):
            if mapping == "range":
                t.append(a["min_rad"] + 0.5 * (o + 1) * (a["max_rad"] - a["min_rad"]))
            else:
                t.append(a["rest_rad"] + (o * (a["max_rad"] - a["rest_rad"]) if o >= 0 else o * (a["rest_rad"] - a["min_rad"])))
        return t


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
    ctrl = Controller(c)
    worst = 0.0
    for x, want in zip(c["trace"]["inputs"], c["trace"]["outputs"]):
        got = ctrl.act(x)
        worst = max(worst, float(np.max(np.abs(got - np.asarray(want)))))
    n = len(c["trace"]["inputs"])
    print("controller_reference: %d control steps, %d outputs each: largest difference %.3g (tolerance %.3g)"
          % (n, len(ctrl.axes), worst, a.tolerance))
    return 0 if worst <= a.tolerance and n > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
