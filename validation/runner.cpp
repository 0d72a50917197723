#include "runner.hpp"

#include <chrono>
#include <cmath>
#include <exception>

namespace granseg::validation {

int TierResult::count(Status s) const {
  int n = 0;
  for (const auto& c : claims) n += c.status == s;
  return n;
}

TierResult run_claims(Tier tier, const std::vector<Claim>& claims, const ReferenceSet& refs,
                      const std::string& reference_path, const std::function<void(const ClaimResult&)>& on_result) {
  using clock = std::chrono::steady_clock;
  TierResult out;
  out.tier = tier;
  out.reference_path = reference_path;
  const auto tier_start = clock::now();
  for (const Claim& claim : claims) {
    ClaimResult r;
    r.id = claim.id;
    r.description = claim.description;
    r.figure = claim.figure;
    r.reference = &require(refs, claim.reference_id, reference_path);
    const auto start = clock::now();
    try {
      Measurement m = claim.measure(*r.reference);
      r.expected = m.expected;
      r.measured = m.measured;
      r.details = std::move(m.details);
      r.deviation = m.measured - m.expected;
      r.added_tolerance = std::isfinite(m.added_tolerance) && m.added_tolerance > 0 ? m.added_tolerance : 0.0;
      r.allowed_deviation = r.reference->allowed_deviation(m.expected) + r.added_tolerance;
      // A NaN measurement fails: the comparison is written so that it cannot pass.
      r.status = std::abs(r.deviation) <= r.allowed_deviation ? Status::pass : Status::fail;
    } catch (const NotRun& e) {
      r.status = Status::not_run;
      r.note = e.what();
      r.details = e.details;
      r.measured = r.deviation = std::nan("");
      if (r.reference->value) r.expected = *r.reference->value;  // a stated value: what it would have been compared with
    } catch (const std::exception& e) {
      r.status = Status::fail;
      r.note = e.what();
      r.measured = r.deviation = std::nan("");
    }
    r.run_seconds = std::chrono::duration<double>(clock::now() - start).count();
    if (on_result) on_result(r);
    out.claims.push_back(std::move(r));
  }
  out.run_seconds = std::chrono::duration<double>(clock::now() - tier_start).count();
  return out;
}

const char* to_string(Status s) {
  switch (s) {
    case Status::pass: return "pass";
    case Status::fail: return "fail";
    case Status::not_run: return "not-run";
  }
  return "?";
}

}  // namespace granseg::validation
