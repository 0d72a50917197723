// Runs the claims of a tier: measures each, compares it with its reference's
// tolerance, and times it. Writes nothing; the report writer does.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "claims.hpp"
#include "reference.hpp"

namespace granseg::validation {

enum class Status { pass, fail, not_run };

struct ClaimResult {
  std::string id, description, figure;
  const Reference* reference = nullptr;
  double expected = 0, measured = 0;
  double deviation = 0;          // measured - expected
  double allowed_deviation = 0;  // the tolerance, in the quantity's unit (the reference's plus added_tolerance)
  double added_tolerance = 0;    // the claim's own statistical error (Measurement::added_tolerance)
  Status status = Status::not_run;
  std::string note;              // why a claim failed without a comparison, or was not run
  double run_seconds = 0;
  nlohmann::json details;
};

struct TierResult {
  Tier tier = Tier::default_tier;
  std::string reference_path;  // the reference folder
  std::vector<ClaimResult> claims;
  double run_seconds = 0;
  int count(Status s) const;
};

// Measures every claim in order; on_result is called after each.
TierResult run_claims(Tier tier, const std::vector<Claim>& claims, const ReferenceSet& refs,
                      const std::string& reference_path, const std::function<void(const ClaimResult&)>& on_result);

const char* to_string(Status s);

}  // namespace granseg::validation
