// The paper's claims, written here once from the paper (docs/theory.md sections 4-5), for
// the checks to use instead of what each law declares about itself: a checker that
// believed the checked code's own declaration would check nothing.  The `claims` check
// compares every law's declaration (controller/laws.cpp) with this table.
#pragma once

#include <string>
#include <vector>

#include <walker/controller/laws.hpp>

namespace walker::verify {

/// The claim of law `id` as the paper states it, evaluated in the full floating base:
/// storage Q = KE + ½ eᵀK_P e; for passivity the literal supply (7) W_c, (24) W_c - W_rot,
/// (26) W_rel - W_rot; for the Lyapunov laws V non-increasing; and the closure each law's
/// power balance implies (its accounted claim).  pd has none.
const control::Claim& paperClaim(control::LawId id);

/// The fields in which `declared` differs from the paper's claim of `id`, as
/// "field: declared X, paper Y" lines (empty when they agree).
std::vector<std::string> claimDifferences(control::LawId id, const control::Claim& declared);

}  // namespace walker::verify
