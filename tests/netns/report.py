#!/usr/bin/env python3
"""Reads a teleop-monitor --report JSON for the two-host test, in one call per phase
(python's start-up is slow on a loaded machine).

    report.py REPORT PHASE

prints a summary line per command/state topic (prefixed with PHASE) on stderr, and on
stdout one `KEY VALUE` line per figure, KEY being TOPIC:FIELD with TOPIC the part after
"teleop/" (hand/state) and FIELD one of samples, lost, p50, p99, max, count (latency, ms)
or status.NAME; a status never seen is absent (read it as 0).
"""
import json
import sys


def main() -> int:
    path, phase = sys.argv[1:3]
    with open(path, encoding="utf-8") as f:
        report = json.load(f)
    for t in report["topics"]:
        name = t["topic"].removeprefix("teleop/")
        lat = t["latency_ms"]
        figures = {"samples": t["samples"], "lost": t["lost"], "count": lat["count"],
                   "p50": lat["p50"], "p99": lat["p99"], "max": lat["max"]}
        figures.update({f"status.{k}": v for k, v in t.get("status", {}).items()})
        for key, value in figures.items():
            print(f"{name}:{key} {value:.1f}" if isinstance(value, float) else f"{name}:{key} {value}")
        if name in ("glove", "wrist"):
            continue
        status = " ".join(f"{k} {v}" for k, v in t.get("status", {}).items())
        print(f"  {phase:<6} {t['topic']:<20} samples {t['samples']:>5} lost {t['lost']:>3}"
              f"  latency p50 {lat['p50']:8.1f} p99 {lat['p99']:8.1f} max {lat['max']:8.1f} ms"
              f" (n={lat['count']}){'  status ' + status if status else ''}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
