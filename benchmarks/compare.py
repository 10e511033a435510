#!/usr/bin/python3
"""Compare walker-bench cases with their committed figures (benchmarks/figures.json).

Runs the cases named in the figure table with build/bin/walker-bench (or reads a
--benchmark_format=json file given with --json) and prints, for each case, the committed
figure, the measured value, how many times worse it is, and the energy residuals of the
same run. Exits 1 when any case is worse than --factor (default 2) times its figure, 2
when a case is missing from the results or the benchmark run fails, 0 otherwise.

  benchmarks/compare.py                          run every case of the table
  benchmarks/compare.py sim/pd/ideal/cpodes/stand-20s   run some of them
  benchmarks/compare.py --json b.json            compare a saved run (no benchmarking)
  benchmarks/compare.py --list                   the table

A figure is a counter (e.g. sim_s_per_wall_s, higher is better) or a time in ns ("time":
the median of the repetitions, CPU time for micro-benchmarks and the manual wall time for
sim/ cases, as walker-bench's summary reports them; lower is better).
"""

import argparse
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# Google Benchmark appends the run's settings to a case's name ("/iterations:1",
# "/repeats:10", "/min_time:0.050", "/manual_time", ...); the table names the case only.
SETTINGS = r"(iterations|repeats|min_time|min_warmup_time|threads|manual_time|real_time|process_time)"
TIME_UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
RESIDUALS = ("physics_J", "tol_J", "closure_J", "closure_over_tol")


def base_name(run_name):
    """The case's name without the settings Google Benchmark appends."""
    parts = run_name.split("/")
    while parts and re.fullmatch(SETTINGS + r"(:.*)?", parts[-1]):
        parts.pop()
    return "/".join(parts)


def load_figures(path):
    with open(path, encoding="utf-8") as f:
        table = json.load(f)
    cases = table.get("cases")
    if not isinstance(cases, dict) or not cases:
        raise ValueError(f"{path}: expected an object 'cases' with at least one case")
    for name, c in cases.items():
        if not isinstance(c.get("figure"), (int, float)) or not c["figure"] > 0:
            raise ValueError(f"{path}: case {name}: 'figure' must be a number > 0")
        if c.get("better") not in ("higher", "lower"):
            raise ValueError(f"{path}: case {name}: 'better' must be 'higher' or 'lower'")
        if not isinstance(c.get("measure"), str):
            raise ValueError(f"{path}: case {name}: 'measure' must be a counter name or 'time'")
    return cases


def ere_escape(text):
    """Escapes a name for an extended regular expression (re.escape's "\\-" is not one)."""
    return re.sub(r"([.^$|()\[\]*+?{}\\])", r"\\\1", text)


def filter_regex(names):
    alternatives = "|".join(ere_escape(n) for n in names)
    # Google Benchmark matches the full name (case + settings) with an extended regex.
    return f"^({alternatives})(/{SETTINGS}.*)?$"


def run_bench(bench, names, extra):
    cmd = [bench, "--benchmark_format=json", "--benchmark_filter=" + filter_regex(names)] + extra
    print("running:", " ".join(cmd), file=sys.stderr, flush=True)
    # The summary goes to stderr (shown as it comes); the JSON to stdout.
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{bench} exited with status {proc.returncode}")
    return json.loads(proc.stdout)


def results_by_case(data):
    """case name -> {'time': ns, counters...}: the median aggregate if the case has
    repetitions, else its single run."""
    out = {}
    for b in data.get("benchmarks", []):
        name = base_name(b.get("run_name", b.get("name", "")))
        if b.get("error_occurred"):
            out[name] = {"error": b.get("error_message", "error")}
            continue
        kind = b.get("run_type")
        if kind == "aggregate" and b.get("aggregate_name") != "median":
            continue
        if kind == "iteration" and name in out:  # a repetition: the median wins
            continue
        unit = TIME_UNIT_NS[b.get("time_unit", "ns")]
        wall = name.startswith("sim/")  # walker-bench's convention: sim/ cases in wall time
        r = {"time": (b["real_time"] if wall else b["cpu_time"]) * unit}
        for k, v in b.items():
            if isinstance(v, (int, float)) and k not in r:
                r[k] = v
        r["label"] = b.get("label", "")
        out[name] = r
    return out


def fmt(x):
    return f"{x:.3g}" if isinstance(x, (int, float)) else str(x)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("cases", nargs="*", help="cases of the table to compare (default: all)")
    ap.add_argument("--figures", default=os.path.join(HERE, "figures.json"))
    ap.add_argument("--bench", default=os.path.join(ROOT, "build", "bin", "walker-bench"))
    ap.add_argument("--json", help="a walker-bench --benchmark_format=json file to read "
                                   "instead of running the cases")
    ap.add_argument("--factor", type=float, default=2.0,
                    help="fail when a case is worse than this many times its figure")
    ap.add_argument("--list", action="store_true", help="print the table and exit")
    ap.epilog = "Arguments after -- go to walker-bench (e.g. -- --benchmark_out=b.json)."
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    a = ap.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    if a.factor < 1:
        ap.error("--factor must be >= 1")
    try:
        figures = load_figures(a.figures)
    except (OSError, ValueError) as e:
        print(f"compare.py: {e}", file=sys.stderr)
        return 2
    if a.list:
        for name, c in figures.items():
            print(f"{name}: {c['measure']} {c['figure']} ({c['better']} is better); {c.get('source', '')}")
        return 0
    unknown = [n for n in a.cases if n not in figures]
    if unknown:
        print(f"compare.py: not in {a.figures}: {', '.join(unknown)}", file=sys.stderr)
        return 2
    names = a.cases or list(figures)
    try:
        if a.json:
            with open(a.json, encoding="utf-8") as f:
                data = json.load(f)
        else:
            data = run_bench(a.bench, names, extra)
    except (OSError, ValueError, RuntimeError) as e:
        print(f"compare.py: {e}", file=sys.stderr)
        return 2
    results = results_by_case(data)

    status = 0
    print(f"{'case':40} {'measure':17} {'figure':>9} {'measured':>9} {'worse':>7}  verdict  residuals")
    for name in names:
        c = figures[name]
        r = results.get(name)
        if r is None or "error" in r:
            why = "missing from the results" if r is None else "error: " + r["error"]
            print(f"{name:40} {c['measure']:17} {fmt(c['figure']):>9} {'-':>9} {'-':>7}  MISSING  {why}")
            status = max(status, 2)
            continue
        value = r.get(c["measure"])
        if not isinstance(value, (int, float)) or not value > 0:
            print(f"{name:40} {c['measure']:17} {fmt(c['figure']):>9} {fmt(value):>9} {'-':>7}  MISSING  "
                  f"no positive {c['measure']}")
            status = max(status, 2)
            continue
        worse = c["figure"] / value if c["better"] == "higher" else value / c["figure"]
        bad = worse > a.factor or r.get("finished", 1) == 0
        if bad:
            status = max(status, 1)
        res = " ".join(f"{k}={fmt(r[k])}" for k in RESIDUALS if k in r)
        if r.get("finished", 1) == 0:
            res += " DID NOT FINISH"
        print(f"{name:40} {c['measure']:17} {fmt(c['figure']):>9} {fmt(value):>9} {worse:>6.2f}x  "
              f"{'WORSE' if bad else 'ok':7}  {res}")
    if status == 1:
        print(f"compare.py: a case is more than {a.factor:g}x worse than its committed figure",
              file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
