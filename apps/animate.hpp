// `walker animate run.csv --out run.html` (and `walker simulate --animate FILE`): one
// self-contained HTML page that plays a run in 3-D, from a trajectory CSV of
// `walker simulate --out`.
//
// The page shows every body (boxes for the trunk segments, cylinders for the links, spheres
// for the feet, sized from the morphology), the contact force of the ground on each foot as
// an arrow from the foot's lowest point, the trunk's trajectory over the whole run, a time
// slider, play/pause (also the space bar), a playback speed, and a camera that follows the
// trunk (drag to orbit, wheel to zoom).  three.js and its OrbitControls (Debian's
// libjs-three) and the run's data are inlined: the page works opened from disk, with no
// network.  It writes its state into the DOM: <body data-status="ok, N frames"
// data-frames="N"> and the title, or "error: ..." on any JavaScript error (the browser test
// reads that back).
//
// Inputs, from the CSV: t; pose_<body>_{x,y,z,qw,qx,qy,qz} for every body of
// sim::bodyNames(); F_<leg>_{x,y,z}; trunk_{x,y,z}; kappa when present.  The body shapes
// come from the run's morphology: by default the file `walker simulate --out run.csv`
// writes beside the CSV, run.morphology.json (morphologyPathFor), or a preset or file named
// by AnimateOptions::morphology.
#pragma once

#include <ostream>
#include <string>

namespace walker::apps {

struct AnimateOptions {
  /// A preset name or morphology file; empty: morphologyPathFor(csv).
  std::string morphology;
};

/// The morphology file `walker simulate --out CSV` writes beside the CSV: the CSV's path
/// with its extension replaced by ".morphology.json" (run.csv -> run.morphology.json).
std::string morphologyPathFor(const std::string& csv_path);

/// Writes the page for the run in `csv_path` to `html_path`, reporting to `log`.
/// Returns 0 on success; 2 for an unreadable or malformed CSV, missing columns (all named),
/// a missing or invalid morphology (the message names the file and says how to give one),
/// a morphology whose bodies do not match the CSV's, or an output file that cannot be
/// written.
int animateRun(const std::string& csv_path, const std::string& html_path, std::ostream& log,
               const AnimateOptions& options = {});

}  // namespace walker::apps
