#!/usr/bin/env python3
"""Why a trial ended in a fall, from its trajectory (gaitevo eval --trajectory T.json).

Prints, for the frame at the fall (the one nearest fall_time_s, so a trajectory run on past
the fall with trial.stop_on_fall = false reads the same): the fall time, the torso's tilt (deg)
and height as a fraction of its start height (the tilt and height criteria of docs/MODEL.md,
"Fall"), and the smallest gap between the surface of a limb or the head (the capsules and
spheres; the feet may touch obstacles, and the torso, a box, is not measured) and a course
obstacle (boxes). A gap of about 0 with the torso upright and at height is a body touching an
obstacle (a fall whatever trial.fall_on_body_contact says); tilt above trial.fall_tilt_deg or
height below trial.fall_height_fraction is a loss of balance. Used for docs/RESULTS.md
("Courses": why the obstacle champions fall). Standard library only.

    gaitevo eval --genome G --set world.course_seed=S --set randomize.trials=0 --duration 60 --trajectory t.json
    scripts/fall_cause.py t.json
"""
import json
import math
import sys


def rotate(q, v):
    w, x, y, z = q
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
         [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
         [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    return [sum(r[i][j] * v[j] for j in range(3)) for i in range(3)]


def box_distance(p, box):
    """Distance from point p to a box (0 inside): p taken into the box's frame."""
    w, x, y, z = box["quat"]
    local = rotate([w, -x, -y, -z], [p[i] - box["pos"][i] for i in range(3)])
    out = [max(abs(c) - s / 2, 0.0) for c, s in zip(local, box["size"])]
    return math.sqrt(sum(c * c for c in out))


def nearest_obstacle(body, pose, obstacles):
    """(gap in m, obstacle) for a capsule or sphere body: its axis sampled at 41 points (a
    capsule's gap to a box corner is overstated by under 0.2 mm at 0.5 m of axis)."""
    radius = body["size"][0]
    length = body["size"][1] if body["shape"] == "capsule" else 0.0
    axis = rotate(pose[3:], [0, 0, 1])
    points = [[pose[i] + axis[i] * length * (k / 40 - 0.5) for i in range(3)] for k in range(41)]
    return min(((min(box_distance(p, o) for p in points) - radius, o) for o in obstacles),
               key=lambda t: t[0], default=(math.inf, None))


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: fall_cause.py TRAJECTORY.json")
    with open(sys.argv[1]) as f:
        t = json.load(f)
    if t.get("format") != "gaitevo-trajectory":
        sys.exit("%s: not a gaitevo trajectory (format %r)" % (sys.argv[1], t.get("format")))
    if not t["fell"]:
        print("no fall in %.2f s" % t["duration_s"])
        return
    at_fall = min(t["frames"], key=lambda f: abs(f["t"] - t["fall_time_s"]))["poses"]
    torso = t["torso"]
    up = rotate(at_fall[torso][3:], [0, 0, 1])
    tilt = math.degrees(math.acos(max(-1.0, min(1.0, up[2]))))
    height = at_fall[torso][2] / t["bodies"][torso]["start_pos"][2]
    obstacles = [g for g in t["world"]["geoms"] if g.get("role") == "obstacle" and g.get("type") == "box"]
    gap, name, box = math.inf, "-", None
    for k, body in enumerate(t["bodies"]):
        if body["is_foot"] or body["shape"] not in ("capsule", "sphere"):
            continue
        g, o = nearest_obstacle(body, at_fall[k], obstacles)
        if g < gap:
            gap, name, box = g, body["name"], o
    print("fall at %.2f s: torso tilt %.1f deg, height %.2f of its start; nearest obstacle to a limb or the "
          "head: %.2f m (%s, a box %.2f m tall)" % (t["fall_time_s"], tilt, height, gap, name,
                                                    box["size"][2] if box else float("nan")))


if __name__ == "__main__":
    main()
