#include "verification/controller_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "model/json_reader.hpp"

namespace walker::verify {
namespace {

using json::Json;
using json::ObjectReader;

// A gain given as one number for every component, or as an array of `size` numbers.
template <typename Vec>
void readGain(ObjectReader& r, const std::string& key, Vec& out, int size) {
  if (!r.has(key)) return;
  const Json* v = r.get(key, "a number or an array");
  const std::string path = r.path(key);
  if (v->is_number()) {
    out.setConstant(size, v->get<double>());
  } else if (v->is_array() && static_cast<int>(v->size()) == size) {
    out.resize(size);
    for (int i = 0; i < size; ++i) {
      if (!(*v)[i].is_number())
        r.log().report(json::childPath(path, i), json::text((*v)[i]), "a number");
      else
        out[i] = (*v)[i].get<double>();
    }
  } else {
    r.log().report(path, json::text(*v),
                   "a number or an array of " + std::to_string(size) + " numbers");
  }
}

void readOptional(ObjectReader& r, const std::string& key, double& out) {
  if (r.has(key)) r.number(key, out);
}

}  // namespace

ControllerFile parseControllerFile(const std::string& text, int n, const std::string& source) {
  ControllerFile cf;
  cf.gains = control::Gains::defaults(n);
  json::ReadLog log;
  Json j;
  if (auto issue = json::parse(text, j)) log.report(issue->path, issue->value, issue->expected);
  if (log.count() == 0) {
    ObjectReader root(&j, "", log);
    if (root.has("gains")) {
      ObjectReader g = root.object("gains");
      readGain(g, "K_P", cf.gains.K_P, n);
      readGain(g, "K_D", cf.gains.K_D, n);
      readGain(g, "K_j", cf.gains.K_j, n);
      readGain(g, "K_F", cf.gains.K_F, 6);
      readGain(g, "K_c", cf.gains.K_c, 3);
    }
    if (root.has("law36")) {
      ObjectReader l = root.object("law36");
      readOptional(l, "kappa_min", cf.law36.kappa_min);
      readOptional(l, "kappa_rate_max", cf.law36.kappa_rate_max);
      readOptional(l, "kappa_rise_max", cf.law36.kappa_rise_max);
    }
    root.finish();
  }
  json::throwIfIssues(log, source, "controller file");
  return cf;
}

ControllerFile loadControllerFile(const std::string& path, int n) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument("controller file '" + path + "': cannot read it");
  std::stringstream ss;
  ss << f.rdbuf();
  return parseControllerFile(ss.str(), n, path);
}

}  // namespace walker::verify
