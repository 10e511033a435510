// libFuzzer harness of the trial-row reader (verify::parseRow, one line of trials.jsonl as
// `verify merge` reads it from shard files).  A row's checksum covers its text, so that a
// random input is almost always refused by the checksum alone: the harness signs the input
// (the text up to its last '}', as the runner signs a row) before reading it, so that the
// fuzzer explores the JSON reader behind the checksum.  Any input may be refused with a
// RowError; nothing else may escape and nothing may crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include <walker/verification/suite/trial_row.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace v = walker::verify;
  std::string text(reinterpret_cast<const char*>(data), size);
  for (const bool sign : {false, true}) {
    std::string line = text;
    const std::size_t close = text.rfind('}');
    if (sign && close != std::string::npos) {
      std::string body = text.substr(0, close);
      line = body + ",\"checksum\":\"" + v::checksum(body + "}") + "\"}";
    }
    try {
      v::parseRow(line, "fuzz:1");
    } catch (const v::RowError&) {
    }
  }
  return 0;
}
