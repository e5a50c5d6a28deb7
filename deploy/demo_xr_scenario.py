#!/usr/bin/env python3
"""deploy/demo.sh --xr: the emulated headset's scenario for tests/xr/xr_page_driver.py.

  demo_xr_scenario.py SCENARIO.json PAGE_URL FRAMES OUT.json

SCENARIO.json is tests/xr/demo_scenario.json (hands posed by tests/xr/posed_hand.hpp, checked
by integration_demo_xr): per pose the 25 joint positions of a hand in its own space, per step
the pose of each hand, its place, its share of the run's frames and the state teleop-xr must
reach. Writes what the page driver plays: each joint as iwer's offset matrix (the identity
rotation, column-major), FRAMES frames in all (at least 10 a step), no fault injection.
"""
import json
import sys


def hand(poses, h):
    if h is None:
        return None
    joints = [[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, y, z, 1] for x, y, z in poses[h["pose"]]]
    return {"position": h["position"], "orientation": [0, 0, 0, 1], "radius": 0.01,
            "joints": joints}


def main():
    if len(sys.argv) != 5:
        print(__doc__, file=sys.stderr)
        return 2
    source, page_url, frames, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
    with open(source) as f:
        scenario = json.load(f)
    total = sum(s["share"] for s in scenario["steps"])
    steps = [{"name": s["name"],
              "right": hand(scenario["hands"], s["right"]),
              "left": hand(scenario["hands"], s["left"]),
              "frames": max(10, round(frames * s["share"] / total)),
              "until": s["until"]} for s in scenario["steps"]]
    base = page_url.rstrip("/")
    with open(out, "w") as f:
        json.dump({"page_url": base + "/", "status_url": base + "/status", "steps": steps,
                   "faults": False}, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
