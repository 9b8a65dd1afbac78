#pragma once
// Scene shapes (SI). A box spans [0, size] on each axis; a cylinder has its axis on z through
// x = y = 0 and spans z in [0, length], with an optional coaxial hole. A particle belongs to the
// scene when its whole sphere is inside (depth(centre) >= radius).
// A disk is a cylinder one particle layer thick (length = the layer's thickness) whose motion is
// held in its plane: its depth() measures only the in-plane distance to the mantle and the hole,
// since its flat faces are never free surfaces (nothing can move through them).
#include "engine/common/vec3.h"

namespace brisance {

enum class ShapeKind { box, cylinder, disk };

struct Domain {
  ShapeKind kind = ShapeKind::box;
  Vec3 size_m{3e-3, 3e-3, 3e-3};  ///< box edges
  double radius_m = 0.07;         ///< cylinder, disk
  double hole_radius_m = 0.0;     ///< cylinder, disk; 0 = no hole
  double length_m = 0.28;         ///< cylinder; disk: the layer thickness

  Vec3 lo() const;  ///< bounding box corners
  Vec3 hi() const;
  /// Distance from p to the nearest boundary, positive inside, negative outside.
  double depth(Vec3 p) const;
  /// Volume of the region with depth >= delta (the shape eroded by delta; 0 if nothing is left).
  double eroded_volume_m3(double delta_m) const;
  double volume_m3() const { return eroded_volume_m3(0.0); }
  /// Smallest extent a particle must fit into (box: shortest edge; cylinder: wall or length).
  double thinnest_m() const;
  const char* name() const {
    return kind == ShapeKind::box ? "box" : kind == ShapeKind::disk ? "disk" : "cylinder";
  }
};

}  // namespace brisance
