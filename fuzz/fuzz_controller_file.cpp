// libFuzzer harness of the controller-file loader (verify::parseControllerFile) for the
// presets' 14 joints.  Any input may be refused with std::invalid_argument; an accepted
// file must give gains and law (36) parameters that control::validate accepts.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <walker/verification/simulation/controller_file.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace w = walker;
  constexpr int kJoints = 14;
  const std::string text(reinterpret_cast<const char*>(data), size);
  w::verify::ControllerFile cf;
  try {
    cf = w::verify::parseControllerFile(text, kJoints, "fuzz");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  w::control::LawParams p;
  p.id = w::control::LawId::pd;
  p.gains = cf.gains;
  p.law36 = cf.law36;
  w::control::validate(p, kJoints);  // throws (and so aborts the fuzzer) if a bad value got through
  return 0;
}
