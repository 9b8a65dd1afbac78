#pragma once
// Sphere packings made by other programs, read into a scene (scene.packing_file):
//   csv     a header naming the columns with their unit (x_mm,y_mm,z_mm,r_mm; r or d; _m, _mm,
//           _um ...), then one sphere a row; '#' starts a comment line
//   lammps  a LAMMPS data file of atom_style sphere (Atoms rows: id type diameter density x y z
//           [ix iy iz]); the length unit from the title's "units = ..." (write_data puts it
//           there) or scene.packing_length_unit
//   yade    Yade's text export (ymport.text / export.text): one sphere a line, x y z r, SI units
// The native binary packing (`brisance pack`) is read by engine/io/packing_file.h.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/scene/sphere.h"

namespace brisance {

struct ImportedSpheres {
  SphereList spheres;               ///< SI, scene.packing_offset_mm applied, in the file's order
                                    ///< (LAMMPS: by atom id)
  std::vector<std::size_t> lines;   ///< 1-based line of each sphere in the file
  std::string file;                 ///< the path as given
  std::string format;               ///< "csv" | "lammps" | "yade"
  std::string length_unit;          ///< the unit the file's lengths were read in ("m", "mm", ...)
};

/// The format of a text packing from its first bytes: "lammps" (a "N atoms" header line), "csv"
/// (a first data line with a comma or a letter) or "yade" (numbers separated by blanks).
std::string detect_packing_format(const std::string& head);

/// Metres per unit for the unit names the packing formats use (m, cm, mm, um, nm, A), or 0.
double metres_per_unit(const std::string& unit);

/// Parses a text packing of `format` (csv | lammps | yade). `length_unit` is
/// scene.packing_length_unit ("auto" = what the file states; Yade: m). Throws
/// InputError("/scene/packing_file", "<file> line <n>: ...") for the first malformed line, a
/// missing or contradictory unit, a non-positive radius, a duplicate LAMMPS atom id.
ImportedSpheres parse_sphere_text(const std::string& text, const std::string& format,
                                  const std::string& length_unit, Vec3 offset_m,
                                  const std::string& file);

}  // namespace brisance
