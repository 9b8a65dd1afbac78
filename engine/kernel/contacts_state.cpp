// Contacts::ListState: the contact lists as a checkpoint saves and a resumed run restores them.
#include "engine/kernel/contacts.h"

#include <algorithm>

#include "engine/common/error.h"

namespace brisance {

template <class State, class Self, class F>
void Contacts::pair_fields(State& s, Self& c, F&& f) {
  f(s.members, c.members_), f(s.ref_x, c.ref_x_), f(s.ref_y, c.ref_y_), f(s.ref_z, c.ref_z_);
  f(s.nbr_offset, c.nbr_offset_), f(s.block_nbr, c.block_nbr_), f(s.bond, c.bond_);
  f(s.bonds_beam_count, c.bonds_beam_count_), f(s.beam_ends_ordered, c.beam_ends_ordered_);
  f(s.rebuilds, c.rebuilds_), f(s.tagged_at_build, c.tagged_at_build_);
}

Contacts::ListState Contacts::list_state() const {
  ListState s;
  pair_fields(s, *this, [](auto& to, const auto& from) { to = from; });
  return s;
}

void Contacts::restore_list_state(ListState s) {
  // A list never built (before the first step) is empty; a built one is a CSR over the
  // members whose blocks hold exactly their members' entries (neighbours() relies on it).
  const std::size_t nm = s.members.size();
  const std::size_t blocks = (nm + kSearchBlock - 1) / kSearchBlock;
  const bool built = s.tagged_at_build != SIZE_MAX;
  bool ok = s.ref_x.size() == nm && s.ref_y.size() == nm && s.ref_z.size() == nm;
  if (ok && built) ok = s.nbr_offset.size() == nm + 1 && s.block_nbr.size() == blocks &&
                        s.bond.size() == s.nbr_offset.back();
  for (std::size_t b = 0; ok && built && b < blocks; ++b) {
    const std::size_t m0 = b * kSearchBlock, m1 = std::min(nm, m0 + kSearchBlock);
    ok = s.nbr_offset[m1] >= s.nbr_offset[m0] &&
         s.block_nbr[b].size() == s.nbr_offset[m1] - s.nbr_offset[m0];
  }
  if (!ok) throw InputError("checkpoint", "the contact lists in the checkpoint are inconsistent");
  pair_fields(s, *this, [](auto& from, auto& to) { to = std::move(from); });
  member_of_.clear();  // made again from the members when needed
}

}  // namespace brisance
