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

/// Fills in the measured figures; `passed` is the case's whole verdict (error within tolerance
/// and any further condition it checks).
inline void conclude(VerificationResult& r, double measured, double reference, double error,
                     double tolerance, bool passed) {
  r.measured = measured;
  r.reference = reference;
  r.error = error;
  r.tolerance = tolerance;
  r.passed = passed;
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
VerificationResult bond_damping();

}  // namespace brisance::verify
