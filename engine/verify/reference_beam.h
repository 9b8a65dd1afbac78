#pragma once
// The verification's own beam constants and stiffness matrix, written from the inputs (E, ν, the
// square section's side w, the rest length L) and Eq. 2.27 alone. The kernel has its own
// (BeamSection, beam_stiffness, apply_linear_stiffness); the cases compare against these so that
// an error in the kernel's constants cannot cancel out of its own reference.
#include <Eigen/Dense>

namespace brisance::verify {

/// Stiffness constants of one beam with a square section of side w.
struct ReferenceBeam {
  double axial_N_m = 0;   ///< EA/L = E w² / L
  double bending_Nm = 0;  ///< EI/L = E w⁴ / (12 L)
  double torsion_Nm = 0;  ///< GJ/L = E / (2 (1 + ν)) · w⁴ / (6 L)
};

/// `factor` scales all three (the weak beams' stiffness factor).
inline ReferenceBeam reference_beam(double E_Pa, double nu, double w_m, double L_m,
                                    double factor = 1.0) {
  const double w2 = w_m * w_m, w4 = w2 * w2;
  const double G_Pa = E_Pa / (2.0 * (1.0 + nu));
  return {factor * E_Pa * w2 / L_m, factor * E_Pa * w4 / (12.0 * L_m),
          factor * G_Pa * w4 / (6.0 * L_m)};
}

/// Eq. 2.27: the 12×12 stiffness matrix in the beam's local frame (x along the chord), acting on
/// (u_i, θ_i, u_j, θ_j); K·r is minus the restoring load.
inline Eigen::Matrix<double, 12, 12> stiffness_eq_2_27(const ReferenceBeam& k, double L) {
  const double a = k.axial_N_m, b = 12 * k.bending_Nm / (L * L), g = 6 * k.bending_Nm / L,
               z = k.torsion_Nm, h = 4 * k.bending_Nm, w = 2 * k.bending_Nm;
  Eigen::Matrix<double, 12, 12> K;
  K << a, 0, 0, 0, 0, 0, -a, 0, 0, 0, 0, 0,
       0, b, 0, 0, 0, g, 0, -b, 0, 0, 0, g,
       0, 0, b, 0, -g, 0, 0, 0, -b, 0, -g, 0,
       0, 0, 0, z, 0, 0, 0, 0, 0, -z, 0, 0,
       0, 0, -g, 0, h, 0, 0, 0, g, 0, w, 0,
       0, g, 0, 0, 0, h, 0, -g, 0, 0, 0, w,
       -a, 0, 0, 0, 0, 0, a, 0, 0, 0, 0, 0,
       0, -b, 0, 0, 0, -g, 0, b, 0, 0, 0, -g,
       0, 0, -b, 0, g, 0, 0, 0, b, 0, g, 0,
       0, 0, 0, -z, 0, 0, 0, 0, 0, z, 0, 0,
       0, 0, -g, 0, w, 0, 0, 0, g, 0, h, 0,
       0, g, 0, 0, 0, w, 0, -g, 0, 0, 0, h;
  return K;
}

/// Rows: the unit chord e and two unit vectors completing a right-handed frame. With the square
/// section's equal bending stiffnesses, Eq. 2.27 does not depend on which pair is chosen.
inline Eigen::Matrix3d local_frame(const Eigen::Vector3d& e) {
  const Eigen::Vector3d helper =
      std::abs(e.x()) < 0.9 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 1, 0);
  const Eigen::Vector3d ey = e.cross(helper).normalized();
  const Eigen::Vector3d ez = e.cross(ey);
  Eigen::Matrix3d T;
  T.row(0) = e;
  T.row(1) = ey;
  T.row(2) = ez;
  return T;
}

/// Eq. 2.27 in the global frame for a beam along unit chord e: Tᵀ K T with T = diag(R, R, R, R).
inline Eigen::Matrix<double, 12, 12> global_stiffness_eq_2_27(const ReferenceBeam& k, double L,
                                                              const Eigen::Vector3d& e) {
  const Eigen::Matrix3d R = local_frame(e);
  Eigen::Matrix<double, 12, 12> T = Eigen::Matrix<double, 12, 12>::Zero();
  for (int b = 0; b < 4; ++b) T.block<3, 3>(3 * b, 3 * b) = R;
  return T.transpose() * stiffness_eq_2_27(k, L) * T;
}

/// Mass and moment of inertia of a solid sphere of radius r: (4/3)πr³ρ and (2/5) m r².
inline double sphere_mass_kg(double r_m, double density_kg_m3) {
  return 4.0 / 3.0 * 3.14159265358979323846 * r_m * r_m * r_m * density_kg_m3;
}
inline double sphere_inertia_kg_m2(double r_m, double density_kg_m3) {
  return 0.4 * sphere_mass_kg(r_m, density_kg_m3) * r_m * r_m;
}

}  // namespace brisance::verify
