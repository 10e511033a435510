// libFuzzer harness of the suite loader (verify::parseSuite).  Any input may be refused
// with std::invalid_argument; an accepted suite must be within the job limit, and (when
// small) plan exactly plannedJobCount jobs.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <walker/verification/simulation/run_limits.hpp>
#include <walker/verification/suite/suite.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace v = walker::verify;
  const std::string text(reinterpret_cast<const char*>(data), size);
  v::Suite s;
  try {
    s = v::parseSuite(text, "fuzz");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const double jobs = v::plannedJobCount(s);
  if (!(jobs <= v::limits::kMaxJobs)) std::abort();
  if (jobs <= 2000 && static_cast<double>(v::planJobs(s).size()) != jobs) std::abort();
  return 0;
}
