#include <walker/verification/oracle/paper_claims.hpp>

#include <array>
#include <stdexcept>

namespace walker::verify {

using control::Claim;
using control::LawId;
using control::Supply;

namespace {

struct Row {
  LawId id;
  Claim claim;
};

// The terms a claim's closure counts, by name (C++17 has no designated initializers).
struct Terms {
  bool A_f = false, A_j = false, A_c = false, W_rot = false, U = false;
};
constexpr Terms kNoTerms{};

constexpr Claim passive(int eq, Supply supply, bool literal_minus_W_rot) {
  Claim c;
  c.kind = Claim::Kind::passivity;
  c.paper_equation = eq;
  c.closure_supply = supply;
  c.literal_supply = supply;  // the paper's supply is the closure's, for every passive law
  c.literal_minus_W_rot = literal_minus_W_rot;
  return c;
}

constexpr Claim lyapunov(int eq, Terms t) {
  Claim c;
  c.kind = Claim::Kind::lyapunov;
  c.paper_equation = eq;
  c.A_f = t.A_f, c.A_j = t.A_j, c.A_c = t.A_c, c.W_rot = t.W_rot, c.U = t.U;
  return c;
}

constexpr Terms withAfAj() {
  Terms t;
  t.A_f = t.A_j = true;
  return t;
}
constexpr Terms withAcWrot() {
  Terms t;
  t.A_c = t.W_rot = true;
  return t;
}
constexpr Terms withAjAcWrotU() {
  Terms t;
  t.A_j = t.A_c = t.W_rot = t.U = true;
  return t;
}
// (24), (26) are evaluated in the full floating base: their literal supply less W_rot.
constexpr bool kMinusWrot = true, kNoWrot = false;

// From the paper (docs/theory.md section 4 derives each closure).  Deliberately a second
// writing of what each law's file declares (controller/laws/): the `claims` check compares
// the two, and a checker that read the law's own declaration would check nothing.
//  (2), (12): Theorem 1 and its tracking form: passive, (7) Q̇ <= q̇_fbᵀJ_cᵀf_p = P_c.
//  (8): Theorem 2, (9) V̇ = -q̇ᵀK_D q̇.  (10), (15): (11) V̇ = -q̇ᵀK_D q̇ - a_f - a_j.
//  (22): Theorem 5, (24) Q̇ <= -q̇_fdᵀ[I; J_cᵀ]f_g = P_c - P_rot in the full floating base.
//  (25): (26) Q̇ <= -q̇ᵀJ_cᵀf_g = P_rel - P_rot.
//  (27): Theorem 6, (30) V̇ = -q̇ᵀK_D q̇ - a_c, up to the base-rotation residual P_rot.
//  (36): (37) V̇ = -q̇ᵀK_D q̇ - a_c - a_j - p_s (+ the stiffness modulation's ½κ̇ eᵀK_P,nom e).
constexpr std::array<Row, 10> kTable = {{
    {LawId::pd, Claim{}},
    {LawId::eq2, passive(7, Supply::W_c, kNoWrot)},
    {LawId::eq8, lyapunov(9, kNoTerms)},
    {LawId::eq10, lyapunov(11, withAfAj())},
    {LawId::eq12, passive(7, Supply::W_c, kNoWrot)},
    {LawId::eq15, lyapunov(11, withAfAj())},
    {LawId::eq22, passive(24, Supply::W_c, kMinusWrot)},
    {LawId::eq25, passive(26, Supply::W_rel, kMinusWrot)},
    {LawId::eq27, lyapunov(30, withAcWrot())},
    {LawId::eq36, lyapunov(37, withAjAcWrotU())},
}};
// Every law of the paper in the law list (controller/laws/list.hpp) has its row here: a law
// of the paper added to the list needs the paper's claim written here too, independently.
constexpr bool hasRow(LawId id) {
  for (const Row& r : kTable)
    if (r.id == id) return true;
  return false;
}
constexpr bool coversThePaper() {
#define WALKER_LAW(name, equation) \
  if ((equation) != 0 && !hasRow(LawId::name)) return false;
#include <walker/controller/laws/list.hpp>
#undef WALKER_LAW
  return hasRow(LawId::pd);
}
static_assert(coversThePaper(), "a law of the paper in laws/list.hpp without its claim here");

const char* kindName(Claim::Kind k) {
  switch (k) {
    case Claim::Kind::none: return "none";
    case Claim::Kind::passivity: return "passivity";
    case Claim::Kind::lyapunov: return "lyapunov";
  }
  return "?";
}

}  // namespace

const Claim& paperClaim(LawId id) {
  for (const Row& r : kTable)
    if (r.id == id) return r.claim;
  throw std::invalid_argument(std::string("paperClaim: no paper claim for law ") +
                              control::toString(id));
}

std::vector<std::string> claimDifferences(LawId id, const Claim& d) {
  const Claim& p = paperClaim(id);
  std::vector<std::string> out;
  auto cmp = [&out](const char* field, const std::string& declared, const std::string& paper) {
    if (declared != paper)
      out.push_back(std::string(field) + ": declared " + declared + ", paper " + paper);
  };
  auto b = [](bool x) { return std::string(x ? "true" : "false"); };
  cmp("kind", kindName(d.kind), kindName(p.kind));
  cmp("paper_equation", std::to_string(d.paper_equation), std::to_string(p.paper_equation));
  cmp("closure_supply", control::toString(d.closure_supply), control::toString(p.closure_supply));
  cmp("literal_supply", control::toString(d.literal_supply), control::toString(p.literal_supply));
  cmp("literal_minus_W_rot", b(d.literal_minus_W_rot), b(p.literal_minus_W_rot));
  cmp("A_f", b(d.A_f), b(p.A_f));
  cmp("A_j", b(d.A_j), b(p.A_j));
  cmp("A_c", b(d.A_c), b(p.A_c));
  cmp("W_rot", b(d.W_rot), b(p.W_rot));
  cmp("U", b(d.U), b(p.U));
  return out;
}

}  // namespace walker::verify
