#pragma once
// The verification cases, one function each; registered in verification.cpp.
#include "engine/api/verification.h"

namespace brisance::verify {

inline VerificationResult started(std::string name, std::string quantity) {
  VerificationResult r;
  r.name = std::move(name);
  r.quantity = std::move(quantity);
  return r;
}

VerificationResult stiffness_matrix();
VerificationResult cantilever();
VerificationResult fracture_threshold();
VerificationResult wave_speed();
VerificationResult rigid_rotation();
VerificationResult energy_conservation();
VerificationResult stability_limit();
VerificationResult restitution();
VerificationResult fragments();
VerificationResult determinism_threads();

}  // namespace brisance::verify
