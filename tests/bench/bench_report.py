#!/usr/bin/env python3
"""Analysis of a deploy/bench.sh run: bench_report.py RUN_DIR [--no-plots]

Reads what deploy/bench.sh left in RUN_DIR (the floor's and the raw Fast DDS pair's latency
CSVs, ddsperf's output, the recorded sessions of the pipeline runs, the hand server's --stats,
CPU samples, start-up stamps, Google Benchmark JSON) and writes RUN_DIR/results.json (a list, one object per
figure: name, value, unit, baseline, ratio, and baseline_of saying what the baseline is),
RUN_DIR/table.txt (printed too) and PNG latency histograms per stage (gnuplot). Every figure
is set beside a baseline measured in the same run; ratio = value / baseline (null when the
baseline is 0 or missing). Python 3 standard library only. Exit 1 with a message naming the
file on unreadable input.
"""

import csv
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys

PCTS = (50, 90, 99)

# What drives each hand in a pipeline run (deploy/bench.sh's hand_options).
HANDS = {
    "sah": "SAH hand (13 joints): paper 1, the CyberGlove operator's 22 raw counts, the hybrid mapping",
    "adapt": "ADAPT hand (12 motors): paper 2, the gesture operator's 20 joint angles, the gesture mapping "
             "(SVM + progress regression + waypoint playback)",
}
HAND_ORDER = {"sah": 0, "adapt": 1}
# pipeline-HAND-TRANSPORT-RATE (runs from before the hands were named: pipeline-TRANSPORT-RATE, SAH).
PIPELINE_DIR = re.compile(r"pipeline-(?:(sah|adapt)-)?(shm|udp)-(\d+)")


def pipeline_runs(run_dir):
    """(hand, transport, rate, folder) of each pipeline run: per transport and rate, SAH first."""
    out = []
    for entry in os.listdir(run_dir):
        m = PIPELINE_DIR.fullmatch(entry)
        if m:
            out.append((m.group(1) or "sah", m.group(2), int(m.group(3)), entry))
    return sorted(out, key=lambda x: (x[1], x[2], HAND_ORDER[x[0]]))


class BenchError(Exception):
    pass


def percentile(values, q):
    """Nearest rank on the sorted values (as teleop::Series); None when empty."""
    if not values:
        return None
    s = sorted(values)
    k = max(0, min(len(s) - 1, math.ceil(q / 100.0 * len(s)) - 1))
    return s[k]


def summary(values):
    """p50, p90, p99, max, mean, n of a list of values."""
    out = {f"p{q}": percentile(values, q) for q in PCTS}
    out["max"] = max(values) if values else None
    out["mean"] = statistics.fmean(values) if values else None
    out["n"] = len(values)
    return out


def read_csv(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise BenchError(f"{path}: cannot read: {e.strerror}")
    return rows


def column_int(rows, path, name):
    out = []
    for i, r in enumerate(rows, start=2):
        v = r.get(name)
        try:
            out.append(int(v))
        except (TypeError, ValueError):
            raise BenchError(f"{path}:{i}: column '{name}': got '{v}', expected an integer")
    return out


def wake_errors(path):
    """The timer's wake-up errors (ms) in `path` (due_ns, woke_ns), and their mean, p99 and max."""
    rows = read_csv(path)
    errs = [(w - u) / 1e6 for u, w in zip(column_int(rows, path, "due_ns"), column_int(rows, path, "woke_ns"))]
    return errs, {"mean": statistics.fmean(errs) if errs else None, "p99": percentile(errs, 99),
                  "max": max(errs) if errs else None}


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise BenchError(f"{path}: cannot read: {e.strerror}")
    except json.JSONDecodeError as e:
        raise BenchError(f"{path}:{e.lineno}: not JSON: {e.msg}")


def lost_by_seq(seqs_by_source):
    """Samples missing from each source's seq run after its first received one."""
    lost = 0
    for seqs in seqs_by_source.values():
        s = sorted(set(seqs))
        if s:
            lost += (s[-1] - s[0] + 1) - len(s)
    return lost


def ms(ns):
    return None if ns is None else ns / 1e6


class Report:
    def __init__(self, run_dir):
        self.run_dir = run_dir
        self.figures = []
        self.lines = []
        self.histograms = {}  # plot name -> [(label, values_ms)]

    def figure(self, name, value, unit, baseline, baseline_of):
        ratio = None
        if value is not None and baseline not in (None, 0):
            ratio = value / baseline
        self.figures.append({"name": name, "value": value, "unit": unit, "baseline": baseline,
                             "ratio": ratio, "baseline_of": baseline_of})

    def out(self, line=""):
        self.lines.append(line)


def fmt(v, digits=3):
    if v is None:
        return "-"
    if isinstance(v, float) and (abs(v) >= 1000 or v == int(v) and abs(v) >= 100):
        return f"{v:.0f}"
    return f"{v:.{digits}f}" if isinstance(v, float) else str(v)


def cpu_percent(run):
    """name -> CPU % of one core over the window between cpu_start.txt and cpu_end.txt."""
    def load(path):
        out = {}
        if not os.path.exists(path):
            return out
        with open(path) as f:
            for n, line in enumerate(f, start=1):
                parts = line.split()
                if len(parts) != 4:
                    raise BenchError(f"{path}:{n}: expected 'name pid ticks ns', got '{line.strip()}'")
                out[(parts[0], parts[1])] = (int(parts[2]), int(parts[3]))
        return out
    start, end = load(os.path.join(run, "cpu_start.txt")), load(os.path.join(run, "cpu_end.txt"))
    tck = os.sysconf("SC_CLK_TCK")
    out = {}
    for key, (t1, ns1) in start.items():
        if key in end:
            t2, ns2 = end[key]
            if ns2 > ns1:
                out[key[0]] = 100.0 * (t2 - t1) / tck / ((ns2 - ns1) / 1e9)
    return out


def floor_run(path):
    rows = read_csv(path)
    seq = column_int(rows, path, "seq")
    stamp = column_int(rows, path, "stamp_ns")
    recv = column_int(rows, path, "recv_ns")
    lat = [(r - s) / 1e6 for s, r in zip(stamp, recv)]
    rate = (len(recv) - 1) / ((recv[-1] - recv[0]) / 1e9) if len(recv) > 1 and recv[-1] > recv[0] else None
    return {"lat": lat, "lost": lost_by_seq({"floor": seq}), "rate": rate,
            "first_recv_ns": min(recv) if recv else None}


DDSPERF_LINE = re.compile(r"size (\d+) mean ([\d.]+)us min ([\d.]+)us 50% ([\d.]+)us "
                          r"90% ([\d.]+)us 99% ([\d.]+)us max ([\d.]+)us cnt (\d+)")


def ddsperf_run(path):
    """ddsperf ping prints round-trip figures once a second; one hop is half of each.
    Over the run: p50/p90/p99 are the medians of the per-second ones, max the largest."""
    try:
        text = open(path).read()
    except OSError as e:
        raise BenchError(f"{path}: cannot read: {e.strerror}")
    secs = [m.groups() for m in DDSPERF_LINE.finditer(text)]
    if not secs:
        return None
    col = lambda i: [float(s[i]) / 2e3 for s in secs]  # us round trip -> ms one hop
    return {"p50": statistics.median(col(3)), "p90": statistics.median(col(4)),
            "p99": statistics.median(col(5)), "max": max(col(6)),
            "n": sum(int(s[7]) for s in secs), "size": int(secs[0][0])}


def by_source(rows, path):
    out = {}
    for r, s in zip(rows, column_int(rows, path, "seq")):
        out.setdefault(r.get("source", ""), []).append(s)
    return out


def pipeline_stages(run):
    """Per-stage latencies (ms) of one pipeline run, with each stage's DDS hop count."""
    ses = os.path.join(run, "session")
    stages = []  # (chain, stage name, hops, values ms)
    topics = {}
    for t in ("glove", "wrist", "hand_command", "hand_state", "arm_command", "arm_state"):
        p = os.path.join(ses, t + ".csv")
        topics[t] = (read_csv(p), p) if os.path.exists(p) else ([], p)

    def cols(t):
        rows, p = topics[t]
        return (rows, p, column_int(rows, p, "recv_ns"), column_int(rows, p, "seq"),
                column_int(rows, p, "stamp_ns"), column_int(rows, p, "origin_stamp_ns"))

    hc_rows, hc_p, hc_recv, hc_seq, hc_stamp, hc_origin = cols("hand_command")
    hs_rows, hs_p, hs_recv, hs_seq, hs_stamp, hs_origin = cols("hand_state")
    ac_rows, ac_p, ac_recv, ac_seq, ac_stamp, ac_origin = cols("arm_command")
    as_rows, as_p, as_recv, as_seq, as_stamp, as_origin = cols("arm_state")
    hs_applied = column_int(hs_rows, hs_p, "applied_command_seq")
    as_applied = column_int(as_rows, as_p, "applied_command_seq")

    stats_path = os.path.join(run, "hand_server_stats.json")
    stats = read_json(stats_path) if os.path.exists(stats_path) else {"stages": {}}
    st = lambda k: [v / 1e6 for v in stats.get("stages", {}).get(k, [])]

    def first_states(applied, stamp, recv, origin):
        """The first state that carries each applied command (with an operator origin)."""
        seen, out = set(), []
        for a, s, r, o in zip(applied, stamp, recv, origin):
            if o != 0 and a not in seen:
                seen.add(a)
                out.append((a, s, r, o))
        return out

    hand_first = first_states(hs_applied, hs_stamp, hs_recv, hs_origin)
    arm_first = first_states(as_applied, as_stamp, as_recv, as_origin)
    hc_stamp_by_seq = dict(zip(hc_seq, hc_stamp))
    ac_stamp_by_seq = dict(zip(ac_seq, ac_stamp))

    stages.append(("hand", "glove -> mapper (command stamped)", 1,
                   [(s - o) / 1e6 for s, o in zip(hc_stamp, hc_origin) if o]))
    stages.append(("hand", "mapper -> hand server", 1, st("command_hop")))
    stages.append(("hand", "hand server -> CAN frames out", 0, st("command_to_frames")))
    stages.append(("hand", "CAN out -> state frames in (SIMULATED hand)", 0, st("hand_turnaround")))
    stages.append(("hand", "CAN state frame -> hand state published", 0, st("frame_to_state")))
    stages.append(("hand", "hand state published -> received", 1,
                   [(r - s) / 1e6 for s, r in zip(hs_stamp, hs_recv)]))
    stages.append(("hand", "operator -> hand server (2 hops)", 2, st("operator_to_server")))
    stages.append(("hand", "operator -> hand state received (end to end)", 3,
                   [(r - o) / 1e6 for _, _, r, o in hand_first]))
    stages.append(("arm", "tracker -> mapper (command stamped)", 1,
                   [(s - o) / 1e6 for s, o in zip(ac_stamp, ac_origin) if o]))
    stages.append(("arm", "mapper -> arm state published", 1,
                   [(s - ac_stamp_by_seq[a]) / 1e6 for a, s, _, _ in arm_first if a in ac_stamp_by_seq]))
    stages.append(("arm", "arm state published -> received", 1,
                   [(r - s) / 1e6 for s, r in zip(as_stamp, as_recv)]))
    stages.append(("arm", "operator -> arm state received (end to end)", 3,
                   [(r - o) / 1e6 for _, _, r, o in arm_first]))

    # Gaps in each publisher's seq, as the recorder saw them, and as the hand server saw the
    # commands (the pipeline's own loss, whatever the observer missed).
    losses = {}
    for t in topics:
        rows, p = topics[t]
        losses["recorder/" + t] = lost_by_seq(by_source(rows, p)) if rows else None
    if "commands_lost" in stats:
        losses["hand_server/hand_command"] = stats["commands_lost"]
    rates = {}
    for t, recv in (("hand_command", hc_recv), ("arm_command", ac_recv)):
        if len(recv) > 1 and recv[-1] > recv[0]:
            rates[t] = (len(recv) - 1) / ((recv[-1] - recv[0]) / 1e9)
    return stages, losses, rates, stats


def analyse(run_dir, plots=True):
    rep = Report(run_dir)
    machine = os.path.join(run_dir, "machine.txt")
    if os.path.exists(machine):
        rep.out("machine: " + " | ".join(l.strip() for l in open(machine) if l.strip()))
        rep.out()

    # --- floor ---------------------------------------------------------------------------
    floors, dperf, raws = {}, {}, {}
    for entry in sorted(os.listdir(run_dir)):
        m = re.fullmatch(r"floor-(shm|udp)-(\d+)", entry)
        if m:
            f = floor_run(os.path.join(run_dir, entry, "latency.csv"))
            f["summary"] = summary(f["lat"])
            f["cpu"] = cpu_percent(os.path.join(run_dir, entry))
            floors[(m.group(1), int(m.group(2)))] = f
        m = re.fullmatch(r"rawpair-(best_effort|reliable)-(shm|udp)-(\d+)", entry)
        if m:
            f = floor_run(os.path.join(run_dir, entry, "latency.csv"))
            f["summary"] = summary(f["lat"])
            f["cpu"] = cpu_percent(os.path.join(run_dir, entry))
            raws[(m.group(1), m.group(2), int(m.group(3)))] = f
        m = re.fullmatch(r"ddsperf-(\d+)", entry)
        if m:
            d = ddsperf_run(os.path.join(run_dir, entry, "ping.log"))
            if d:
                dperf[int(m.group(1))] = d
    if floors:
        rep.out("FLOOR: one DDS hop (teleop-bench-floor, HandCommand-sized, the pipeline's QoS file), ms;"
                " baseline: ddsperf (Cyclone DDS, UDP) round trip / 2 at the same rate")
        rep.out(f"  {'transport':9} {'rate':>6}  {'p50':>15} {'p90':>15} {'p99':>15} {'max':>15} {'n':>7} {'lost':>5}")
        for (t, r), f in sorted(floors.items()):
            s, d = f["summary"], dperf.get(r, {})
            cells = []
            for k in ("p50", "p90", "p99", "max"):
                rep.figure(f"floor/{t}/{r}Hz/one_hop/{k}", s[k], "ms", d.get(k),
                           f"ddsperf {r} Hz round trip / 2, {k}")
                cells.append(f"{fmt(s[k])} ({fmt(d.get(k))})")
            rep.figure(f"floor/{t}/{r}Hz/lost", f["lost"], "samples", 0, "none lost")
            rep.figure(f"floor/{t}/{r}Hz/rate", f["rate"], "Hz", float(r), "the rate asked")
            rep.out(f"  {t:9} {r:>6}  " + " ".join(f"{c:>15}" for c in cells) +
                    f" {s['n']:>7} {f['lost']:>5}")
            rep.histograms.setdefault(f"floor-{t}-{r}", []).append(("floor: one hop", f["lat"]))
        rep.out()
    if raws:
        rep.out("RAW PAIR: one hop of the smallest Fast DDS pair (teleop-bench-rawpair: default QoS, HandCommand"
                " of the floor's size, the same transport, data-sharing off), ms, value (ddsperf);"
                " x p50 / x p99: the floor's hop / this pair's at the same transport and rate")
        rep.out(f"  {'mode':11} {'transport':9} {'rate':>6}  {'p50':>15} {'p90':>15} {'p99':>15} {'max':>15}"
                f" {'n':>7} {'lost':>5} {'CPU %':>6} {'x p50':>6} {'x p99':>6}")
        for (mode, t, r), f in sorted(raws.items(), key=lambda x: (x[0][1], x[0][2], x[0][0])):
            s, d = f["summary"], dperf.get(r, {})
            p = f"rawpair/{mode}/{t}/{r}Hz"
            cells = []
            for k in ("p50", "p90", "p99", "max"):
                rep.figure(f"{p}/one_hop/{k}", s[k], "ms", d.get(k), f"ddsperf {r} Hz round trip / 2, {k}")
                cells.append(f"{fmt(s[k])} ({fmt(d.get(k))})")
            rep.figure(f"{p}/lost", f["lost"], "samples", 0, "none lost")
            rep.figure(f"{p}/rate", f["rate"], "Hz", float(r), "the rate asked")
            fl = floors.get((t, r))
            fcpu = statistics.fmean(fl["cpu"].values()) if fl and fl["cpu"] else None
            cpu = statistics.fmean(f["cpu"].values()) if f["cpu"] else None
            rep.figure(f"{p}/cpu_mean", cpu, "%", fcpu, f"floor pub/sub process CPU mean ({t}, {r} Hz)")
            ratios = []
            for k in ("p50", "p99"):
                fv = fl["summary"][k] if fl else None
                ratios.append(f"{fv / s[k]:.2f}" if fv is not None and s[k] else "-")
                # The floor's hop against this pair's (the reverse of the rows above).
                rep.figure(f"floor/{t}/{r}Hz/one_hop_vs_rawpair_{mode}/{k}", fv, "ms", s[k],
                           f"teleop-bench-rawpair {mode.replace('_', '-')} {t} {r} Hz, {k}")
            rep.out(f"  {mode.replace('_', '-'):11} {t:9} {r:>6}  " + " ".join(f"{c:>15}" for c in cells) +
                    f" {s['n']:>7} {f['lost']:>5} {fmt(cpu, 1):>6} {ratios[0]:>6} {ratios[1]:>6}")
            rep.histograms.setdefault(f"floor-{t}-{r}", []).append(
                (f"raw Fast DDS pair, {mode.replace('_', '-')}: one hop", f["lat"]))
        rep.out()

    # --- pipeline --------------------------------------------------------------------------
    for h, t, r, entry in pipeline_runs(run_dir):
        run = os.path.join(run_dir, entry)
        stages, losses, rates, _ = pipeline_stages(run)
        f = floors.get((t, r))
        fs = f["summary"] if f else {}
        p = f"pipeline/{h}/{t}/{r}Hz"
        rep.out(f"PIPELINE {h.upper()} {t.upper()} {r} Hz, {HANDS[h]}: latency per stage, ms, value (baseline);"
                " baseline: N x one floor hop at the same percentile (N = DDS hops in the stage;"
                " stages inside a process: 1 hop, for scale)")
        rep.out(f"  {'stage':48} {'p50':>15} {'p90':>15} {'p99':>15} {'max':>15} {'n':>6} {'x p50':>6}")
        for chain, name, hops, vals in stages:
            s = summary(vals)
            n_ref = hops if hops else 1
            cells = []
            for k in ("p50", "p90", "p99", "max"):
                base = fs.get(k) * n_ref if fs.get(k) is not None else None
                what = (f"{n_ref} x floor hop {k} ({t}, {r} Hz)" if hops else f"1 floor hop {k} for scale ({t}, {r} Hz)")
                rep.figure(f"{p}/{chain}/{name}/{k}", s[k], "ms", base, what)
                cells.append(f"{fmt(s[k])} ({fmt(base)})")
            b50 = fs.get("p50") * n_ref if fs.get("p50") else None
            ratio = f"{s['p50'] / b50:.2f}" if s["p50"] is not None and b50 else "-"
            rep.out(f"  {chain + ': ' + name:48} " + " ".join(f"{c:>15}" for c in cells) +
                    f" {s['n']:>6} {ratio:>6}")
            if vals and name != "operator -> hand server (2 hops)":
                rep.histograms.setdefault(f"pipeline-{h}-{t}-{r}-{chain}", []).append((name, vals))
        if f:
            rep.histograms.setdefault(f"pipeline-{h}-{t}-{r}-hand", []).append(("floor: one hop", f["lat"]))
            rep.histograms.setdefault(f"pipeline-{h}-{t}-{r}-arm", []).append(("floor: one hop", f["lat"]))
        floor_lost = f["lost"] if f else None
        rep.out("  samples lost (baseline: floor lost): " + ", ".join(
            f"{k} {v if v is not None else '-'}" for k, v in losses.items()) + f" (floor {fmt(floor_lost)})")
        for k, v in losses.items():
            rep.figure(f"{p}/lost/{k}", v, "samples", floor_lost, f"floor lost ({t}, {r} Hz)")
        floor_rate = f["rate"] if f else None
        rep.out("  rate received (baseline: floor rate): " + ", ".join(
            f"{k} {v:.1f} Hz" for k, v in rates.items()) + f" (floor {fmt(floor_rate, 1)} Hz)")
        for k, v in rates.items():
            rep.figure(f"{p}/rate/{k}", v, "Hz", floor_rate, f"floor rate ({t}, {r} Hz)")
        cpu = cpu_percent(run)
        fcpu = f["cpu"] if f else {}
        fcpu_mean = statistics.fmean(fcpu.values()) if fcpu else None
        rep.out("  CPU % of one core (baseline: floor process mean " + fmt(fcpu_mean, 1) + " %): " +
                ", ".join(f"{k} {v:.1f}" for k, v in sorted(cpu.items())))
        for k, v in sorted(cpu.items()):
            rep.figure(f"{p}/cpu/{k}", v, "%", fcpu_mean,
                       f"floor pub/sub process CPU mean ({t}, {r} Hz)")
        rep.out()

    # --- goals (measured against, not asserted) -----------------------------------------------
    # The same goals for each hand, one corner (transport, rate) at a time: SAH, then ADAPT.
    goals = []
    # One hop: the pipeline's (the floor: its classes and QoS) against the smallest Fast DDS
    # pair's, best-effort, at the same transport and rate; ddsperf beside it.
    for (t, r), f in sorted(floors.items()):
        raw = raws.get(("best_effort", t, r))
        if not raw:
            continue
        fv, rv, dv = f["summary"]["p50"], raw["summary"]["p50"], dperf.get(r, {}).get("p50")
        x = fv / rv if fv is not None and rv else None
        rep.figure(f"goal/floor/{t}/{r}Hz/one_hop_vs_rawpair_p50", x, "x", 1.2,
                   "goal: the floor's hop p50 at most 1.2 x the raw best-effort pair's")
        goals.append(f"  one hop {t} {r} Hz: pipeline hop p50 {fmt(fv)} ms / raw best-effort pair {fmt(rv)} ms = "
                     f"x{fmt(x, 2)} (goal <= x1.2: {'met' if x is not None and x <= 1.2 else 'NOT met'});"
                     f" ddsperf {fmt(dv)} ms: x{fmt(fv / dv if fv is not None and dv else None, 2)}")
        # The pipeline's hop is RELIABLE (docs/qos.md): what Fast DDS's reliable pair costs
        # is the part of the goal's gap the project's own code does not add.
        rel = raws.get(("reliable", t, r))
        if rel:
            lv = rel["summary"]["p50"]
            goals.append(f"    the raw reliable pair {fmt(lv)} ms: the pipeline's hop x"
                         f"{fmt(fv / lv if fv is not None and lv else None, 2)} of it")
    for h, t, r, _ in pipeline_runs(run_dir):
        f = floors.get((t, r))
        p = f"pipeline/{h}/{t}/{r}Hz"
        op = [x for x in rep.figures if x["name"] == f"{p}/hand/operator -> hand server (2 hops)/p50"]
        if op and op[0]["ratio"] is not None:
            over = (op[0]["ratio"] - 1) * 100
            goals.append(f"  {h:5} {t} {r} Hz: operator -> hand server p50 {fmt(op[0]['value'])} ms vs two floor hops "
                         f"{fmt(op[0]['baseline'])} ms: {over:+.0f} % (goal <= +20 %: {'met' if over <= 20 else 'NOT met'})")
            rep.figure(f"goal/{h}/{t}/{r}Hz/component_overhead_p50", over, "%", 20.0,
                       "goal: at most +20 % over two floor hops")
        if r >= 1000:
            val = lambda n: next((x["value"] for x in rep.figures if x["name"] == f"{p}/{n}"), None)
            lost, rate, frate = val("lost/hand_server/hand_command"), val("rate/hand_command"), f["rate"] if f else None
            missed = sum(x["value"] or 0 for x in rep.figures if x["name"].startswith(f"{p}/lost/recorder/"))
            ok = lost == 0 and rate is not None and rate >= 0.98 * r
            goals.append(f"  {h:5} {t} {r} Hz: {fmt(rate, 1)} Hz of hand commands (floor {fmt(frate, 1)} Hz), {fmt(lost)} lost"
                         f" on the way to the hand server; the recorder missed {missed} (goal: {r} Hz, none lost: "
                         f"{'met' if ok else 'NOT met'})")

    # --- delay line --------------------------------------------------------------------------
    dstats = os.path.join(run_dir, "delay", "hand_server_stats.json")
    wake = os.path.join(run_dir, "timer", "wakeups.csv")
    if os.path.exists(dstats):
        d = read_json(dstats).get("delay")
        if not d:
            raise BenchError(f"{dstats}: no 'delay' object: the delay profile injected nothing")
        base = {}
        if os.path.exists(wake):
            errs, base = wake_errors(wake)
            rep.histograms.setdefault("timer", []).append(("wake-up error", errs))
        hand_file = os.path.join(run_dir, "delay", "hand")
        dhand = open(hand_file).read().strip() if os.path.exists(hand_file) else "sah"
        rep.out(f"DELAY LINE 1000 ms (config/qos/delay_1s.xml, 100 Hz, {dhand.upper()} hand, {d.get('released')} commands released,"
                f" release thread {'SCHED_FIFO' if d.get('realtime') else 'SCHED_OTHER'}): error of the added delay, ms,"
                " value (baseline: this machine's wake-up error at 100 Hz, teleop-bench-floor --role timer)")
        cells = []
        for k in ("mean", "p99", "max"):
            v = d.get(f"error_{k}_ms")
            rep.figure(f"delay/1000ms/error/{k}", v, "ms", base.get(k), f"timer wake-up error {k}")
            cells.append(f"{k} {fmt(v)} ({fmt(base.get(k))})")
        rep.out("  " + ", ".join(cells))
        rep.out()
        goals.append(f"  delay error mean {fmt(d.get('error_mean_ms'))} ms, p99 {fmt(d.get('error_p99_ms'))} ms "
                     f"(goal <= 0.5 / 1 ms: {'met' if (d.get('error_mean_ms') or 9) <= 0.5 and (d.get('error_p99_ms') or 9) <= 1.0 else 'NOT met'})")

    # --- under load: nproc busy loops beside the pipeline ------------------------------------
    lstats = os.path.join(run_dir, "loaded-delay", "hand_server_stats.json")
    lwake = os.path.join(run_dir, "loaded-timer", "wakeups.csv")
    if os.path.exists(lstats):
        ld = read_json(lstats).get("delay")
        if not ld:
            raise BenchError(f"{lstats}: no 'delay' object: the delay profile injected nothing")
        quiet = read_json(dstats).get("delay", {}) if os.path.exists(dstats) else {}
        lbase = {}
        if os.path.exists(lwake):
            _, lbase = wake_errors(lwake)
        rep.out(f"UNDER LOAD ({os.cpu_count()} busy loops, one per core, beside the pipeline): the delay line, ms,"
                " value (baseline: the same figure unloaded in this run; the timer's wake-up error under the same load)")
        cells = []
        for k in ("mean", "p99", "max"):
            v = ld.get(f"error_{k}_ms")
            rep.figure(f"loaded/delay/1000ms/error/{k}", v, "ms", quiet.get(f"error_{k}_ms"),
                       f"the delay line's error {k}, unloaded")
            rep.figure(f"loaded/timer/wakeup_error/{k}", lbase.get(k), "ms", v, f"the delay line's error {k} under load")
            cells.append(f"{k} {fmt(v)} ({fmt(quiet.get(f'error_{k}_ms'))}; timer {fmt(lbase.get(k))})")
        rep.out("  delay line 1000 ms: " + ", ".join(cells))
        goals.append(f"  loaded: delay error mean {fmt(ld.get('error_mean_ms'))} ms, p99 {fmt(ld.get('error_p99_ms'))} ms "
                     f"(goal <= 0.5 / 1 ms: {'met' if (ld.get('error_mean_ms') or 9) <= 0.5 and (ld.get('error_p99_ms') or 9) <= 1.0 else 'NOT met'})")
    # The end-to-end stages of a variant of one corner (loaded, real-time, both), each beside a
    # baseline run of this bench: loaded -> unloaded; real-time -> the normal scheduler.
    def variant(entry, group, what, baseline_dir, baseline_what):
        vrun = os.path.join(run_dir, entry)
        if not (os.path.isdir(vrun) and os.path.exists(os.path.join(vrun, "corner"))):
            return
        corner = open(os.path.join(vrun, "corner")).read().split()
        if len(corner) < 2:
            raise BenchError(f"{vrun}/corner: expected 'TRANSPORT RATE [PRIORITY]'")
        vt, vr = corner[0], int(corner[1])
        hand_file = os.path.join(vrun, "hand")
        vh = open(hand_file).read().strip() if os.path.exists(hand_file) else "sah"
        vstages, vlosses, _, _ = pipeline_stages(vrun)
        base_dir = baseline_dir(vh, vt, vr)
        bstages = {(c, n): v for c, n, _, v in pipeline_stages(base_dir)[0]} if base_dir else {}
        label = what.format(prio=corner[2] if len(corner) > 2 else "?")
        rep.out(f"  pipeline {vh.upper()} {vt} {vr} Hz, {label}, end to end, ms, value (baseline: {baseline_what} in this run):")
        for chain, name, _, vals in vstages:
            if "end to end" not in name:
                continue
            s_, q = summary(vals), summary(bstages.get((chain, name), []))
            for k in ("p50", "p99", "max"):
                rep.figure(f"{group}/pipeline/{vh}/{vt}/{vr}Hz/{chain}/{name}/{k}", s_[k], "ms", q[k],
                           f"the same stage {baseline_what} ({vt}, {vr} Hz), {k}")
            rep.out(f"    {chain + ': ' + name:48} " + " ".join(f"{k} {fmt(s_[k])} ({fmt(q[k])})" for k in ("p50", "p99", "max")))
            if vr >= 1000:
                goals.append(f"  {group}: {vh:5} {vt} {vr} Hz: {name} p99 {fmt(s_['p99'])} ms "
                             f"(goal <= 2 ms: {'met' if s_['p99'] is not None and s_['p99'] <= 2.0 else 'NOT met'})")
        rep.out("  samples lost: " + ", ".join(f"{k} {v if v is not None else '-'}" for k, v in vlosses.items()))
        rep.out()

    def unloaded(h, t, r):
        return next((os.path.join(run_dir, e) for h_, t_, r_, e in pipeline_runs(run_dir)
                     if (h_, t_, r_) == (h, t, r)), None)

    def loaded_run(h, t, r):
        d = os.path.join(run_dir, "loaded-pipeline")
        return d if os.path.isdir(d) else None

    variant("loaded-pipeline", "loaded", "beside the busy loops", unloaded, "unloaded")
    variant("loaded-rt-pipeline", "loaded-rt", "beside the busy loops, every component SCHED_FIFO {prio}",
            loaded_run, "beside the busy loops on the normal scheduler")
    if os.path.isdir(os.path.join(run_dir, "rt-pipeline")):
        rep.out("REAL-TIME: every component of the pipeline SCHED_FIFO (their Fast DDS threads inherit it)")
    variant("rt-pipeline", "rt", "every component SCHED_FIFO {prio}", unloaded, "the normal scheduler")
    # End to end at 1 kHz, unloaded: operator sample to hand (arm) state received, p99 at most 2 ms.
    for h, t, r, _ in pipeline_runs(run_dir):
        if r < 1000:
            continue
        for chain, stage in (("hand", "operator -> hand state received (end to end)"),
                             ("arm", "operator -> arm state received (end to end)")):
            v = next((x["value"] for x in rep.figures if x["name"] == f"pipeline/{h}/{t}/{r}Hz/{chain}/{stage}/p99"), None)
            goals.append(f"  {h:5} {t} {r} Hz: {stage} p99 {fmt(v)} ms "
                         f"(goal <= 2 ms: {'met' if v is not None and v <= 2.0 else 'NOT met'})")

    # --- start-up ---------------------------------------------------------------------------------
    # startup-HAND-VARIANT-N (from before the hands were named: startup-VARIANT-N, SAH), startup-floor-N.
    startup = {}  # (hand, variant) -> [s]; ("", "floor") -> [s]
    for entry in sorted(os.listdir(run_dir)):
        m = re.fullmatch(r"startup-(?:(sah|adapt)-)?(tuned|stock|floor)-(\d+)", entry)
        if not m or (m.group(1) and m.group(2) == "floor"):
            continue
        d = os.path.join(run_dir, entry)
        try:
            launch = int(open(os.path.join(d, "launch_ns")).read().strip())
        except (OSError, ValueError):
            raise BenchError(f"{d}/launch_ns: expected the launch time in ns")
        if m.group(2) == "floor":
            key = ("", "floor")
            first = floor_run(os.path.join(d, "latency.csv"))["first_recv_ns"]
        else:
            key = (m.group(1) or "sah", m.group(2))
            first = read_json(os.path.join(d, "hand_server_stats.json")).get("first_command_state_ns") or None
        startup.setdefault(key, []).append((first - launch) / 1e9 if first else None)
    cases = sorted((k for k in startup if k[1] != "floor"), key=lambda k: (HAND_ORDER[k[0]], k[1] != "tuned"))
    if cases:
        med = lambda xs: statistics.median([x for x in xs if x is not None]) if any(x is not None for x in xs) else None
        base = med(startup.get(("", "floor"), []))
        rep.out("START-UP: launch -> first hand state carrying a command (hand-sim, hand-server, mapper, glove"
                " launched at once; per hand as in its pipeline), s, median of runs"
                " (baseline: floor pub/sub launch -> first sample)")
        for h, v in cases:
            rep.figure(f"startup/{h}/{v}_announcements/first_hand_state", med(startup[(h, v)]), "s", base,
                       "floor launch -> first sample (default.xml)")
            rep.out(f"  {h.upper() + ', ' + v + ' announcements':28} {fmt(med(startup[(h, v)]))} ({fmt(base)})   runs: " +
                    ", ".join(fmt(x) for x in startup[(h, v)]))
        rep.out("  (tuned: default.xml, 10 initial announcements at 50 ms; stock: the same without them,"
                " Fast DDS's 5 at 100 ms)")
        rep.out()
        for h, v in cases:
            if v == "tuned":
                t = med(startup[(h, v)])
                goals.append(f"  {h:5} first hand state {fmt(t)} s after launch (goal <= 1 s: "
                             f"{'met' if t is not None and t <= 1.0 else 'NOT met'})")

    # --- training (paper 2's models, teleop-train) -------------------------------------------
    tdir = os.path.join(run_dir, "training")
    if os.path.isdir(tdir):
        training(rep, tdir)

    # --- the camera wrist tracker (teleop-bench-camera) --------------------------------------
    cam = os.path.join(run_dir, "camera", "camera.json")
    if os.path.exists(cam):
        c = read_json(cam)
        rep.out(f"CAMERA TRACKER (teleop-bench-camera: {c['frames']} SIMULATED frames {c['width']}x{c['height']} "
                f"at {c['fps']:g} fps; baselines: one pixel of band width in depth, the frame period)")
        for q in ("p50", "p99"):
            rep.figure(f"camera/error_mm/{q}", c["error_mm"][q], "mm", c["pixel_mm"],
                       "one pixel of band width at the mean depth, mm")
            rep.figure(f"camera/cost_ms/{q}", c["cost_ms"][q], "ms", c["period_ms"], "the frame period, ms")
        rep.out(f"  tracking error, mm   p50 {fmt(c['error_mm']['p50'])}  p99 {fmt(c['error_mm']['p99'])}"
                f"   (one pixel of width: {fmt(c['pixel_mm'])} mm; {c['in_view']} frames in view, "
                f"{c['missed']} missed, {c['seen_while_occluded']} seen while occluded)")
        rep.out(f"  per-frame cost, ms   p50 {fmt(c['cost_ms']['p50'])}  p99 {fmt(c['cost_ms']['p99'])}"
                f"   (frame period {fmt(c['period_ms'])} ms: x{c['cost_ms']['p99'] / c['period_ms']:.3f} at p99)")
        rep.out()

    # --- kernels ------------------------------------------------------------------------------
    kdir = os.path.join(run_dir, "kernels")
    if os.path.isdir(kdir) and any(n.endswith(".json") for n in os.listdir(kdir)):
        rep.out("KERNELS (Google Benchmark), ns per call (baseline: the 1 ms period at 1 kHz; ratio = share of it)")
        for n in sorted(os.listdir(kdir)):
            if not n.endswith(".json"):
                continue
            data = read_json(os.path.join(kdir, n))
            times = {}
            for b in data.get("benchmarks", []):
                if b.get("run_type", "iteration") != "iteration":
                    continue
                unit = b.get("time_unit", "ns")
                scale = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}.get(unit, 1)
                v = b.get("real_time", 0) * scale
                name = f"kernel/{n[:-5]}/{b.get('name')}"
                rep.figure(name, v, "ns", 1e6, "1 ms (one period at 1 kHz)")
                rep.out(f"  {n[:-5] + ' ' + b.get('name', '?'):60} {v:>12.0f} ns  ({v / 1e6 * 100:.3f} % of 1 ms)")
                times[b.get("name")] = v
            # A kernel with a reference implementation beside it (BM_XTeleop, BM_XLibsvm).
            for k, v in sorted(times.items()):
                if k.endswith("Teleop") and times.get(k[:-6] + "Libsvm"):
                    ref = times[k[:-6] + "Libsvm"]
                    rep.figure(f"kernel/{n[:-5]}/{k} vs libsvm", v, "ns", ref, f"{k[:-6]}Libsvm (libsvm svm_predict)")
                    rep.out(f"  {n[:-5] + ' ' + k + ' vs libsvm':60} {v:>12.0f} ns  ({ref:.0f} ns: x{v / ref:.2f})")
        rep.out()

    # --- DDS Security (tests/bench/security_latency.sh) -------------------------------------
    sec = os.path.join(run_dir, "security", "output.txt")
    if os.path.exists(sec):
        text = open(sec).read()
        rows = re.findall(r"^(teleop/\S+)\s+(\S+)\s+(\S+)\s+\S+\s+(\S+)\s+(\S+)\s+\S+\s*$", text, re.M)
        if not rows:
            rep.out(f"DDS SECURITY: FAILED, no figures (its output: {sec})")
            rep.out()
        else:
            rep.out("DDS SECURITY (demo pipeline, UDP, ms from the operator sample to the monitor): secured (baseline: plain)")
            num = lambda x: None if x.lower() == "nan" else float(x)
            for topic, p50, s50, p99, s99 in rows:
                rep.figure(f"security/{topic}/p50", num(s50), "ms", num(p50), "the same pipeline plain, p50")
                rep.figure(f"security/{topic}/p99", num(s99), "ms", num(p99), "the same pipeline plain, p99")
                rep.out(f"  {topic:22} p50 {fmt(num(s50))} ({fmt(num(p50))})   p99 {fmt(num(s99))} ({fmt(num(p99))})")
            m = re.search(r"matched after: plain ([\d.]+) s, secured ([\d.]+) s", text)
            if m:
                rep.figure("security/glove_readers_matched", float(m.group(2)), "s", float(m.group(1)),
                           "the same pipeline plain")
                rep.out(f"  glove's readers matched after {m.group(2)} s ({m.group(1)} s)")
            rep.out()

    if goals:
        rep.out("GOALS (measured against, not asserted):")
        for g in goals:
            rep.out(g)
    if plots:
        draw(rep)
    return rep


TRAIN_NUM = r"([0-9.]+(?:[eE][-+]?[0-9]+)?)"
TRAIN_CASES = (("1op", "1 operator, the paper's size", ("gesture", "direct")),
               ("3op", "3 operators, gesture model only", ("gesture",)))


def train_run(d):
    """What one teleop-train run (DIR/teleop-train.log, DIR/wall_ns) says: training seconds per
    model, the sample counts, the MLP epochs limit, the whole run's wall time."""
    log = os.path.join(d, "teleop-train.log")
    try:
        text = open(log).read()
    except OSError as e:
        raise BenchError(f"{log}: cannot read: {e.strerror}")
    out = {}
    for model in ("gesture", "direct"):
        m = re.search(rf"{model} model: .*trained in {TRAIN_NUM} s", text)
        out[model] = float(m.group(1)) if m else None
    # --data: "training the gesture model on N classifier samples and M progress holds";
    # --seed: "gesture model: N classifier samples, M progress samples".
    m = (re.search(r"gesture model on (\d+) classifier samples and (\d+) progress holds", text) or
         re.search(r"gesture model: (\d+) classifier samples, (\d+) progress samples", text))
    out["counts"] = f"{m.group(1)} classifier samples, {m.group(2)} holds" if m else ""
    m = re.search(r"direct model on (\d+) direct pairs", text) or re.search(r"direct model: (\d+) pairs", text)
    if m:
        out["counts"] += f", {m.group(1)} direct pairs"
    try:
        out["wall"] = int(open(os.path.join(d, "wall_ns")).read().strip()) / 1e9
    except (OSError, ValueError):
        raise BenchError(f"{d}/wall_ns: expected the run's wall time in ns")
    cmd = os.path.join(d, "commands.txt")
    m = re.search(r"--max-epochs (\d+)", open(cmd).read()) if os.path.exists(cmd) else None
    out["epochs"] = int(m.group(1)) if m else None
    return out


def training(rep, tdir):
    """teleop-train --data on SIMULATED operators' data sets beside --seed on the synthetic
    generator's samples of the same counts (deploy/bench.sh's training section)."""
    runs = {}
    for case, _, _ in TRAIN_CASES:
        for src in ("data", "synthetic"):
            d = os.path.join(tdir, f"{src}-{case}")
            if os.path.isdir(d):
                runs[(src, case)] = train_run(d)
    if not runs:
        return
    epochs = next((r["epochs"] for r in runs.values() if r["epochs"]), None)
    rep.out("TRAINING (paper 2's models, teleop-train), s: from SIMULATED operators' labelled data sets of the paper's"
            " size (teleop-dataset simulate: per gesture 15 motions, 800 samples, and 10 holds x 6 levels; 250 direct"
            f" pairs; MLPs at most {fmt(epochs)} epochs), value (baseline: teleop-train --seed 42 on the synthetic"
            " generator's samples of the same counts)")
    for case, title, models in TRAIN_CASES:
        d, b = runs.get(("data", case)), runs.get(("synthetic", case))
        if not d:
            continue
        b = b or {}
        rep.out(f"  {title}: {d['counts']} (baseline: {b.get('counts') or '-'})")
        rows = [(m, f"{m} model" + (" (SVM + 3 progress regressions)" if m == "gesture" else " (6 finger-group MLPs)"),
                 d.get(m), b.get(m)) for m in models]
        rows.append(("teleop-train", "teleop-train, whole run (read + check / generate, train, write)",
                     d["wall"], b.get("wall")))
        for key, label, v, base in rows:
            name = f"training/{case}/{key}" + ("_model" if key != "teleop-train" else "")
            rep.figure(name, v, "s", base, f"teleop-train --seed 42, the synthetic samples of the same counts ({key})")
            ratio = f"x{v / base:.2f}" if v is not None and base else "-"
            rep.out(f"    {label:62} {fmt(v):>8} ({fmt(base)})  {ratio}")
    rep.out()


def draw(rep):
    """One PNG per histogram group: the share of samples per log-spaced latency bin."""
    gp = shutil.which("gnuplot")
    if not gp:
        rep.out("plots: gnuplot is missing (Debian gnuplot-nox; deploy/setup.sh): none drawn")
        return
    pdir = os.path.join(rep.run_dir, "plots")
    os.makedirs(pdir, exist_ok=True)
    drawn = []
    for group, series in sorted(rep.histograms.items()):
        series = [(l, [v for v in vals if v > 0]) for l, vals in series]
        series = [(l, v) for l, v in series if v]
        if not series:
            continue
        lo = min(min(v) for _, v in series)
        hi = max(max(v) for _, v in series)
        lo, hi = math.log10(lo), math.log10(hi) + 1e-9
        bins = 60
        width = (hi - lo) / bins or 1.0
        dat = os.path.join(pdir, group + ".dat")
        with open(dat, "w") as f:
            for i, (label, vals) in enumerate(series):
                counts = [0] * bins
                for v in vals:
                    counts[min(bins - 1, int((math.log10(v) - lo) / width))] += 1
                f.write(f"# {label}\n")
                for b, c in enumerate(counts):
                    f.write(f"{10 ** (lo + (b + 0.5) * width):.6g} {100.0 * c / len(vals):.4g}\n")
                f.write("\n\n")
        png = os.path.join(pdir, group + ".png")
        plot = ", ".join(f"'{dat}' index {i} with steps lw 2 title \"{label.replace(chr(34), '')}\""
                         for i, (label, _) in enumerate(series))
        script = (f"set terminal png size 1200,700\nset output '{png}'\n"
                  f"set title '{group}: latency per stage'\nset logscale x\n"
                  "set xlabel 'ms'\nset ylabel '% of samples'\nset key below\n"
                  f"plot {plot}\n")
        r = subprocess.run([gp], input=script, text=True, capture_output=True)
        if r.returncode != 0:
            raise BenchError(f"gnuplot failed on {group}: {r.stderr.strip()}")
        drawn.append(png)
    rep.out(f"plots: {len(drawn)} PNG in {pdir}")


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    if len(args) != 1 or not os.path.isdir(args[0]):
        print(__doc__, file=sys.stderr)
        return 2
    run_dir = os.path.abspath(args[0])
    try:
        rep = analyse(run_dir, plots="--no-plots" not in argv)
    except BenchError as e:
        print(f"bench_report: {e}", file=sys.stderr)
        return 1
    results = os.path.join(run_dir, "results.json")
    tmp = results + ".tmp"
    with open(tmp, "w") as f:
        json.dump(rep.figures, f, indent=1)
        f.write("\n")
    os.replace(tmp, results)
    rep.out(f"results: {results} ({len(rep.figures)} figures)")
    table = "\n".join(rep.lines) + "\n"
    with open(os.path.join(run_dir, "table.txt.tmp"), "w") as f:
        f.write(table)
    os.replace(os.path.join(run_dir, "table.txt.tmp"), os.path.join(run_dir, "table.txt"))
    sys.stdout.write(table)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
