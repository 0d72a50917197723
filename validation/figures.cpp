#include "figures.hpp"

namespace granseg::validation {

std::vector<Figure> figures(Tier tier) {
  std::vector<Figure> out;
  add_contact_figures(tier, out);
  add_compacity_figures(tier, out);
  add_numerics_figures(tier, out);
  add_paper_figures(tier, out);
  return out;
}

}  // namespace granseg::validation
