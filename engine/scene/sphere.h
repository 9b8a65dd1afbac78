#pragma once
// What a packing produces: sphere centres and radii (SI), in a deterministic order.
#include <vector>

#include "engine/common/vec3.h"

namespace brisance {

struct Sphere {
  Vec3 centre;
  double radius_m;
};

using SphereList = std::vector<Sphere>;

}  // namespace brisance
