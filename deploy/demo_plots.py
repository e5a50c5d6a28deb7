#!/usr/bin/env python3
"""The demo's plots, from what the monitor measured (docs/webview.md, "The demo's plots"):

  demo_plots.py REPORT.json TRACE.csv OUT_DIR

- OUT_DIR/latency_histogram.dat and .png: each topic's latencies from the operator sample on
  the monitor's bins (REPORT's topics[].latency_histogram: counts, whole run), as % of the
  topic's samples;
- OUT_DIR/joint_traces.png: the hand's joints, commanded against measured, over the run
  (TRACE, the monitor's --trace CSV).

Prints one line per PNG written ("plots: PATH (what it shows)"), or why none was drawn.
gnuplot missing: says so and exits 0 (the plots are extras, never the run's verdict). Bad input: exit 1 with
the file and the reason; nothing half-written (each file is written beside, then renamed).
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys


class PlotError(Exception):
    pass


def replace(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def gnuplot(gp, script, png):
    tmp = png + ".tmp"
    r = subprocess.run([gp], input=f"set output '{tmp}'\n" + script, text=True,
                       capture_output=True, timeout=60)
    if r.returncode != 0 or not os.path.isfile(tmp):
        if os.path.exists(tmp):
            os.remove(tmp)
        raise PlotError(f"gnuplot failed on {os.path.basename(png)}: {r.stderr.strip()[:300]}")
    os.replace(tmp, png)


def latency(gp, report_path, out_dir):
    try:
        with open(report_path) as f:
            report = json.load(f)
        topics = [t for t in report["topics"] if "latency_histogram" in t]
        edges = topics[0]["latency_histogram"]["edges_ms"] if topics else []
    except (OSError, ValueError, KeyError, IndexError, TypeError) as e:
        raise PlotError(f"{report_path}: no latency histograms ({e})")
    if len(edges) < 2:
        raise PlotError(f"{report_path}: no latency histograms")
    shown = []
    for t in topics:
        counts = t["latency_histogram"]["counts"]
        if len(counts) != len(edges) + 1 or t["latency_histogram"]["edges_ms"] != edges:
            raise PlotError(f"{report_path}: {t['topic']}: {len(counts)} counts for {len(edges)} edges")
        if sum(counts) > 0:
            shown.append((t["topic"], counts))
    if not shown:
        raise PlotError(f"{report_path}: no topic carried latency")
    dat = os.path.join(out_dir, "latency_histogram.dat")
    lines = ["# teleop-dds demo: latency from the operator sample per topic, counts per bin "
             f"(the monitor's report {os.path.basename(report_path)}, whole run)",
             "# below " + f"{edges[0]:g} ms: " + ", ".join(f"{n} {c[0]}" for n, c in shown),
             "# " + f"{edges[-1]:g} ms and beyond: " + ", ".join(f"{n} {c[-1]}" for n, c in shown),
             "# low_ms high_ms " + " ".join(n for n, _ in shown)]
    for i in range(len(edges) - 1):
        lines.append(f"{edges[i]:.6g} {edges[i + 1]:.6g} " +
                     " ".join(str(c[i + 1]) for _, c in shown))
    replace(dat, "\n".join(lines) + "\n")
    # Only the bins from the first to the last that hold any.
    used = [i for i in range(len(edges) - 1) if any(c[i + 1] for _, c in shown)]
    lo = edges[used[0]] if used else edges[0]
    hi = edges[used[-1] + 1] if used else edges[-1]
    plots = ", ".join(
        f"'{dat}' using (sqrt($1*$2)):(100.0*${k + 3}/{sum(c)}) with histeps lw 2 "
        f"title '{n} (n={sum(c)})'" for k, (n, c) in enumerate(shown))
    png = os.path.join(out_dir, "latency_histogram.png")
    gnuplot(gp, "set terminal png size 1000,600\n"
                "set title 'teleop-dds demo: latency from the operator sample, per topic (whole run)'\n"
                f"set logscale x\nset xrange [{lo / 1.2:g}:{hi * 1.2:g}]\n"
                "set xlabel 'ms (bins five a decade)'\nset ylabel '% of the topic''s samples'\n"
                "set key outside below\nset grid\n"
                f"plot {plots}\n", png)
    return png, "latencies of " + ", ".join(f"{n} (n={sum(c)})" for n, c in shown)


def traces(gp, trace_path, out_dir):
    try:
        with open(trace_path, newline="") as f:
            header = next(csv.reader(f))
    except (OSError, StopIteration) as e:
        raise PlotError(f"{trace_path}: no trace ({e})")
    n = sum(1 for h in header if h.startswith("commanded_"))
    if n == 0 or header[0] != "t_s" or f"measured_{n - 1}" not in header:
        raise PlotError(f"{trace_path}: not a teleop-monitor --trace file (header {header[:3]})")
    with open(trace_path) as f:
        rows = sum(1 for _ in f) - 1
    if rows < 2:
        raise PlotError(f"{trace_path}: {rows} rows, nothing to plot")
    cols = math.ceil(math.sqrt(n))
    grid = math.ceil(n / cols)
    script = [f"set terminal png size {320 * cols},{230 * grid + 40}",
              "set datafile separator ','", "set datafile missing ''",
              f"set multiplot layout {grid},{cols} title 'teleop-dds demo: hand joints, commanded "
              f"(blue) vs measured (orange), {rows} rows of {os.path.basename(trace_path)}'",
              "set key off", "set grid", "set xlabel 's' offset 0,0.5", "set tics font ',8'"]
    for i in range(n):
        c, m = header.index(f"commanded_{i}") + 1, header.index(f"measured_{i}") + 1
        script.append(f"set title 'joint {i}'")
        script.append(f"plot '{trace_path}' every ::1 using 1:{c} with lines lw 3 lc rgb '#1565c0', "
                      f"'' every ::1 using 1:{m} with lines lw 1.5 lc rgb '#e65100'")
    script.append("unset multiplot")
    png = os.path.join(out_dir, "joint_traces.png")
    gnuplot(gp, "\n".join(script) + "\n", png)
    return png, f"{n} hand joints, {rows} rows of {os.path.basename(trace_path)}"


def main(argv):
    if len(argv) != 4 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr if len(argv) != 2 else sys.stdout)
        return 0 if len(argv) == 2 else 2
    report, trace, out_dir = argv[1:]
    gp = shutil.which("gnuplot")
    if not gp:
        print("plots: skipped: gnuplot is missing (Debian gnuplot-nox; deploy/setup.sh --runtime "
              "installs it)")
        return 0
    try:
        for png, what in (latency(gp, report, out_dir), traces(gp, trace, out_dir)):
            print(f"plots: {png} ({what})")
    except (PlotError, OSError, subprocess.TimeoutExpired) as e:
        print(f"plots: {e}", file=sys.stderr)
        return 1
    except (KeyError, TypeError, ValueError) as e:
        print(f"plots: {report}: not a teleop-monitor report ({type(e).__name__}: {e})",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
