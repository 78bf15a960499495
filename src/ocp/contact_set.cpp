// See cfmpc/ocp/contact_set.hpp.

#include "cfmpc/ocp/contact_set.hpp"

namespace cfmpc {

ContactSet::ContactSet(int num_links) : slots_(static_cast<size_t>(num_links) + 1), active_links_() {
  active_links_.reserve(static_cast<size_t>(num_links));
  active_.reserve(static_cast<size_t>(num_links));
}

bool ContactSet::set(const SpringContact& contact) {
  if (contact.link < 1 || contact.link > numLinks()) return false;
  slots_[static_cast<size_t>(contact.link)] = contact;
  if (!isActive(contact.link)) {
    auto it = active_links_.begin();
    while (it != active_links_.end() && *it < contact.link) ++it;
    active_links_.insert(it, contact.link);  // within reserved capacity: no allocation
  }
  refresh();
  return true;
}

void ContactSet::clear(int link) {
  for (auto it = active_links_.begin(); it != active_links_.end(); ++it)
    if (*it == link) {
      active_links_.erase(it);
      break;
    }
  refresh();
}

void ContactSet::clear() {
  active_links_.clear();
  active_.clear();
}

bool ContactSet::isActive(int link) const {
  for (int l : active_links_)
    if (l == link) return true;
  return false;
}

void ContactSet::refresh() {
  active_.clear();
  for (int l : active_links_) active_.push_back(slots_[static_cast<size_t>(l)]);
}

}  // namespace cfmpc
