#include <walker/controller/law_table.hpp>

#include <array>
#include <type_traits>
#include <cctype>
#include <deque>
#include <mutex>
#include <shared_mutex>
#include <stdexcept>

#include <walker/controller/laws/law_file.hpp>

namespace walker::control {

// Each built-in law's file defines its row (WALKER_DEFINE_LAW); naming them here, from the
// list, is what links every file into a program, from the static library too.
namespace laws {
#define WALKER_LAW(name, equation) const LawDefinition& lawDefinition_##name();
#include <walker/controller/laws/list.hpp>
#undef WALKER_LAW
}  // namespace laws

namespace {

// The list and the enum agree: ids 0, 1, ... in the list's order, pd first, names unique.
constexpr int kListIndex[] = {
#define WALKER_LAW(name, equation) static_cast<int>(LawId::name),
#include <walker/controller/laws/list.hpp>
#undef WALKER_LAW
};
constexpr const char* kListNames[] = {
#define WALKER_LAW(name, equation) #name,
#include <walker/controller/laws/list.hpp>
#undef WALKER_LAW
};
static_assert(std::extent_v<decltype(kListIndex)> == kBuiltinLawCount);
static_assert(kPaperLawCount + 1 == kBuiltinLawCount, "one built-in law is not the paper's: pd");
static_assert(static_cast<int>(LawId::pd) == 0 && listedEquation("pd") == 0,
              "pd comes first and is not a law of the paper");
constexpr bool listIsWellFormed() {
  for (std::size_t i = 0; i < kBuiltinLawCount; ++i) {
    if (kListIndex[i] != static_cast<int>(i)) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (detail::sameText(kListNames[i], kListNames[j])) return false;
  }
  return true;
}
static_assert(listIsWellFormed(), "laws/list.hpp: ids out of order or a name twice");

// Registered ids start here, well past the built-in ones.
constexpr int kFirstRegistered = 1000;

struct Registry {
  std::shared_mutex mutex;
  std::deque<LawEntry> entries;  // a deque: entries never move, so references stay valid
};

Registry& registry() {
  static Registry r;
  return r;
}

[[noreturn]] void refuse(const std::string& name, const std::string& what) {
  throw std::invalid_argument("registerLaw '" + name + "': " + what);
}

/// A row's outputs (registerLaw(definition)'s contract, law_table.hpp), in the order the
/// row lists them; refuses, naming the output, what would make a bad CSV column.
std::vector<LawOutput> checkedOutputs(const std::string& name, const LawDefinition& d) {
  if (d.output_count < 0 || d.output_count > kMaxLawOutputs)
    refuse(name, "output_count = " + std::to_string(d.output_count) + ": expected 0.." +
                     std::to_string(kMaxLawOutputs));
  std::vector<LawOutput> out;
  for (int i = 0; i < d.output_count; ++i) {
    const LawOutput& o = d.outputs[i];
    const std::string field = "outputs[" + std::to_string(i) + "]";
    const std::string oname = o.name ? o.name : "";
    if (!isSafeName(oname))
      refuse(name, field + ".name '" + oname + "': expected a safe name: " + kSafeNameRule);
    for (const LawOutput& before : out)
      if (oname == before.name) refuse(name, field + ".name '" + oname + "': another output's name");
    if (!o.unit || !*o.unit) refuse(name, field + " '" + oname + "': the unit is empty");
    if (!o.meaning || !*o.meaning) refuse(name, field + " '" + oname + "': the meaning is empty");
    if (!o.value) refuse(name, field + " '" + oname + "': the value function is null");
    out.push_back(o);
  }
  return out;
}

/// The entry of a law file's row (the built-in laws' and registerLaw(definition)'s alike).
void fill(LawEntry& e, const LawDefinition& d) {
  e.name = d.name;
  e.info = d.info;
  e.state = d.state;
  e.help = d.help ? d.help : "";
  e.outputs = checkedOutputs(e.name, d);
  if (d.reference) e.reference = d.reference;
}

const std::array<LawEntry, kBuiltinLawCount>& builtinEntries() {
  static const std::array<LawEntry, kBuiltinLawCount> table = [] {
    const std::array<const LawDefinition*, kBuiltinLawCount> rows = {{
#define WALKER_LAW(name, equation) &laws::lawDefinition_##name(),
#include <walker/controller/laws/list.hpp>
#undef WALKER_LAW
    }};
    std::array<LawEntry, kBuiltinLawCount> t;
    for (std::size_t i = 0; i < kBuiltinLawCount; ++i) {
      fill(t[i], *rows[i]);
      t[i].info.id = allLaws()[i];
      t[i].function = rows[i]->evaluate;
      t[i].evaluate = [](const LawParams& p, const Measurement& m, const LawState& s,
                         Evaluation& out) { evaluate(p, m, s, out); };
      t[i].builtin = true;
    }
    return t;
  }();
  return table;
}

/// Sized for n joints, every field zero and κ = 1 (no allocation once sized).
void prepare(int n, Evaluation& out) {
  if (out.e.size() != n || out.tau.size() != n || out.tau_rest.size() != n ||
      out.tau_pss.size() != n || out.v.size() != n)
    out = Evaluation(n);
  for (Eigen::VectorXd* v : {&out.e, &out.tau, &out.tau_rest, &out.tau_pss, &out.v}) v->setZero();
  out.sigma = out.sigma_applied = out.pss_power = 0;
  out.pss_active = false;
  out.a_f = out.a_j = out.a_c = 0;
  out.f_v = out.p_s = 0;
  out.kappa = 1;
  out.kappa_dot = out.U_rate = 0;
  out.spring_energy = out.D_rate = 0;
}

}  // namespace

bool isBuiltinLaw(LawId id) {
  return static_cast<int>(id) >= 0 && static_cast<int>(id) < static_cast<int>(kBuiltinLawCount);
}

const LawEntry* findLawEntry(LawId id) {
  if (isBuiltinLaw(id)) return &builtinEntries()[static_cast<std::size_t>(id)];
  const int k = static_cast<int>(id) - kFirstRegistered;
  Registry& r = registry();
  std::shared_lock<std::shared_mutex> lock(r.mutex);
  if (k < 0 || k >= static_cast<int>(r.entries.size())) return nullptr;
  return &r.entries[static_cast<std::size_t>(k)];
}

const LawEntry& lawEntry(LawId id) {
  if (const LawEntry* e = findLawEntry(id)) return *e;
  throw std::invalid_argument("unknown law id " + std::to_string(static_cast<int>(id)) +
                              ": neither built in nor registered");
}

std::vector<LawId> registeredLaws() {
  Registry& r = registry();
  std::shared_lock<std::shared_mutex> lock(r.mutex);
  std::vector<LawId> ids;
  for (const LawEntry& e : r.entries) ids.push_back(e.info.id);
  return ids;
}

std::vector<LawId> lawIds() {
  std::vector<LawId> ids(allLaws().begin(), allLaws().end());
  for (LawId id : registeredLaws()) ids.push_back(id);
  return ids;
}

std::vector<std::string> lawNames() {
  std::vector<std::string> names;
  for (const LawEntry& e : builtinEntries()) names.push_back(e.name);
  Registry& r = registry();
  std::shared_lock<std::shared_mutex> lock(r.mutex);
  for (const LawEntry& e : r.entries) names.push_back(e.name);
  return names;
}

LawId registerLaw(const std::string& name, const LawInfo& info, EvaluateFunction evaluate,
                  ReferenceFunction reference, std::string origin) {
  if (!isSafeName(name))
    refuse(name, std::string("expected a safe name: ") + kSafeNameRule);
  if (!evaluate) refuse(name, "the evaluate function is empty");
  if (info.model_free && (info.inputs.G || info.inputs.h))
    refuse(name, std::string("info.model_free is true but info.inputs reads ") +
                     (info.inputs.G ? "G" : "h") +
                     ": a model-free law reads no model quantity but the total mass");
  if (info.equation != 0)
    refuse(name, "info.equation = " + std::to_string(info.equation) +
                     ": a registered law is not one of the paper's (expected 0)");
  if (info.claim.paper_equation != 0)
    refuse(name, "info.claim.paper_equation = " + std::to_string(info.claim.paper_equation) +
                     ": a registered law's claim is its own, not the paper's (expected 0)");
  if (info.claim.kind != Claim::Kind::passivity &&
      (info.claim.literal_supply != Supply::none || info.claim.literal_minus_W_rot))
    refuse(name, "info.claim.literal_supply / literal_minus_W_rot: only a passivity claim "
                 "has a literal supply");

  Registry& r = registry();
  std::unique_lock<std::shared_mutex> lock(r.mutex);
  for (const LawEntry& b : builtinEntries())
    if (name == b.name) refuse(name, "the name of a built-in law");
  for (const LawEntry& e : r.entries)
    if (e.name == name) refuse(name, "a law of that name is already registered");
  const LawId id = static_cast<LawId>(kFirstRegistered + static_cast<int>(r.entries.size()));
  r.entries.emplace_back();
  LawEntry& e = r.entries.back();  // in place: the text below points into it
  e.name = name;
  e.info = info;
  e.info.id = id;
  auto own = [](std::string& store, const char*& text) {
    store = text ? text : "";
    text = store.c_str();
  };
  own(e.kind, e.info.kind);
  own(e.sigma, e.info.sigma);
  own(e.terms, e.info.terms);
  own(e.storage, e.info.claim.storage);
  own(e.literal, e.info.claim.literal);
  own(e.accounted, e.info.claim.accounted);
  e.evaluate = [f = std::move(evaluate), name](const LawParams& p, const Measurement& m,
                                               const LawState& s, Evaluation& out) {
    const int n = m.jointCount();
    prepare(n, out);
    f(p, m, s, out);
    for (const Eigen::VectorXd* v : {&out.e, &out.tau, &out.tau_rest, &out.tau_pss, &out.v})
      if (v->size() != n)
        throw std::logic_error("law " + name + " resized its Evaluation: a vector of size " +
                               std::to_string(v->size()) + " for " + std::to_string(n) +
                               " joints");
  };
  e.reference = std::move(reference);
  e.builtin = false;
  e.origin = origin.empty() ? "registered by the program" : std::move(origin);
  return id;
}

LawId registerLaw(const LawDefinition& d, std::string origin) {
  const std::string name = d.name ? d.name : "";
  if (!d.evaluate) refuse(name, "the evaluate function is empty");
  std::vector<LawOutput> outputs = checkedOutputs(name, d);
  ReferenceFunction reference;
  if (d.reference) reference = d.reference;
  const LawId id = registerLaw(name, d.info, d.evaluate, std::move(reference), std::move(origin));
  Registry& r = registry();
  std::unique_lock<std::shared_mutex> lock(r.mutex);
  LawEntry& e = r.entries[static_cast<std::size_t>(static_cast<int>(id) - kFirstRegistered)];
  e.state = d.state;
  e.help = d.help ? d.help : "";
  e.outputs = std::move(outputs);
  return id;
}

}  // namespace walker::control
