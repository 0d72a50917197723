#include "claims.hpp"

namespace granseg::validation {

std::vector<Claim> claims(Tier tier) {
  std::vector<Claim> out;
  add_contact_claims(tier, out);
  add_compacity_claims(tier, out);
  add_numerics_claims(tier, out);
  add_packing_claims(tier, out);
  add_paper_claims(tier, out);
  return out;
}

const char* to_string(Tier tier) { return tier == Tier::default_tier ? "default" : "paper"; }

}  // namespace granseg::validation
