#include <walker/apps/stability.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <walker/io/files.hpp>
#include <walker/io/gnuplot.hpp>
#include <walker/model/morphology.hpp>
#include <walker/verification/simulation/controller_file.hpp>
#include <walker/verification/suite/stability_study.hpp>

namespace walker::apps {
namespace {

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string modeLine(const verify::LinearMode& m) {
  std::string s = "lambda = " + fmt("%+.4g", m.growth_rate);
  if (m.eigenvalue.imag() != 0) s += fmt(" +- %.4gi", std::abs(m.eigenvalue.imag()));
  s += " /s";
  if (m.frequency_hz > 0) s += " (" + fmt("%.3g", m.frequency_hz) + " Hz)";
  s += ":";
  for (const auto& [name, share] : m.shape) s += " " + name + " " + fmt("%.0f", 100 * share) + "%";
  return s;
}

void writeMap(const std::vector<verify::MapPoint>& map, const std::string& law,
              const std::filesystem::path& dir, std::ostream& out) {
  std::filesystem::create_directories(dir);
  std::ostringstream csv, dat;
  csv << "K_P,K_D,equilibrium,growth,frequency_hz,mode\n";
  double span = 0;
  for (const verify::MapPoint& p : map) {
    csv << p.kp << "," << p.kd << "," << (p.equilibrium ? 1 : 0) << "," << p.growth << ","
        << p.frequency_hz << "," << p.mode << "\n";
    if (p.equilibrium && std::isfinite(p.growth)) {
      dat << p.kp << " " << p.kd << " " << p.growth << "\n";
      span = std::max(span, std::abs(p.growth));
    }
  }
  io::writeFileAtomically(dir / "stability_map.csv", csv.str());
  io::writeFileAtomically(dir / "stability_map.dat", dat.str());
  if (!(span > 0)) span = 1;
  std::ostringstream gp;
  gp << "set terminal pngcairo size 800,600\nset output 'stability_map.png'\n"
     << "set logscale xy\nset xlabel 'K_P [N m/rad]'\nset ylabel 'K_D [N m s/rad]'\n"
     << "set title " << io::gnuplotString("law " + law + ": largest real part of the "
                                          "linearized closed loop's eigenvalues [1/s]")
     << "\nset cbrange [" << -span << ":" << span << "]\n"
     << "set palette defined (0 'blue', 0.5 'white', 1 'red')\n"
     << "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n"
     << "set key outside bottom center\n"
     << "plot 'stability_map.dat' using 1:2:3 with points pt 5 ps 5 palette notitle, \\\n"
     << "     '' using 1:($3 < 0 ? $2 : 1/0) with points pt 6 ps 5 lc 'black' "
        "title 'stable: every non-neutral Re {/Symbol l} < 0'\n";
  io::writeFileAtomically(dir / "stability_map.gp", gp.str());
  const std::string problem = io::runGnuplot("gnuplot", dir, "stability_map", dir);
  out << "  wrote " << (dir / "stability_map.csv").string()
      << (problem.empty() ? " and " + (dir / "stability_map.png").string()
                          : " (no plot: " + problem + ")")
      << "\n";
}

}  // namespace

GridSpec parseGrid(const std::string& option, const std::string& text) {
  GridSpec g;
  char sep1 = 0, sep2 = 0;
  std::istringstream in(text);
  if (!(in >> g.lo >> sep1 >> g.hi >> sep2 >> g.n) || sep1 != ':' || sep2 != ':' ||
      !(in >> std::ws).eof() || !(g.lo > 0 && g.lo <= g.hi && std::isfinite(g.hi)) ||
      g.n < 1 || g.n > 50)
    throw std::invalid_argument(option + " '" + text +
                                "': expected LO:HI:N with 0 < LO <= HI and 1 <= N <= 50");
  return g;
}

int runStability(const StabilityArgs& a, std::ostream& out) {
  if (a.map_kp.empty() != a.map_kd.empty())
    throw std::invalid_argument("--map-kp and --map-kd: give both or neither");
  if (!a.map_kp.empty() && a.out.empty())
    throw std::invalid_argument("--map-kp needs --out DIR (the map's CSV and PNG)");
  if (!(a.observe >= 0 && a.observe <= 100))
    throw std::invalid_argument("--observe " + std::to_string(a.observe) +
                                ": expected a duration in [0, 100] s");
  if (a.modes < 1) throw std::invalid_argument("--modes " + std::to_string(a.modes) + ": expected >= 1");
  const model::Morphology morph = model::loadMorphology(a.morphology);
  verify::RunSpec spec = a.run;
  spec.law = control::parseLawId(a.law);
  const verify::ControllerFile cf = a.controller.empty()
                                        ? verify::defaultController(morph)
                                        : verify::loadControllerFile(a.controller, morph.jointCount());
  spec.gains = cf.gains;
  spec.law36 = cf.law36;
  const control::Gains g = spec.gains ? *spec.gains : control::Gains::defaults(morph.jointCount());
  out << "walker stability: " << morph.name << ", law " << a.law << ", continuous, mechanics "
      << model::toString(spec.mechanics) << ", PSS " << control::toString(spec.pss) << " eps "
      << spec.eps << ", K_P " << g.K_P.mean() << ", K_D " << g.K_D.mean() << " (means)\n";
  int status = 0;
  const verify::StabilityPoint p = verify::analyseStability(morph, spec);
  const verify::EquilibriumResult& e = p.equilibrium;
  out << "  equilibrium: " << (e.converged ? "found" : "NOT FOUND (" + e.message + ")")
      << ", residual " << fmt("%.2e", e.residual) << ", " << e.feet_loaded << " of "
      << morph.footCount() << " feet loaded (least " << fmt("%.3g", e.min_foot_load)
      << " N), trunk height " << fmt("%.4f", p.trunk_height) << " m\n";
  if (!p.linear) return 1;
  const verify::Linearization& lin = *p.linear;
  out << "  linearized: " << lin.A.rows() << " states (" << lin.coordinates.size()
      << " coordinates and their speeds, less the flat ground's symmetries); the largest real "
         "parts that are not neutral:\n";
  int shown = 0;
  for (std::size_t i = 0; i < lin.modes.size() && shown < a.modes; ++i) {
    const verify::LinearMode& m = lin.modes[i];
    if (std::abs(m.growth_rate) < verify::kNeutralRate) continue;
    if (m.eigenvalue.imag() < 0) continue;  // its conjugate is printed
    out << "    " << modeLine(m) << "\n";
    ++shown;
  }
  const std::string verdict = lin.verdict();
  out << "  verdict: " << (verdict == "unstable" ? "UNSTABLE" : verdict) << " at the equilibrium "
      << "(largest Re lambda of the non-neutral modes " << fmt("%+.4g", lin.dominant().growth_rate)
      << " /s; " << lin.neutralCount() << " neutral, |Re| < " << verify::kNeutralRate << " /s)"
      << (verdict == "unstable" ? ": it cannot be GAS here" : "") << "\n";
  if (a.observe > 0) {
    const verify::GrowthObservation o = verify::observeGrowth(morph, spec, p, a.observe);
    if (!o.error.empty()) {
      out << "  observation: FAILED: " << o.error << "\n";
      status = 1;
    } else {
      out << "  observation (the equilibrium displaced by 1e-7 along the dominant mode, "
          << a.observe << " s continuous, CPodes 1e-9): growth " << fmt("%+.4g", o.observed)
          << " /s fitted over t = " << fmt("%.3g", o.t_from) << ".." << fmt("%.3g", o.t_to)
          << " s, predicted " << fmt("%+.4g", o.predicted) << " /s (ratio "
          << fmt("%.3f", o.observed / o.predicted) << "); displacement " << fmt("%.2e", o.d_start)
          << " -> " << fmt("%.2e", o.d_end) << "\n";
    }
  }
  if (!a.map_kp.empty()) {
    const GridSpec kp = parseGrid("--map-kp", a.map_kp), kd = parseGrid("--map-kd", a.map_kd);
    const auto map = verify::stabilityMap(morph, spec, verify::logSpaced(kp.lo, kp.hi, kp.n),
                                          verify::logSpaced(kd.lo, kd.hi, kd.n));
    out << "  map: largest Re lambda [1/s] (rows K_P, columns K_D; '-' no equilibrium with "
           "every foot loaded)\n  " << "  K_P \\ K_D";
    const auto kds = verify::logSpaced(kd.lo, kd.hi, kd.n);
    for (double d : kds) out << fmt("%9.3g", d);
    out << "\n";
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (i % kds.size() == 0) out << "  " << fmt("%10.3g", map[i].kp);
      out << (map[i].equilibrium ? fmt("%9.3g", map[i].growth) : std::string("        -"));
      if (i % kds.size() + 1 == kds.size()) out << "\n";
    }
    writeMap(map, a.law, a.out, out);
  }
  return status;
}

}  // namespace walker::apps
