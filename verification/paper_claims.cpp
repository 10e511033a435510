#include <walker/verification/paper_claims.hpp>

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

Claim passive(int eq, Supply closure, Supply literal, bool minus_W_rot) {
  Claim c;
  c.kind = Claim::Kind::passivity;
  c.paper_equation = eq;
  c.closure_supply = closure;
  c.literal_supply = literal;
  c.literal_minus_W_rot = minus_W_rot;
  return c;
}

Claim lyapunov(int eq, bool A_f, bool A_j, bool A_c, bool W_rot, bool U) {
  Claim c;
  c.kind = Claim::Kind::lyapunov;
  c.paper_equation = eq;
  c.A_f = A_f, c.A_j = A_j, c.A_c = A_c, c.W_rot = W_rot, c.U = U;
  return c;
}

// From the paper (docs/theory.md section 4 derives each closure):
//  (2), (12): Theorem 1 and its tracking form: passive, (7) Q̇ <= q̇_fbᵀJ_cᵀf_p = P_c.
//  (8): Theorem 2, (9) V̇ = -q̇ᵀK_D q̇.  (10), (15): (11) V̇ = -q̇ᵀK_D q̇ - a_f - a_j.
//  (22): Theorem 5, (24) Q̇ <= -q̇_fdᵀ[I; J_cᵀ]f_g = P_c - P_rot in the full floating base.
//  (25): (26) Q̇ <= -q̇ᵀJ_cᵀf_g = P_rel - P_rot.
//  (27): Theorem 6, (30) V̇ = -q̇ᵀK_D q̇ - a_c, up to the base-rotation residual P_rot.
//  (36): (37) V̇ = -q̇ᵀK_D q̇ - a_c - a_j - p_s (+ the stiffness modulation's ½κ̇ eᵀK_P,nom e).
const std::array<Row, 10>& table() {
  static const std::array<Row, 10> t = {{
      {LawId::pd, Claim{}},
      {LawId::eq2, passive(7, Supply::W_c, Supply::W_c, false)},
      {LawId::eq8, lyapunov(9, false, false, false, false, false)},
      {LawId::eq10, lyapunov(11, true, true, false, false, false)},
      {LawId::eq12, passive(7, Supply::W_c, Supply::W_c, false)},
      {LawId::eq15, lyapunov(11, true, true, false, false, false)},
      {LawId::eq22, passive(24, Supply::W_c, Supply::W_c, true)},
      {LawId::eq25, passive(26, Supply::W_rel, Supply::W_rel, true)},
      {LawId::eq27, lyapunov(30, false, false, true, true, false)},
      {LawId::eq36, lyapunov(37, false, true, true, true, true)},
  }};
  return t;
}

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
  for (const Row& r : table())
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
