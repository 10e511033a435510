// A suite's jobs (suite.hpp): the trials' seeds, the count of planned jobs, and the jobs
// themselves, in their one order.
#include <walker/verification/suite/suite.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <walker/controller/law_table.hpp>
#include <walker/verification/suite/stability_study.hpp>

namespace walker::verify {

std::uint64_t trialSeed(std::uint64_t master, std::uint64_t k) {
  // The (k+1)-th output of SplitMix64(master), without generating the first k.
  SplitMix64 g(master + k * 0x9E3779B97F4A7C15ull);
  return g.next();
}

std::uint64_t streamSeed(std::uint64_t master, const std::string& key) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64
  for (unsigned char c : key) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  SplitMix64 g(master ^ h);
  return g.next();
}

double plannedJobCount(const Suite& s) {
  double per_config = 0;  // laws x trials of the families that run them
  for (const control::LawId law : s.laws)
    for (const Family& f : s.families)
      if (f.laws.empty() || std::find(f.laws.begin(), f.laws.end(), law) != f.laws.end())
        per_config += f.trials;
  const Convergence& c = s.convergence;
  double experiments = 0;
  for (const Experiment& e : s.experiments) experiments += 1.0 * e.laws.size() * e.trials;
  for (const StabilityMap& m : s.maps) experiments += 1.0 * m.kp_n * m.kd_n;
  experiments += static_cast<double>(s.falsify.size());
  return (1.0 + s.sweep.size()) * per_config +
         1.0 * c.laws.size() * (c.eps.size() + c.rates.size()) * c.trials + experiments;
}

std::vector<Job> planJobs(const Suite& suite) {
  std::vector<Job> jobs;
  auto add = [&](Study study, control::LawId law, const RunConfig& cfg,
                 const std::string& family, int k, int experiment = -1) {
    Job j;
    j.index = static_cast<int>(jobs.size());
    j.study = study;
    j.experiment = experiment;
    j.law = law;
    j.config = cfg;
    j.family = family;
    j.trial = k;
    const std::string stream =
        experiment >= 0 ? toString(study) + ("/" + suite.experiments[experiment].name + "/" + family)
                        : toString(study) + ("/" + family);
    j.seed = trialSeed(streamSeed(suite.master_seed, stream), static_cast<std::uint64_t>(k));
    jobs.push_back(j);
  };
  std::vector<RunConfig> configs = {suite.run};
  configs.insert(configs.end(), suite.sweep.begin(), suite.sweep.end());
  for (const RunConfig& cfg : configs)
    for (control::LawId law : suite.laws)
      for (const Family& f : suite.families) {
        if (!f.laws.empty() && std::find(f.laws.begin(), f.laws.end(), law) == f.laws.end())
          continue;
        RunConfig fc = cfg;
        if (f.duration > 0) fc.spec.duration = f.duration;
        for (int k = 0; k < f.trials; ++k) add(Study::main, law, fc, f.name, k);
      }
  const Convergence& c = suite.convergence;
  for (control::LawId law : c.laws) {
    for (double eps : c.eps)
      for (int k = 0; k < c.trials; ++k) {
        RunConfig cfg = suite.run;
        cfg.spec.duration = c.duration;
        cfg.spec.mode = host::Mode::continuous;
        cfg.spec.pss = control::PssForm::regularized;
        cfg.spec.eps = eps;
        cfg.spec.integrator = c.eps_integrator;
        cfg.spec.accuracy = c.eps_accuracy;
        add(Study::eps, law, cfg, "stance", k);
      }
    for (double rate : c.rates)
      for (int k = 0; k < c.trials; ++k) {
        RunConfig cfg = suite.run;
        cfg.spec.duration = c.duration;
        cfg.spec.mode = host::Mode::sampled;
        cfg.spec.rate_hz = rate;
        cfg.spec.pss = c.rate_pss;
        cfg.spec.integrator = c.rate_integrator;
        cfg.spec.accuracy = c.rate_accuracy;
        add(Study::rate, law, cfg, "stance", k);
      }
  }
  for (std::size_t e = 0; e < suite.experiments.size(); ++e) {
    const Experiment& x = suite.experiments[e];
    for (control::LawId law : x.laws)
      for (int k = 0; k < x.trials; ++k)
        add(Study::experiment, law, x.run, x.family, k, static_cast<int>(e));
  }
  for (const StabilityMap& m : suite.maps) {
    const std::vector<double> kp = logSpaced(m.kp_lo, m.kp_hi, m.kp_n),
                              kd = logSpaced(m.kd_lo, m.kd_hi, m.kd_n);
    int k = 0;
    for (double p : kp)
      for (double d : kd) {
        RunConfig cfg = suite.run;
        cfg.kp = p;
        cfg.kd = d;
        add(Study::map, m.law, cfg, "map", k++);
      }
  }
  for (std::size_t k = 0; k < suite.falsify.size(); ++k) {
    const FalsifySearch& f = suite.falsify[k];
    RunConfig cfg = suite.run;
    for (const Experiment& x : suite.experiments)
      if (x.name == f.experiment) cfg = x.run;
    for (const Family& fam : suite.families)
      if (fam.name == f.family && fam.duration > 0 && f.experiment.empty())
        cfg.spec.duration = fam.duration;
    add(Study::falsify, f.law, cfg, f.family, static_cast<int>(k));
    jobs.back().falsify = static_cast<int>(k);
  }
  return jobs;
}

}  // namespace walker::verify
