// The claims of each validation tier: what is measured, on which scene, and
// which reference (an id in reference_data/*.toml) it is compared with. A
// claim's measure() builds its scenes in code, runs them and returns the
// expected and measured numbers; comparing them is the runner's job. Claims
// come in groups, one file each (contact_claims.cpp, ...); claims() lists
// every group's claims for a tier.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reference.hpp"

namespace granseg::validation {

enum class Tier { default_tier, paper };

struct Measurement {
  double expected = 0;
  double measured = 0;
  nlohmann::json details = nlohmann::json::object();  // inputs and per-run values
  // Added to the reference's tolerance (never subtracted): the claim's own
  // statistical error, where the reference says a claim must add it (one run
  // of the paper against one of ours). Zero for closed forms. Say why in
  // details["added_tolerance"].
  double added_tolerance = 0;
};

struct Claim {
  std::string id;
  std::string description;
  std::string reference_id;  // entry of the reference file
  std::string figure;        // figure the claim feeds ("restitution"), or empty
  std::function<Measurement(const Reference&)> measure;
};

// Thrown by measure() when the claim has nothing to measure (a result of
// record that is absent, a tool that is not installed): the claim is
// reported not-run, never pass.
struct NotRun : std::runtime_error {
  explicit NotRun(const std::string& why, nlohmann::json what_was_measured = nlohmann::json::object())
      : std::runtime_error(why), details(std::move(what_was_measured)) {}
  nlohmann::json details;  // what was measured on the way (kept for the report's figures)
};

std::vector<Claim> claims(Tier tier);

// The groups claims() gathers, each appending its claims of `tier`.
void add_contact_claims(Tier tier, std::vector<Claim>& out);
void add_compacity_claims(Tier tier, std::vector<Claim>& out);
void add_numerics_claims(Tier tier, std::vector<Claim>& out);
void add_packing_claims(Tier tier, std::vector<Claim>& out);
void add_paper_claims(Tier tier, std::vector<Claim>& out);  // paper_claims.cpp: from results/record

const char* to_string(Tier tier);

}  // namespace granseg::validation
