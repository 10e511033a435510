// JUnit XML of a verification run (`walker verify --junit FILE`), for CI systems that
// show test results: one test case per trial and check, named after the law, the family,
// the trial and the check.  A failed gating check is a <failure> carrying its margin, the
// trial's seed and the ledger term that explains a literal claim's failure; a finding that
// does not gate (a literal claim, GAS) is a passing case with the finding in its output;
// a trial that could not run is an <error>.
#pragma once

#include <string>
#include <vector>

#include <walker/verification/suite/trial_row.hpp>

namespace walker::verify {

std::string junitXml(const std::vector<TrialRow>& rows);

}  // namespace walker::verify
