#include <walker/verification/simulation/simulation.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <walker/core/demand.hpp>
#include <walker/verification/simulation/run_limits.hpp>

namespace walker::sim {

namespace {

std::unique_ptr<SimTK::Integrator> makeIntegrator(const SimTK::System& sys,
                                                  const SimOptions& o) {
  std::unique_ptr<SimTK::Integrator> integ;
  switch (o.integrator) {
    case IntegratorKind::cpodes:
      integ = std::make_unique<SimTK::CPodesIntegrator>(sys, SimTK::CPodes::BDF,
                                                        SimTK::CPodes::Newton);
      break;
    case IntegratorKind::rk_merson:
      integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(sys);
      break;
    case IntegratorKind::rk3:
      integ = std::make_unique<SimTK::RungeKutta3Integrator>(sys);
      break;
    case IntegratorKind::semi_explicit_euler2:
      integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(sys);
      integ->setFixedStepSize(o.fixed_step);
      break;
    case IntegratorKind::semi_explicit_euler:
      integ = std::make_unique<SimTK::SemiExplicitEulerIntegrator>(sys, o.fixed_step);
      break;
    case IntegratorKind::rk_merson_fixed:
      throw std::logic_error("makeIntegrator: rk-merson-fixed is driven by runFixed");
  }
  integ->setAccuracy(o.accuracy);
  return integ;
}

void validate(const SimOptions& o) {
  auto bad = [](const char* field, double v, const char* expected) {
    std::ostringstream os;
    os << field << " = " << v << ": expected " << expected;
    throw std::invalid_argument(os.str());
  };
  if (!(o.duration >= verify::limits::kMinDuration && o.duration <= verify::limits::kMaxDuration))
    bad("duration", o.duration, "in [1e-3, 1e4] s");
  if (!(o.output_interval > 0 && std::isfinite(o.output_interval)))
    bad("output interval", o.output_interval, "> 0");
  if (o.duration / o.output_interval > verify::limits::kMaxOutputSamples)
    bad("output interval", o.output_interval, "at least duration / 1e7 (at most 1e7 output samples)");
  if (!(o.accuracy > 0 && o.accuracy < 1)) bad("accuracy", o.accuracy, "in (0, 1)");
  if (!(o.fixed_step > 0 && std::isfinite(o.fixed_step))) bad("fixed step", o.fixed_step, "> 0");
  if (o.integrator == IntegratorKind::rk_merson_fixed &&
      !(o.substeps >= 2 && o.substeps <= 1000 && o.substeps % 2 == 0))
    bad("substeps", o.substeps, "an even number from 2 to 1000 (rk-merson-fixed halves it)");
}

// rk-merson-fixed's requirements on the host and the start (validate() has the options').
void validateFixed(const host::HostOptions& ho, const SimOptions& o, double t0) {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (ho.mode != host::Mode::sampled)
    bad("integrator rk-merson-fixed: mode is continuous: expected sampled (its steps are "
        "synchronised with the control samples)");
  const double m = o.output_interval * ho.rate_hz;
  if (!(m >= 1 && std::abs(m - std::round(m)) < 1e-9)) {
    std::ostringstream os;
    os << "output interval = " << o.output_interval << " s: with rk-merson-fixed expected a "
       << "whole number of control periods (1 / " << ho.rate_hz << " Hz)";
    bad(os.str());
  }
  const double k0 = t0 * ho.rate_hz;
  if (std::abs(k0 - std::round(k0)) > 1e-9) {
    std::ostringstream os;
    os << "start time = " << t0 << " s: with rk-merson-fixed expected a sample instant";
    bad(os.str());
  }
}

bool allFinite(const SimTK::State& s) {
  for (const SimTK::Vector* v : {&s.getQ(), &s.getU(), &s.getZ()})
    for (int i = 0; i < v->size(); ++i)
      if (!std::isfinite((*v)[i])) return false;
  return true;
}

}  // namespace

Simulation::Simulation(const model::Morphology& morphology, host::HostOptions host_options,
                       SimOptions sim_options, model::Mechanics mechanics)
    : model_(std::make_unique<model::WalkerModel>(morphology, mechanics)), opts_(sim_options) {
  validate(opts_);
  host_ = std::make_unique<host::ControllerHost>(model_->legged(), std::move(host_options));
  model_->finalize();
  initial_ = model_->standingState();
  recorder_ = std::make_unique<Recorder>(*host_, opts_.replay);
}

Simulation::~Simulation() = default;

RunResult Simulation::run(const std::function<void(const Sample&)>& on_sample) {
  SimTK::State s = initial_;
  model_->applyMechanics(s);
  return runHosted(*host_, s, opts_, on_sample, cancel_);
}

namespace {

/// Whether a run must stop now (the budgets, an interrupt, a non-finite state): sets r's
/// stop and its words.
bool budgetExceeded(const SimOptions& opts, const std::atomic<bool>* cancel, long steps,
                    double wall, const SimTK::State& s, RunResult& r) {
  auto stop = [&](StopReason why, std::string words) {
    r.stop = why;
    r.stop_reason = std::move(words);
    return true;
  };
  if (cancel && cancel->load()) return stop(StopReason::interrupted, "interrupted");
  if (steps > opts.max_steps)
    return stop(StopReason::step_budget,
                "step budget of " + std::to_string(opts.max_steps) + " steps exceeded");
  if (wall > opts.max_wall_seconds)
    return stop(StopReason::wall_budget, "wall-time budget of " +
                                             std::to_string(opts.max_wall_seconds) + " s exceeded");
  if (!allFinite(s))
    return stop(StopReason::non_finite, "non-finite state at t = " + std::to_string(s.getTime()));
  return false;
}

Sample::EnergyTerms minus(const Sample::EnergyTerms& a, const Sample::EnergyTerms& b) {
  Sample::EnergyTerms d;
  d.kinetic_energy = a.kinetic_energy - b.kinetic_energy;
  d.potential_gravity = a.potential_gravity - b.potential_gravity;
  d.spring_energy = a.spring_energy - b.spring_energy;
  d.ledger = host::difference(b.ledger, a.ledger);
  return d;
}

/// Integrates [t, t1] with a TimeStepper (it handles the host's sample event at t1 on the
/// next call) in at most `max_calls` stepTo calls.
void stepToExactly(SimTK::TimeStepper& ts, const SimTK::Integrator& integ, double t1,
                   int max_calls) {
  for (int calls = 0; integ.getTime() < t1; ++calls) {
    if (calls == max_calls)
      throw std::runtime_error("rk-merson-fixed: no progress to t = " + std::to_string(t1) +
                               " after " + std::to_string(max_calls) + " calls");
    ts.stepTo(t1);
  }
}

// rk-merson-fixed (docs/theory.md section 5.3, "Fixed steps").  The held torque is constant
// on each hold interval [t_k, t_k+1], so the interval is integrated by RK-Merson with
// `substeps` fixed steps h = 1 / (rate · substeps) ending exactly at t_k+1 (no error
// control, no step-size history to lose at the sample), and a second time from the same
// State with substeps / 2 steps of 2h.  The difference of the energy terms at t_k+1
// (2h minus h) estimates the error the interval committed; the run continues from the
// h-trajectory.  A balance that the exact solution keeps constant changes on the
// h-trajectory by exactly the sum of its per-interval changes, and where the motion is
// smooth the doubling over-estimates each (RK-Merson's error falls 16-fold per halving).
// An error that is not the integration's (a ledger that integrates the wrong power, a law
// whose balance does not close) is the same on both trajectories and does not enter the
// estimate.  It is an estimate, not a bound: where a foot touches down inside an interval
// the contact force has a kink, the 2h and h errors need not be in the ratio of the order,
// and the estimate can fall short (measured: 2.8-fold at a drop's touchdown), which is why
// the suites refuse this integrator.
RunResult runFixed(const host::ControllerHost& host, const SimTK::State& s0,
                   const SimOptions& opts, const std::function<void(const Sample&)>& on_sample,
                   const std::atomic<bool>* cancel) {
  const host::HostOptions& ho = host.options();
  validateFixed(ho, opts, s0.getTime());
  const SimTK::MultibodySystem& system = host.system().system;
  const Recorder recorder(host, opts.replay);
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - wall0).count(); };
  const double rate = ho.rate_hz, h = 1.0 / (rate * opts.substeps);
  SimTK::RungeKuttaMersonIntegrator fine(system), coarse(system);
  fine.setFixedStepSize(h);
  coarse.setFixedStepSize(2 * h);
  for (SimTK::Integrator* i : std::initializer_list<SimTK::Integrator*>{&fine, &coarse}) {
    i->setAccuracy(opts.accuracy);  // the quaternions' projection tolerance only
    i->setAllowInterpolation(false);
  }
  SimTK::TimeStepper ts_fine(system, fine), ts_coarse(system, coarse);
  ts_fine.setReportAllSignificantStates(true);
  ts_coarse.setReportAllSignificantStates(true);
  const int max_calls = 4 * opts.substeps + 8;
  const long k0 = std::lround(s0.getTime() * rate);
  const long per_output = std::lround(opts.output_interval * rate);
  const double t_end = s0.getTime() + opts.duration;
  const long intervals = static_cast<long>(std::ceil(opts.duration * rate - 1e-9));
  RunResult r;
  long coarse_steps = 0;
  std::vector<Sample::EnergyTerms> since_output;  // one per hold interval
  auto record = [&](const SimTK::State& s) {
    if (on_sample) {
      Sample x = recorder.record(s);
      x.has_step_error = true;
      x.step_error = since_output;
      on_sample(x);
    }
    since_output.clear();
  };
  try {
    ts_fine.initialize(s0);
    record(fine.getState());
    for (long k = 1; k <= intervals; ++k) {
      // The last interval ends at the duration, which may fall between two samples.
      const double t_grid = static_cast<double>(k0 + k) / rate;
      const double t1 = k == intervals ? std::min(t_grid, t_end) : t_grid;
      coarse.resetAllStatistics();
      ts_coarse.initialize(fine.getState());
      stepToExactly(ts_coarse, coarse, t1, max_calls);
      coarse_steps += coarse.getNumStepsTaken();
      stepToExactly(ts_fine, fine, t1, max_calls);
      if (budgetExceeded(opts, cancel, fine.getNumStepsTaken() + coarse_steps, elapsed(),
                         fine.getState(), r))
        break;
      if (!allFinite(coarse.getState())) {
        r.stop = StopReason::non_finite;
        r.stop_reason = "non-finite state of the 2h integration at t = " + std::to_string(t1);
        break;
      }
      since_output.push_back(
          minus(recorder.energyTerms(coarse.getState()), recorder.energyTerms(fine.getState())));
      // The sample at t1 if it is a sample instant (its torque holds on the next interval),
      // then the output there.
      if (t1 == t_grid) {
        host.sample(fine.updAdvancedState());
        fine.reinitialize(SimTK::Stage::Dynamics, false);
      }
      if (k % per_output == 0 || k == intervals) record(fine.getState());
    }
    r.finished = r.stop == StopReason::none;
  } catch (const InvariantError&) {
    throw;  // a bug, not a failed integration
  } catch (const std::exception& e) {
    r.stop = StopReason::integrator_failed;
    r.stop_reason = std::string("integrator failed: ") + e.what();
  }
  r.t_end = fine.getTime();
  r.steps = fine.getNumStepsTaken() + coarse_steps;
  r.wall_seconds = elapsed();
  return r;
}

}  // namespace

RunResult runHosted(const host::ControllerHost& host, const SimTK::State& initial,
                    const SimOptions& opts, const std::function<void(const Sample&)>& on_sample,
                    const std::atomic<bool>* cancel) {
  validate(opts);
  SimTK::State s0 = initial;
  host.initialize(s0);
  if (opts.integrator == IntegratorKind::rk_merson_fixed)
    return runFixed(host, s0, opts, on_sample, cancel);
  const SimTK::MultibodySystem& system = host.system().system;
  const Recorder recorder(host, opts.replay);
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  RunResult r;
  auto integ = makeIntegrator(system, opts);
  const host::HostOptions& ho = host.options();
  const bool sampled = ho.mode == host::Mode::sampled;
  // Sampled mode: every stepTo ends exactly where asked (no interpolated states), since
  // sampleNow() changes the advanced State at an output instant; the sample events end the
  // steps there anyway.  Continuous mode records the integrator's interpolated State at an
  // output instant and lets its steps run past it: making CPodes stop at every output
  // (a tstop each 0.01 s) cut its steps to the output grid and cost it a Newton
  // convergence failure and a new finite-difference Jacobian on most steps, 8029 steps for
  // the 20 s pd stand instead of 1054 (issue 22, benchmarks/README.md).  Either way stepTo
  // returns after at most kInternalStepLimit internal steps, so that the budgets below are
  // checked while a long interval is being integrated, not only after it.
  integ->setAllowInterpolation(!sampled);
  integ->setInternalStepLimit(kInternalStepLimit);
  SimTK::TimeStepper ts(system, *integ);
  ts.setReportAllSignificantStates(true);  // return at step limits too (the budgets)
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - wall0).count(); };
  // Output instants.  In sampled mode, when the output interval is a whole number m of
  // control periods, the k-th output is at (k m) / rate: exactly a sample instant of the
  // host (its t_j = j / rate), so that the replay sees the torque held from there.
  const double t0 = s0.getTime();
  const double m = sampled ? opts.output_interval * ho.rate_hz : 0;
  const bool aligned = sampled && t0 == 0 && std::abs(m - std::round(m)) < 1e-9 && m >= 1;
  auto outputTime = [&](long k) {
    const double t = aligned ? (k * std::round(m)) / ho.rate_hz : t0 + k * opts.output_interval;
    return std::min(t, t0 + opts.duration);
  };
  // Sampled mode: an output instant that is also a sample instant (k / rate exactly, as
  // the host's event handler computes them) is recorded after the sample taken there (the
  // event handler would take it only when the next interval starts).
  auto sampleNow = [&] {
    const double t = integ->getTime();
    if (!sampled || host.heldSampleTime(integ->getState()) == t) return;
    if (std::round(t * ho.rate_hz) / ho.rate_hz != t) return;  // between samples
    host.sample(integ->updAdvancedState());
    integ->reinitialize(SimTK::Stage::Dynamics, false);
  };
  try {
    ts.initialize(s0);
    if (on_sample) on_sample(recorder.record(integ->getState()));
    const long n_out = static_cast<long>(std::ceil(opts.duration / opts.output_interval - 1e-9));
    for (long k = 1; k <= n_out && r.stop == StopReason::none; ++k) {
      const double target = outputTime(k);
      // The first stepTo after initialize may return at the start of the interval.
      while (integ->getTime() < target) {
        if (ts.stepTo(target) == SimTK::Integrator::ReachedStepLimit) ++r.step_limit_returns;
        if (budgetExceeded(opts, cancel, integ->getNumStepsTaken(), elapsed(), integ->getState(),
                           r))
          break;
      }
      if (r.stop != StopReason::none) break;
      sampleNow();
      if (on_sample) on_sample(recorder.record(integ->getState()));
    }
    r.finished = r.stop == StopReason::none;
  } catch (const InvariantError&) {
    throw;  // a bug, not a failed integration
  } catch (const std::exception& e) {
    r.stop = StopReason::integrator_failed;
    r.stop_reason = std::string("integrator failed: ") + e.what();
  }
  r.t_end = integ->getTime();
  r.steps = integ->getNumStepsTaken();
  r.wall_seconds = elapsed();
  return r;
}

// The header and every row from the one schema (verification/simulation/csv_schema.hpp), the
// rows by std::to_chars into one buffer per row (one stream write, no locale, no
// flush): the shortest decimal that reads back as the same double (strtod, Python's float),
// i.e. at most 17 significant digits.  The header goes out with the first row, so that
// every write, and every failure to write, happens in write(): a row of several kB goes
// straight to the file (libstdc++ bypasses its buffer for writes of 1 kB and more), and
// io::AtomicFile::good(), called right after write(), must see the errno of that failure.
// The header and the rows write W_act and W_c by name among the energy columns, then the
// ledger's other terms from index 2 on: the table must start with those two.
static_assert(host::kLedgerTerms[0].member == &host::Ledger::W_act &&
                  host::kLedgerTerms[1].member == &host::Ledger::W_c,
              "CsvWriter: kLedgerTerms[0..1] must be W_act and W_c");

CsvWriter::CsvWriter(std::ostream& out, const model::WalkerModel& model, control::LawId law)
    : out_(out) {
  csv::Entities e;
  for (const control::LawOutput& o : control::lawEntry(law).outputs) e.law_outputs.push_back(o.name);
  for (const auto& j : model.joints()) e.joints.push_back(j.name);
  for (const auto& f : model.feet()) e.feet.push_back(f.name);
  e.bodies = bodyNames(model.morphology());
  columns_ = csv::fileColumns(e);
  for (const csv::FileColumn& c : columns_) header_ += (header_.empty() ? "" : ",") + c.name;
  header_ += '\n';
  first_.assign(columns_.size(), 0.0);
}

namespace {

/// Appends text to a row buffer sized for the header's column count (kMaxField each).
struct RowBuffer {
  char* p;
  char* end;
  void put(double x) {
    const std::to_chars_result r = std::to_chars(p, end, x);
    if (r.ec != std::errc()) throw std::logic_error("CsvWriter: row buffer too small");
    p = r.ptr;
  }
  void sep() { *p++ = ','; }
};

/// The longest field: "-2.2250738585072014e-308" is 24 characters; and its comma.  (The
/// counts and flags, pss_active and feet_in_contact, are whole doubles: "1", "4".)
constexpr std::size_t kMaxField = 26;

}  // namespace

void CsvWriter::write(const Sample& s) {
  row_.resize(columns_.size() * kMaxField + 1);
  RowBuffer b{row_.data(), row_.data() + row_.size()};
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    const csv::FileColumn& c = columns_[i];
    double x = c.column->value(s, c.k);
    if (c.column->from_first_row) {
      if (!started_) first_[i] = x;
      x -= first_[i];
    }
    if (i) b.sep();
    b.put(x);
  }
  started_ = true;
  *b.p++ = '\n';
  if (!header_.empty()) {
    out_.write(header_.data(), static_cast<std::streamsize>(header_.size()));
    header_.clear();
  }
  out_.write(row_.data(), b.p - row_.data());
}

std::vector<std::string> bodyNames(const model::Morphology& m) {
  if (m.isRobot()) {  // a general robot: its floating base, then the body each joint moves
    const model::Robot& r = m.robot();
    std::vector<std::string> names = {r.bodies.front().name};
    for (int b : r.joint_bodies) names.push_back(r.bodies.at(b).name);
    return names;
  }
  static const char* kLinks[3] = {"coxa", "femur", "tibia"};
  std::vector<std::string> names = {"trunk_middle"};
  for (const model::Leg& leg : m.walker().legs)
    for (const char* link : kLinks) names.push_back(leg.name + "_" + link);
  for (const model::TrunkJoint& tj : m.walker().trunk_joints) names.push_back("trunk_" + tj.child);
  return names;
}

}  // namespace walker::sim
