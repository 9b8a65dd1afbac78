#include "engine/kernel/load.h"

#include "engine/common/error.h"

namespace brisance {

void Load::renumber(const ParticleRenumbering&, const Model&) {
  throw RunError("this load cannot be split over several ranks; run it on one rank");
}

}  // namespace brisance
