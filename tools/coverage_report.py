#!/usr/bin/python3
"""The law core's coverage from gcovr's JSON (tools/coverage.sh runs it; docs/dev.md).

    coverage_report.py GCOVR_JSON FLOOR_FILE REASONS_FILE

Prints line and branch coverage of every file of controller/ and controller/simbody/ and of
the two groups; then every line of controller/laws.cpp, controller/pss.cpp and the law
files controller/laws/*.cpp (and of the host's files, controller/simbody/host*, for
information) with a branch the run never took, with the reason REASONS_FILE gives for it.
Exit status 1 if a figure of FLOOR_FILE is not met or an unreached branch of laws.cpp,
pss.cpp or a law file has no reason; 2 on unreadable input.  A reason that names a line
with no unreached branch any more is reported as a note.

FLOOR_FILE: lines "<file or group> line|branch <percent>" (# comments); a group is
"controller/" (the pure core, controller/simbody/ excluded) or "controller/simbody/".
REASONS_FILE: lines "<file>: <the line's source text, stripped> :: <reason>", or
"<file>:<first>-<last> :: <reason>" for every unreached line in that range (# comments).
"""
import json
import re
import sys

REQUIRED = ("controller/laws.cpp", "controller/pss.cpp")
# One file per law (controller/laws/<id>.cpp, and the replay kit beside them): each is held
# to the rule laws.cpp is, with no list to keep here.
REQUIRED_DIR = "controller/laws/"
# The host, one job a file (controller/simbody/host_impl.hpp lists them).  Its internal
# header holds the inline code of each force evaluation (host.cpp's until the split): it is
# counted with them, though gcovr names it by the include root it is read through
# (build/layers/<layer>/walker/controller/simbody/host_impl.hpp).
HOST_HEADER = "controller/simbody/host_impl.hpp"
HOST = tuple(f"controller/simbody/{f}.cpp"
             for f in ("host", "host_measure", "host_ledger", "host_hold")) + (HOST_HEADER,)
LISTED = REQUIRED + HOST


def is_required(name):
    return name in REQUIRED or name.startswith(REQUIRED_DIR)


def fail_input(what):
    print(f"coverage: {what}", file=sys.stderr)
    sys.exit(2)


def read_lines(path):
    try:
        with open(path, encoding="utf-8") as f:
            return [l.rstrip("\n") for l in f]
    except OSError as e:
        fail_input(f"cannot read {path}: {e.strerror}")


def group_of(name):
    if name.startswith("controller/simbody/"):
        return "controller/simbody/"
    if name.startswith("controller/"):
        return "controller/"
    return None


def pct(hit, total):
    return 100.0 * hit / total if total else 100.0


def main(argv):
    if len(argv) != 4:
        fail_input("usage: coverage_report.py GCOVR_JSON FLOOR_FILE REASONS_FILE")
    try:
        with open(argv[1], encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError) as e:
        fail_input(f"cannot read gcovr's JSON {argv[1]}: {e}")

    figures = {}  # name -> [lines hit, lines, branches hit, branches]
    unreached = {}  # file -> [(line number, source text, branches not taken, branches)]
    sources = {}
    for entry in data.get("files", []):
        name = entry["file"]
        if name.endswith("/walker/" + HOST_HEADER):
            name = HOST_HEADER
        group = group_of(name)
        if group is None:
            continue
        try:
            with open(name, encoding="utf-8") as f:
                sources[name] = f.read().split("\n")
        except OSError as e:
            fail_input(f"cannot read the source {name}: {e.strerror}")
        mine = figures.setdefault(name, [0, 0, 0, 0])
        grp = figures.setdefault(group, [0, 0, 0, 0])
        for line in entry["lines"]:
            if line.get("gcovr/noncode"):
                continue
            branches = line.get("branches", [])
            taken = sum(1 for b in branches if b["count"] > 0)
            for fig in (mine, grp):
                fig[0] += line["count"] > 0
                fig[1] += 1
                fig[2] += taken
                fig[3] += len(branches)
            if taken < len(branches):
                n = line["line_number"]
                unreached.setdefault(name, []).append(
                    (n, sources[name][n - 1].strip(), len(branches) - taken, len(branches)))

    problems = []
    for must in LISTED:
        if must not in figures:
            problems.append(f"{must}: no coverage data (was the law core built with "
                            "-DWALKER_COVERAGE=ON and run?)")

    print("coverage of the law core (lines and branches reached; exception branches "
          "excluded):")
    print(f"  {'':34} {'lines':>16} {'branches':>16}")
    order = sorted(n for n in figures if not n.endswith("/")) + ["controller/",
                                                                 "controller/simbody/"]
    for name in order:
        if name not in figures:
            continue
        lh, lt, bh, bt = figures[name]
        print(f"  {name:34} {lh:5}/{lt:<5} {pct(lh, lt):5.1f} % {bh:5}/{bt:<5} "
              f"{pct(bh, bt):5.1f} %")

    reasons = {}  # (file, text) -> reason
    ranges = []  # [file, first line, last line, reason, used]
    for k, raw in enumerate(read_lines(argv[3]), 1):
        s = raw.strip()
        if not s or s.startswith("#"):
            continue
        head, sep, reason = s.partition(" :: ")
        rng = re.fullmatch(r"(\S+):(\d+)-(\d+)", head)
        if sep and rng and reason.strip():
            ranges.append([rng.group(1), int(rng.group(2)), int(rng.group(3)), reason.strip(),
                           False])
            continue
        fname, sep2, text = head.partition(": ")
        if not sep or not sep2 or not reason.strip():
            fail_input(f"{argv[3]}:{k}: expected '<file>: <source line> :: <reason>' or "
                       f"'<file>:<first>-<last> :: <reason>', found '{s}'")
        reasons[(fname, text.strip())] = reason.strip()

    used = set()
    listed = list(LISTED) + sorted(n for n in figures if n.startswith(REQUIRED_DIR))
    for name in listed:
        rows = unreached.get(name, [])
        print(f"{name}: {len(rows)} line(s) with a branch never taken"
              + (":" if rows else ""))
        for n, text, missed, total in rows:
            reason = reasons.get((name, text))
            if reason:
                used.add((name, text))
            else:
                for r in ranges:
                    if r[0] == name and r[1] <= n <= r[2]:
                        reason, r[4] = r[3], True
                        break
            if not reason and is_required(name):
                problems.append(f"{name}:{n}: branch never taken and no reason given in "
                                f"{argv[3]}: {text}")
            print(f"  {n:4}  {missed}/{total} not taken  {text}")
            print(f"        reason: {reason or '(none given)'}")
    for key in reasons:
        if key not in used:
            print(f"coverage: note: {argv[3]}: the reason for {key[0]} '{key[1]}' names no "
                  "line with a branch never taken (reached now, or the line changed)")

    for r in ranges:
        if not r[4]:
            print(f"coverage: note: {argv[3]}: the reason for {r[0]}:{r[1]}-{r[2]} names no "
                  "line with a branch never taken (reached now, or the lines moved)")

    for k, raw in enumerate(read_lines(argv[2]), 1):
        s = raw.split("#", 1)[0].strip()
        if not s:
            continue
        parts = s.split()
        try:
            name, kind, floor = parts[0], parts[1], float(parts[2])
            if len(parts) != 3 or kind not in ("line", "branch"):
                raise ValueError
        except (IndexError, ValueError):
            fail_input(f"{argv[2]}:{k}: expected '<file or group> line|branch <percent>', "
                       f"found '{s}'")
        if name not in figures:
            problems.append(f"{argv[2]}:{k}: {name}: no coverage data")
            continue
        lh, lt, bh, bt = figures[name]
        got = pct(lh, lt) if kind == "line" else pct(bh, bt)
        status = "ok" if got >= floor else "BELOW THE FLOOR"
        print(f"floor: {name} {kind} {got:.1f} % (floor {floor:.1f} %) {status}")
        if got < floor:
            problems.append(f"{name}: {kind} coverage {got:.1f} % below its floor "
                            f"{floor:.1f} % ({argv[2]}:{k})")

    for p in problems:
        print(f"coverage: FAILED: {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
