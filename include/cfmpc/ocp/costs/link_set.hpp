#pragma once
// γ_set of paper eqs. (15)–(16): the links on whose contacts a contact-force cost acts. One flag per
// link, sized at construction, so the set can change between solves without allocating.

#include <string>
#include <vector>

#include "cfmpc/model/model.hpp"
#include "cfmpc/ocp/costs/cost_checks.hpp"

namespace cfmpc {

class LinkSet {
 public:
  // Throws std::invalid_argument naming the cost and the link if a link is outside 1..n.
  LinkSet(const Model& model, const std::vector<int>& links, const std::string& cost_name);

  bool contains(int link) const {
    return link >= 1 && link < static_cast<int>(member_.size()) && member_[static_cast<size_t>(link)] != 0;
  }

  // Replaces the set; on an unknown link it throws and leaves the set unchanged.
  void assign(const std::vector<int>& links, const std::string& cost_name);

 private:
  std::vector<char> member_;  // n + 1, member_[k] for link k (0 = the base, never a member)
};

}  // namespace cfmpc
