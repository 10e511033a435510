#!/usr/bin/env python3
"""Log-log work-precision plot of the rows `walker-bench --work-precision --data` (or
`walker-mujoco-bench --data`) writes: one panel per case, CPU time (median) against the
trunk position error, one line per simulator and integrator.  Python 3 standard library
and gnuplot (pngcairo); the gnuplot data and script are written beside the PNG.

    benchmarks/work_precision_plot.py wp.tsv [more.tsv ...] --out benchmarks/work-precision.png
"""
import argparse
import collections
import csv
import os
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tsv", nargs="+", help="rows of walker-bench --work-precision --data")
    ap.add_argument("--out", required=True, help="the PNG to write")
    args = ap.parse_args()
    series = collections.OrderedDict()  # case -> (simulator integrator) -> [(err, wall, label)]
    for path in args.tsv:
        try:
            with open(path, newline="") as f:
                for row in csv.DictReader(f, delimiter="\t"):
                    if row["finished"] != "1":
                        continue
                    err = max(float(row["trunk_error_m"]), 1e-12)  # the finest run itself: 0
                    key = row["simulator"] + " " + row["integrator"]
                    series.setdefault(row["case"], collections.OrderedDict()).setdefault(key, []).append(
                        (err, float(row["cpu_median_s"]), row["setting"]))
        except (OSError, KeyError, ValueError) as e:
            print(f"work_precision_plot.py: {path}: {e}", file=sys.stderr)
            return 2
    if not series:
        print("work_precision_plot.py: no finished rows", file=sys.stderr)
        return 2
    base = os.path.splitext(args.out)[0]
    data = base + ".dat"
    script = base + ".gp"
    blocks = []
    with open(data, "w") as f:
        for case, by in series.items():
            for key, pts in by.items():
                f.write(f"# {case} | {key}\n")
                for err, wall, label in sorted(pts):
                    f.write(f"{err:.6g} {wall:.6g} {label}\n")
                f.write("\n\n")
                blocks.append((case, key))
    cases = list(series)
    colour = {}
    for _, key in blocks:
        colour.setdefault(key, len(colour) + 1)
    cols = 2 if len(cases) > 1 else 1
    rows = (len(cases) + cols - 1) // cols
    with open(script, "w") as g:
        g.write(f"set terminal pngcairo size {640 * cols},{480 * rows} noenhanced font ',9'\n")
        g.write(f"set output '{os.path.basename(args.out)}'\n")
        g.write(f"set multiplot layout {rows},{cols}\n")
        g.write("set logscale xy\nset format x '1e%T'\nset format y '%g'\nset grid\n")
        g.write("set xlabel 'max_t |trunk position - finest run| [m]'\nset ylabel 'CPU time [s], median'\n")
        g.write("set key below font ',8' maxrows 3\nset xtics 100\n")
        for case in cases:
            g.write(f"set title '{case}'\n")
            plots = []
            for i, (c, key) in enumerate(blocks):
                if c == case:
                    dash = "dt 2" if key.startswith("mujoco") else "dt 1"
                    style = f"lc {colour[key]} pt {colour[key]}"  # one colour per series everywhere
                    plots.append(f"'{os.path.basename(data)}' index {i} using 1:2 with linespoints {dash} {style} title '{key}'")
            g.write("plot " + ", ".join(plots) + "\n")
        g.write("unset multiplot\n")
    r = subprocess.run(["gnuplot", os.path.basename(script)], cwd=os.path.dirname(os.path.abspath(script)))
    if r.returncode != 0:
        print("work_precision_plot.py: gnuplot failed", file=sys.stderr)
        return 1
    print(f"wrote {args.out} ({data}, {script})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
