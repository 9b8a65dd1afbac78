#pragma once
// Marks particles that may meet other particles once fracture starts: the contact search only
// needs those (DESIGN §3.4).
#include "engine/model/model.h"
#include "engine/scene/domain.h"

namespace brisance {

/// Sets tag::free_surface on particles whose centre lies within one largest diameter of the
/// domain boundary, or that hold fewer than half the mean beam count of the particles deeper
/// inside (loosely held: they can move and must see contacts). Returns how many were tagged.
std::size_t tag_free_surface(Model& model, const Domain& domain, double d_max_m);

}  // namespace brisance
