// Tests of verification/oracle/paper_claims.hpp through its public API only (paperClaim,
// claimDifferences): identities that hold whatever the table's contents, the relations
// between the laws that the paper states (a tracking form claims what its regulation law
// claims; only the floating-base laws carry the base-rotation residual), and the
// comparison finding each field that differs, alone, with both values.  The table's
// numbers themselves are not restated here (controller/laws.cpp declares them, the
// `claims` check compares the two).
#include <boost/test/unit_test.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include <walker/controller/laws.hpp>
#include <walker/verification/oracle/paper_claims.hpp>

using namespace walker;
using control::Claim;
using control::LawId;
using control::Supply;

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + "\n";
  return s;
}

bool sameClaim(LawId id, const Claim& c) { return verify::claimDifferences(id, c).empty(); }

}  // namespace

// Every built-in law has a paper claim, agrees with itself, and (as built) the law's own
// declaration agrees with it: the `claims` check passes on the laws as they are.
BOOST_AUTO_TEST_CASE(every_law_agrees_with_its_own_claim_and_its_declaration) {
  for (LawId id : control::allLaws()) {
    BOOST_TEST_CONTEXT(control::toString(id)) {
      const Claim& p = verify::paperClaim(id);
      BOOST_TEST(joined(verify::claimDifferences(id, p)) == "");
      BOOST_TEST(joined(verify::claimDifferences(id, control::lawInfo(id).claim)) == "");
      // The same record every time: the table is built once.
      BOOST_TEST(&verify::paperClaim(id) == &p);
    }
  }
}

// The shape of a claim follows its kind: pd claims nothing; a passivity claim is supplied
// by a work integral and its closure by the same one, and adds no injected rate; a
// Lyapunov claim (V non-increasing) has no supply and no literal W_rot subtraction.
BOOST_AUTO_TEST_CASE(each_claim_has_the_shape_of_its_kind) {
  BOOST_TEST((verify::paperClaim(LawId::pd).kind == Claim::Kind::none));
  for (LawId id : control::paperLaws()) {
    BOOST_TEST_CONTEXT(control::toString(id)) {
      const Claim& c = verify::paperClaim(id);
      BOOST_TEST((c.kind != Claim::Kind::none));
      BOOST_TEST(c.paper_equation > 0);
      if (c.kind == Claim::Kind::passivity) {
        BOOST_TEST((c.literal_supply != Supply::none));
        BOOST_TEST((c.closure_supply == c.literal_supply));
        BOOST_TEST(!(c.A_f || c.A_j || c.A_c || c.W_rot || c.U));
      } else {
        BOOST_TEST((c.literal_supply == Supply::none));
        BOOST_TEST((c.closure_supply == Supply::none));
        BOOST_TEST(!c.literal_minus_W_rot);
      }
    }
  }
}

// Relations the paper states between laws: (12) is (2) in tracking form and (15) is (10)
// in tracking form, with the same claims; the base-rotation residual W_rot enters the
// claim (literally or in the balance) exactly for the laws that do not model the base
// (lawInfo's model_free: (22), (25), (27), (36)); only (36), whose stiffness varies, has U.
BOOST_AUTO_TEST_CASE(related_laws_claim_related_things) {
  BOOST_TEST(sameClaim(LawId::eq12, verify::paperClaim(LawId::eq2)),
             joined(verify::claimDifferences(LawId::eq12, verify::paperClaim(LawId::eq2))));
  BOOST_TEST(sameClaim(LawId::eq15, verify::paperClaim(LawId::eq10)),
             joined(verify::claimDifferences(LawId::eq15, verify::paperClaim(LawId::eq10))));
  BOOST_TEST(!sameClaim(LawId::eq8, verify::paperClaim(LawId::eq10)));  // (10) adds A_f, A_j
  for (LawId id : control::paperLaws()) {
    const Claim& c = verify::paperClaim(id);
    BOOST_TEST((c.literal_minus_W_rot || c.W_rot) == control::lawInfo(id).model_free,
               control::toString(id));
    BOOST_TEST(c.U == (id == LawId::eq36), control::toString(id));
  }
}

// A declaration that differs in one field is reported in that field alone, with the
// declared and the paper's value; two fields, two lines in field order.
BOOST_AUTO_TEST_CASE(each_differing_field_is_named_alone_with_both_values) {
  const LawId id = LawId::eq36;  // a Lyapunov claim with A_j, A_c, W_rot and U set
  const Claim& p = verify::paperClaim(id);
  const auto flag = [](bool b) { return std::string(b ? "true" : "false"); };
  struct Case {
    const char* field;
    void (*change)(Claim&);
    std::string declared, paper;
  };
  const Case cases[] = {
      {"kind", [](Claim& c) { c.kind = Claim::Kind::passivity; }, "passivity", "lyapunov"},
      {"paper_equation", [](Claim& c) { c.paper_equation += 1; },
       std::to_string(p.paper_equation + 1), std::to_string(p.paper_equation)},
      {"closure_supply", [](Claim& c) { c.closure_supply = Supply::W_rel; }, "W_rel",
       control::toString(p.closure_supply)},
      {"literal_supply", [](Claim& c) { c.literal_supply = Supply::W_c; }, "W_c",
       control::toString(p.literal_supply)},
      {"literal_minus_W_rot", [](Claim& c) { c.literal_minus_W_rot = !c.literal_minus_W_rot; },
       flag(!p.literal_minus_W_rot), flag(p.literal_minus_W_rot)},
      {"A_f", [](Claim& c) { c.A_f = !c.A_f; }, flag(!p.A_f), flag(p.A_f)},
      {"A_j", [](Claim& c) { c.A_j = !c.A_j; }, flag(!p.A_j), flag(p.A_j)},
      {"A_c", [](Claim& c) { c.A_c = !c.A_c; }, flag(!p.A_c), flag(p.A_c)},
      {"W_rot", [](Claim& c) { c.W_rot = !c.W_rot; }, flag(!p.W_rot), flag(p.W_rot)},
      {"U", [](Claim& c) { c.U = !c.U; }, flag(!p.U), flag(p.U)},
  };
  for (const Case& k : cases) {
    Claim declared = p;
    k.change(declared);
    const std::vector<std::string> d = verify::claimDifferences(id, declared);
    BOOST_TEST(joined(d) == std::string(k.field) + ": declared " + k.declared + ", paper " + k.paper + "\n");
  }
  Claim two = p;
  two.A_f = !two.A_f;
  two.paper_equation = 0;
  const std::vector<std::string> d = verify::claimDifferences(id, two);
  BOOST_TEST_REQUIRE(d.size() == 2u, joined(d));
  BOOST_TEST(d[0].rfind("paper_equation: ", 0) == 0, d[0]);
  BOOST_TEST(d[1].rfind("A_f: ", 0) == 0, d[1]);
  // The texts (storage, literal, accounted) are descriptions, not part of the claim compared.
  Claim worded = p;
  worded.literal = "something else";
  BOOST_TEST(sameClaim(id, worded));
}

// A law the paper does not have (a registered law's id, or any other) has no paper claim:
// std::invalid_argument naming it.
BOOST_AUTO_TEST_CASE(a_law_outside_the_paper_has_no_claim) {
  const LawId other = static_cast<LawId>(static_cast<int>(LawId::eq36) + 100);
  try {
    verify::paperClaim(other);
    BOOST_FAIL("paperClaim answered for a law outside the paper");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).rfind("paperClaim: no paper claim for law ", 0) == 0, e.what());
  }
  BOOST_CHECK_THROW(verify::claimDifferences(other, Claim{}), std::invalid_argument);
}
