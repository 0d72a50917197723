// The claims of each validation tier: what is measured, on which scene, and
// which reference (reference_data/*.toml) it is compared with. A claim's
// measure() builds its scenes in code, runs them and returns the expected and
// measured numbers; comparing them is the runner's job.
#pragma once

#include <functional>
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
};

struct Claim {
  std::string id;
  std::string description;
  std::string reference_id;  // entry of the reference file
  std::string figure;        // figure the claim feeds ("restitution"), or empty
  std::function<Measurement(const Reference&)> measure;
};

// The reference file each tier reads, relative to the reference folder
// (empty: the tier reads none).
std::string reference_file(Tier tier);

std::vector<Claim> claims(Tier tier);

const char* to_string(Tier tier);

}  // namespace granseg::validation
