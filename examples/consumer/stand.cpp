// A model file (a preset, or the file given, e.g. one written by walker model import-urdf)
// built into a Simbody System with law (22) hosted in it, simulated for 0.5 s from its
// standing state, and checked as the suite checks a trial: the physics balance and the
// law's own energy closure.  Exits 0 when both hold.
#include <walker/controller/laws.hpp>
#include <walker/model/morphology.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/simulation/simulation.hpp>

#include <iostream>
#include <vector>

int main(int argc, char** argv) {
  using namespace walker;
  const model::Morphology robot = model::loadMorphology(argc > 1 ? argv[1] : "arachnid");
  host::HostOptions ho;
  ho.law.id = control::LawId::eq22;
  ho.law.gains = control::Gains::defaults(robot.jointCount());
  ho.mode = host::Mode::sampled;
  ho.rate_hz = 1000;
  sim::SimOptions so;
  so.duration = 0.5;
  so.integrator = sim::IntegratorKind::rk_merson;
  so.accuracy = 1e-6;
  sim::Simulation simulation(robot, ho, so);
  std::vector<sim::Sample> samples;
  const sim::RunResult r = simulation.run([&](const sim::Sample& s) { samples.push_back(s); });
  verify::CheckOptions co;
  co.accuracy = so.accuracy;
  co.law = simulation.host().options().law;  // the gains the checks recompute rates with
  co.mode = ho.mode;
  const verify::TrialChecks c = verify::runChecks(control::lawInfo(ho.law.id), samples, co, false, false);
  std::cout << robot.name << " under eq22 for " << r.t_end << " s: trunk at "
            << samples.back().trunk_pos[2] << " m; physics balance worst " << c.physics.worst
            << " J (tolerance " << c.physics.tol << "), closure worst " << c.closure.worst
            << " J (tolerance " << c.closure.tol << ")\n";
  return r.finished && c.physics.pass && c.closure.pass ? 0 : 1;
}
