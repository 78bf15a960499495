#pragma once
// The contacts the OCP predicts with: one slot per link (1..n), each empty or holding a spring
// contact. Sized at construction; changing which links are in contact allocates nothing. All nodes
// of a horizon share one set, since a contact felt now is kept over the whole horizon (paper §V).

#include <vector>

#include "cfmpc/ocp/spring_contact.hpp"
#include "cfmpc/span.hpp"

namespace cfmpc {

class ContactSet {
 public:
  explicit ContactSet(int num_links);

  int numLinks() const { return static_cast<int>(slots_.size()) - 1; }
  int size() const { return static_cast<int>(active_links_.size()); }

  // Places a contact on its link, replacing any there. Returns false (and changes nothing) if the
  // link is outside 1..n.
  bool set(const SpringContact& contact);
  void clear(int link);
  void clear();
  bool isActive(int link) const;
  const SpringContact& onLink(int link) const { return slots_[static_cast<size_t>(link)]; }

  // The active contacts, ordered by link.
  Span<SpringContact> active() const { return Span<SpringContact>(active_.data(), active_.size()); }

 private:
  void refresh();
  std::vector<SpringContact> slots_;   // n+1, slot k for link k
  std::vector<int> active_links_;      // ≤ n, sorted
  std::vector<SpringContact> active_;  // ≤ n, copies of the active slots, contiguous for Span
};

}  // namespace cfmpc
