// libFuzzer harness of the trial-row reader (report::parseRow, one line of trials.jsonl
// as `verify merge` reads it from shard files).  Any input may be refused with a
// ReportError; nothing else may escape and nothing may crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "verification/report.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace r = walker::report;
  const std::string line(reinterpret_cast<const char*>(data), size);
  try {
    r::parseRow(line, "fuzz:1");
  } catch (const r::ReportError&) {
  }
  return 0;
}
