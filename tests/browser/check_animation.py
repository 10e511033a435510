#!/usr/bin/python3
"""The animation test (CTest label `browser`): `walker animate`'s page in headless Chromium.

    check_animation.py --walker build/bin/walker --work DIR [--chromium chromium] [--self-test]
                       [--urdf ROBOT.urdf --feet LINK,... [--posture JOINT=VALUE,...]]

Writes a short run and its page (`walker simulate --out run.csv --animate run.html`), opens
the page in headless Chromium and checks

  1. the DOM after a virtual-time budget: <body data-status> starts with "ok" (the page
     writes "error: ..." there on any JavaScript error) and data-frames counts at least
     MIN_FRAMES rendered frames (short of them, once more with four times the budget: the
     frames a budget holds depend on the machine's load);
  2. a screenshot (--screenshot): a PNG that is not blank (the standard deviation of its
     grey levels exceeds MIN_STDDEV) and shows the walker (at least MIN_LEG_FRACTION of its
     pixels are saturated colours: the legs are drawn in saturated colours, everything
     else in greys) with its contact-force arrows (at least MIN_ARROW_FRACTION of the
     pixels are the arrows' magenta, #cc00cc; the run stands, so its feet are loaded).

With --urdf the run is of that robot, imported first (`walker model import-urdf`): the page
draws a general robot's bodies as the boxes of their inertia and the rods of its skeleton,
in the same colours, so the same checks apply.

--self-test shows that both checks can fail: a copy of the page with a JavaScript error
injected must be reported as an error, and a blank page's screenshot (and a uniform PNG
made here) must be refused.  Exit status 0 when every check passed, 1 otherwise.
Standard library only (zlib decodes the PNG).
"""
import argparse
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

MIN_FRAMES = 5
MIN_STDDEV = 8.0           # grey levels, 0-255
MIN_LEG_FRACTION = 0.002   # of the pixels
MIN_ARROW_FRACTION = 0.0001
TOOLBAR_ROWS = 40          # of the 1200x800 screenshot
BUDGET_MS = 3000           # virtual time the page runs before the DOM / screenshot is taken

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         # Chromium no longer falls back to software WebGL silently: opt in for this page.
         "--enable-unsafe-swiftshader"]


def chromium(binary, url, *extra, budget_ms=BUDGET_MS):
    """Runs headless Chromium on `url` with a fresh profile; returns its stdout."""
    profile = tempfile.mkdtemp(prefix="walker-chromium-")
    try:
        cmd = [binary] + FLAGS + ["--user-data-dir=" + profile,
                                  "--virtual-time-budget=%d" % budget_ms] + list(extra) + [url]
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
        if r.returncode != 0:
            raise RuntimeError("%s exited with %d: %s" % (binary, r.returncode,
                                                          r.stderr.decode(errors="replace")[-2000:]))
        return r.stdout.decode(errors="replace")
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def rendered_dom(binary, url):
    """The page's DOM after the virtual-time budget; once more with four times the budget
    if it rendered fewer than MIN_FRAMES frames without an error.  How many frames fit in a
    budget depends on the machine's load (SwiftShader renders on the CPU: 3 in a run beside
    a compile on 2 cores), not on the page; a page whose loop stops still fails the retry."""
    dom = chromium(binary, url, "--dump-dom")
    problems = check_dom(dom)
    if len(problems) == 1 and "frames rendered" in problems[0]:
        print("  %s; once more with a %d ms budget" % (problems[0], 4 * BUDGET_MS))
        dom = chromium(binary, url, "--dump-dom", budget_ms=4 * BUDGET_MS)
    return dom


def check_dom(dom):
    """Problems with the page's state as --dump-dom shows it (empty: none)."""
    m = re.search(r'<body[^>]*\bdata-status="([^"]*)"', dom)
    if not m:
        return ["no <body data-status=...> in the DOM: the page did not load"]
    status = m.group(1)
    problems = []
    if not status.startswith("ok"):
        problems.append("page status %r (expected 'ok, N frames')" % status)
    f = re.search(r'<body[^>]*\bdata-frames="(\d+)"', dom)
    frames = int(f.group(1)) if f else 0
    if frames < MIN_FRAMES:
        problems.append("%d frames rendered, expected at least %d" % (frames, MIN_FRAMES))
    return problems


def decode_png(data):
    """(width, height, channels, rows of bytes) of an 8-bit, non-interlaced PNG."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace:
        raise ValueError("unsupported PNG: depth %d, colour type %d, interlace %d"
                         % (depth, colour, interlace))
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, channels, rows


def check_png(data):
    """Problems with a screenshot (empty: none)."""
    width, height, channels, rows = decode_png(data)
    if channels < 3:
        return ["screenshot is grey-scale (colour type without RGB)"]
    n, s, s2, saturated, magenta = 0, 0.0, 0.0, 0, 0
    # The scene only: the page's toolbar (its blue slider is saturated too) is the top
    # TOOLBAR_ROWS rows.
    for line in rows[TOOLBAR_ROWS:]:
        for i in range(0, len(line), channels):
            r, g, b = line[i], line[i + 1], line[i + 2]
            grey = 0.299 * r + 0.587 * g + 0.114 * b
            n += 1
            s += grey
            s2 += grey * grey
            if abs(r - 204) < 40 and g < 60 and abs(b - 204) < 40:
                magenta += 1  # the arrows; not counted as the robot's saturated colours
            elif max(r, g, b) - min(r, g, b) > 80:
                saturated += 1
    mean = s / n
    stddev = max(0.0, s2 / n - mean * mean) ** 0.5
    problems = []
    if stddev < MIN_STDDEV:
        problems.append("screenshot is blank: grey-level standard deviation %.2f < %.1f"
                        % (stddev, MIN_STDDEV))
    if saturated < MIN_LEG_FRACTION * n:
        problems.append("screenshot shows no walker: %d of %d pixels in saturated colours "
                        "(< %.1f %%)" % (saturated, n, 100 * MIN_LEG_FRACTION))
    if magenta < MIN_ARROW_FRACTION * n:
        problems.append("screenshot shows no contact-force arrow: %d magenta pixels of %d" % (magenta, n))
    print("  screenshot %dx%d: grey mean %.1f, standard deviation %.1f, %.2f %% saturated, "
          "%.3f %% magenta pixels" % (width, height, mean, stddev, 100.0 * saturated / n,
                                      100.0 * magenta / n))
    return problems


def uniform_png(width, height, rgb):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    raw = b"".join(b"\x00" + bytes(rgb) * width for _ in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def screenshot(binary, url, path):
    if os.path.exists(path):
        os.remove(path)
    chromium(binary, url, "--window-size=1200,800", "--screenshot=" + path)
    with open(path, "rb") as f:
        return f.read()


def report(name, problems):
    print(("PASS " if not problems else "FAIL ") + name)
    for p in problems:
        print("  " + p)
    return not problems


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--walker", required=True)
    ap.add_argument("--chromium", default="chromium")
    ap.add_argument("--work", required=True)
    ap.add_argument("--self-test", action="store_true")
    ap.add_argument("--urdf", help="animate this robot, imported, instead of the walker")
    ap.add_argument("--feet", help="--urdf: the foot links")
    ap.add_argument("--posture", help="--urdf: its standing posture, JOINT=VALUE,...")
    a = ap.parse_args()
    if shutil.which(a.chromium) is None:
        print("FAIL: %s not found (Debian: apt-get install chromium; tools/bootstrap.sh does)"
              % a.chromium)
        return 1
    os.makedirs(a.work, exist_ok=True)
    csv = os.path.join(a.work, "run.csv")
    html = os.path.join(a.work, "run.html")
    t0 = time.time()
    morphology = []
    if a.urdf:
        model = os.path.join(a.work, "robot.json")
        subprocess.run([a.walker, "model", "import-urdf", a.urdf, "--feet", a.feet, "--out", model]
                       + (["--posture", a.posture] if a.posture else []),
                       check=True, stdout=subprocess.DEVNULL)
        morphology = ["--morphology", model]
    # A perturbed stance: the robot moves, its feet stay loaded (the arrows show).
    subprocess.run([a.walker, "simulate", "--law", "pd", "--duration", "1", "--perturb", "0.05",
                    "--seed", "2", "--quiet"] + morphology +
                   ["--out", csv, "--animate", html], check=True, stdout=subprocess.DEVNULL)
    ok = True
    if not a.self_test:
        ok &= report("page renders frames without JavaScript errors",
                     check_dom(rendered_dom(a.chromium, "file://" + os.path.abspath(html))))
        shot = os.path.join(a.work, "screenshot.png")
        ok &= report("screenshot %s shows the %s" % (shot, "robot" if a.urdf else "walker"),
                     check_png(screenshot(a.chromium, "file://" + os.path.abspath(html), shot)))
    else:
        # The checks must fail on wrong input.
        with open(html, encoding="utf-8") as f:
            page = f.read()
        broken = os.path.join(a.work, "broken.html")
        with open(broken, "w", encoding="utf-8") as f:
            f.write(page.replace("var RUN = ", "var RUN = undefined.injected_error || ", 1))
        dom = chromium(a.chromium, "file://" + os.path.abspath(broken), "--dump-dom")
        problems = check_dom(dom)
        ok &= report("a page with a JavaScript error is refused (%s)" % "; ".join(problems),
                     [] if problems and "error" in problems[0] else ["the broken page passed"])
        # The same page with every body grey (the trunk's colour): no robot in the colours.
        grey = os.path.join(a.work, "grey.html")
        with open(grey, "w", encoding="utf-8") as f:
            f.write(re.sub(r'"colour":"#[0-9a-f]{6}"', '"colour":"#8da0b6"', page))
        problems = check_png(screenshot(a.chromium, "file://" + os.path.abspath(grey),
                                        os.path.join(a.work, "grey.png")))
        ok &= report("a page whose bodies are all grey is refused (%s)" % "; ".join(problems),
                     [] if any("no walker" in p for p in problems) else ["the grey page passed"])
        blank = os.path.join(a.work, "blank.html")
        with open(blank, "w") as f:
            f.write("<!DOCTYPE html><html><body style='background:#f4f4f4'></body></html>")
        problems = check_png(screenshot(a.chromium, "file://" + os.path.abspath(blank),
                                        os.path.join(a.work, "blank.png")))
        ok &= report("a blank page's screenshot is refused",
                     [] if problems else ["the blank screenshot passed"])
        problems = check_png(uniform_png(64, 48, (141, 160, 182)))
        ok &= report("a uniform PNG is refused", [] if problems else ["the uniform PNG passed"])
        ok &= report("the DOM of a page that never loaded is refused",
                     [] if check_dom("<html><body></body></html>") else ["it passed"])
    print("took %.1f s" % (time.time() - t0))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
