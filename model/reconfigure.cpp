#include <walker/model/reconfigure.hpp>

#include <stdexcept>

namespace walker::model {

Reconfiguration parseReconfiguration(const std::string& s) {
  const auto colon = s.find(':'), at = s.find('@');
  Reconfiguration r;
  try {
    if (colon == std::string::npos || at == std::string::npos || at < colon)
      throw std::invalid_argument("shape");
    r.from = s.substr(0, colon);
    r.to = s.substr(colon + 1, at - colon - 1);
    std::string t = s.substr(at + 1);
    if (!t.empty() && t.back() == 's') t.pop_back();
    std::size_t used = 0;
    r.t0 = std::stod(t, &used);
    if (used != t.size() || r.from.empty() || r.to.empty() || !(r.t0 >= 0))
      throw std::invalid_argument("shape");
  } catch (const std::exception&) {
    throw std::invalid_argument("--reconfigure '" + s +
                                "': expected FROM:TO@Ts, e.g. mammal:arachnid@5s");
  }
  return r;
}

void requireSameRobot(const Reconfiguration& r, const Morphology& from, const Morphology& to) {
  if (to.jointNames() != from.jointNames())
    throw std::invalid_argument("--reconfigure: " + r.to + " and " + r.from +
                                " are not the same robot (their joints differ)");
}

}  // namespace walker::model
