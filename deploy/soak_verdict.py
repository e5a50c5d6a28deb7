#!/usr/bin/env python3
"""The verdict of deploy/soak.sh on a finished run's output folder.

    deploy/soak_verdict.py OUT MINUTES SCHEDULER

OUT holds minutes.jsonl (the monitor's per-minute reports), rss.tsv and the components' logs
(glove.log, tracker.log, mapper.log, hand-server.log, hand-sim.log, arm-server.log); MINUTES is
the soak's length; SCHEDULER is "normal" or "rt" (every component SCHED_FIFO, --rt-priority).

The control path (glove -> mapper -> hand server, tracker -> mapper -> arm server) is judged by
the components' own counts, from their exit lines, against what docs/bench.md ("What the
control path may lose") states a loaded 2-core machine may lose under each scheduler: each hop
at most LOSS_BOUND[scheduler] of what its operator source published, rounded up. A loss
within the bound passes and says so; beyond it fails, naming the hop and the count. What the
monitor alone missed is reported as the monitor's (it is no part of the control path); a topic
with no sample in a minute, a component's exit line missing, or a component's RSS grown by
1 MB or more after minute 2 fails. Prints the summary and the verdict; exit 0 on PASS, 1 on
FAIL.
"""
import json
import math
import re
import sys

# What a hop of the control path may lose on a loaded 2-core machine, as a fraction of what
# its source published (docs/bench.md, "What the control path may lose", which gives the
# measurements). Change both together.
LOSS_BOUND = {"normal": 0.001, "rt": 0.0005}
SCHEDULER_NAME = {"normal": "the normal scheduler", "rt": "SCHED_FIFO (--rt-priority)"}


def count(out, name, pattern):
    try:
        with open(f"{out}/{name}.log", errors="replace") as f:
            m = re.search(pattern, f.read())
    except OSError:
        return None
    return tuple(int(g) for g in m.groups()) if m else None


def bound_of(published, scheduler):
    return math.ceil(published * LOSS_BOUND[scheduler])


def main(argv):
    if len(argv) != 4 or argv[3] not in LOSS_BOUND:
        print("usage: soak_verdict.py OUT MINUTES normal|rt", file=sys.stderr)
        return 2
    out, minutes, scheduler = argv[1], int(argv[2]), argv[3]
    with open(f"{out}/minutes.jsonl") as f:
        lines = [json.loads(l) for l in f if l.strip()][:minutes]
    with open(f"{out}/rss.tsv") as f:
        rss = [l.rstrip("\n").split("\t") for l in f]
    head, rows = rss[0][1:], [[int(v) for v in r[1:]] for r in rss[1:]]
    failed = []
    lost = {}
    for i, m in enumerate(lines):
        for t in m["topics"]:
            lost[t["topic"]] = lost.get(t["topic"], 0) + t["lost"]
            if t["samples"] == 0:
                failed.append(f"{t['topic']}: no samples in minute {i + 1}")
    growth = {}
    if rows:
        first = 1 if len(rows) >= 2 else 0  # the end of minute 2 (the warm-up is minute 1)
        growth = {h: (rows[-1][i] - rows[first][i]) for i, h in enumerate(head)}
        for h, kb in growth.items():
            if kb >= 1024:
                failed.append(f"{h}: RSS grew {kb} kB from minute {first + 1} to {len(rows)}")
        print("RSS growth from the end of minute %d to the end, kB: %s" %
              (first + 1, ", ".join(f"{h} {kb:+d}" for h, kb in growth.items())))
    print("the monitor missed over %d min: %s" % (len(lines), ", ".join(f"{t} {n}" for t, n in lost.items())))
    print("latency percentiles: the monitor's fixed-bin histograms, within 1 % (count, min, max exact)")

    # The control path by the components' own counts (their exit lines).
    glove = count(out, "glove", r"published (\d+) samples")
    tracker = count(out, "tracker", r"published (\d+) samples")
    mapper = count(out, "mapper", r"mapped (\d+) glove samples .*? and (\d+) wrist samples; rejected (\d+) glove")
    server = count(out, "hand-server",
                   r"sent (\d+) commands \((\d+) rejected, \d+ saturated, \d+ speed-limited, "
                   r"(\d+) dropped by the rate limit of [0-9.e+]+ Hz, (\d+) pending at exit, (\d+) held back "
                   r"while bus-off, (\d+) held back while the hand was at fault, (\d+) held back for another "
                   r"host, (\d+) held back before the hand was ready, (\d+) held back before the hand reported")
    hand = count(out, "hand-sim", r"applied (\d+) commands")
    arm = count(out, "arm-server", r"received (\d+) commands")
    if None in (glove, tracker, mapper, server, hand, arm):
        failed.append("control path: a component's exit line is missing or unreadable (its log in " + out + ")")
    else:
        at_server = server[0] + sum(server[1:])  # sent, refused, dropped by the rate limit, pending or held back
        print(f"control path: glove published {glove[0]}, mapper took {mapper[0] + mapper[2]} "
              f"({mapper[2]} rejected), hand server took {at_server} ({server[0]} sent to the hand), "
              f"the hand applied {hand[0]}; tracker published {tracker[0]}, mapper mapped {mapper[1]}, "
              f"arm server received {arm[0]}")
        hops = [("glove -> mapper", glove[0] - mapper[0] - mapper[2], glove[0]),
                ("mapper -> hand server", mapper[0] - at_server, glove[0]),
                ("tracker -> mapper", tracker[0] - mapper[1], tracker[0]),
                ("mapper -> arm server", mapper[1] - arm[0], tracker[0])]
        bound = {hop: bound_of(published, scheduler) for hop, _, published in hops}
        print("control path lost: " + ", ".join(f"{hop} {n}" for hop, n, _ in hops) +
              f"; bound a hop on {SCHEDULER_NAME[scheduler]}: {LOSS_BOUND[scheduler] * 100:g} % of "
              "what its source published (" + ", ".join(f"{hop} {bound[hop]}" for hop, _, _ in hops) +
              "; docs/bench.md)")
        beyond = [(hop, n) for hop, n, _ in hops if n > bound[hop]]
        for hop, n in beyond:
            failed.append(f"control path {hop}: {n} samples lost, beyond the bound of {bound[hop]} "
                          f"({LOSS_BOUND[scheduler] * 100:g} % on {SCHEDULER_NAME[scheduler]})")
        within = [(hop, n) for hop, n, _ in hops if 0 < n <= bound[hop]]
        if within and not beyond:
            print("control path: lost " + ", ".join(f"{n} on {hop}" for hop, n in within) +
                  f", within the bound for {SCHEDULER_NAME[scheduler]}")
        if not any(n for _, n, _ in hops) and any(lost.values()):
            print("control path: nothing lost; what was missed above, only the monitor missed")
    if len(rows) < 2:
        print("note: with --minutes 1 there is no minute 2: the RSS check is over minute 1 only")
    if failed:
        print("soak: FAIL: " + "; ".join(failed))
        return 1
    print(f"soak: PASS: the control path lost no more than its bound on {SCHEDULER_NAME[scheduler]}; "
          "no component's RSS grew by 1 MB or more after warm-up")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
