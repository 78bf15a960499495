// See cfmpc/ocp/costs/link_set.hpp.

#include "cfmpc/ocp/costs/link_set.hpp"

namespace cfmpc {

LinkSet::LinkSet(const Model& model, const std::vector<int>& links, const std::string& cost_name)
    : member_(static_cast<size_t>(model.nq()) + 1, 0) {
  assign(links, cost_name);
}

void LinkSet::assign(const std::vector<int>& links, const std::string& cost_name) {
  const int n = static_cast<int>(member_.size()) - 1;
  for (int link : links)
    if (link < 1 || link > n)
      detail::throwCostArgument(cost_name, "link " + std::to_string(link) + " in the set of links (γ_set) is not a moving link 1.." +
                                               std::to_string(n));
  for (char& m : member_) m = 0;
  for (int link : links) member_[static_cast<size_t>(link)] = 1;
}

}  // namespace cfmpc
