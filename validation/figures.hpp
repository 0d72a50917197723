// The report's figures. Each is a table built from the tier's claim results
// (written as NAME.csv) and a gnuplot template under report/ that draws it as
// NAME.png and NAME.svg. A claim group adds its figures beside its claims.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "io/results_files.hpp"
#include "runner.hpp"

namespace granseg::validation {

struct Figure {
  std::string name;           // file stem in the results folder
  std::string template_file;  // gnuplot template, relative to report/
  std::string title;          // heading and alt text
  std::string caption;
  std::function<Table(const TierResult&)> data;  // no rows: not drawn, and said so
  // Optional: what the figure's data show, as Markdown (a table, a
  // recommendation), written below the figure; empty: nothing.
  std::function<std::string(const TierResult&)> findings = {};
};

std::vector<Figure> figures(Tier tier);

// The groups figures() gathers (one per claim file).
void add_contact_figures(Tier tier, std::vector<Figure>& out);
void add_compacity_figures(Tier tier, std::vector<Figure>& out);
void add_numerics_figures(Tier tier, std::vector<Figure>& out);
void add_paper_figures(Tier tier, std::vector<Figure>& out);

}  // namespace granseg::validation
