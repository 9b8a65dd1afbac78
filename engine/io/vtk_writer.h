#pragma once
// Snapshots for ParaView in VTK XML PolyData (.vtp), written by hand (no VTK dependency), and the
// .pvd collection that lists them with their times (DESIGN §3.6, issue 3).
//
// A snapshot holds one point per particle (current position, m) with point arrays
//   fragment_id    UInt32   label of the particle's fragment (connected by intact beams)
//   fragment_size  UInt32   s, particles in that fragment
//   velocity       Float64  3 components, m/s
//   radius         Float64  m
//   tag            UInt32   tag:: flags (free surface, lost beam, fixed, quiet, load surface)
//   region         UInt32   the scene's region/band id
// one vertex cell per particle (so "Surface" rendering shows them; use Point Gaussian with the
// radius array for spheres), then one line cell per broken beam between its two particles'
// current positions: the crack network. Lines come after the vertices in cell order.
// Binary arrays are base64 of a UInt64 byte count followed by the little-endian data (the
// layout VTK's own writer uses with header_type="UInt64"); ascii is there for eyeballing.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/model/model.h"

namespace brisance {

struct BeamEnds {
  std::uint32_t i, j;
};

/// The beams a run started with, to tell later which ones broke (the kernel compacts broken
/// beams away, so the crack network must be recovered from the initial list).
std::vector<BeamEnds> beam_ends(const BeamStore& beams);
/// Beams of `initial` that are not intact in `current` (same particle numbering).
std::vector<BeamEnds> broken_beams(const std::vector<BeamEnds>& initial, const BeamStore& current);

enum class VtkEncoding { ascii, binary };

struct VtkSnapshot {
  const ParticleStore* particles = nullptr;
  std::vector<std::uint32_t> fragment_id;    ///< per particle
  std::vector<std::uint32_t> fragment_size;  ///< per particle
  std::vector<BeamEnds> broken;
};

/// Labels fragments of `model` (intact beams) and lists the broken beams of `initial`.
VtkSnapshot make_snapshot(const Model& model, const std::vector<BeamEnds>& initial);

std::string vtp_text(const VtkSnapshot& s, VtkEncoding encoding = VtkEncoding::binary);
/// write_file_atomic of vtp_text.
void write_vtp(const std::filesystem::path& path, const VtkSnapshot& s,
               VtkEncoding encoding = VtkEncoding::binary);

struct PvdEntry {
  double time_us;
  std::string file;  ///< relative to the .pvd's directory
};
std::string pvd_text(const std::vector<PvdEntry>& entries);
void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries);

/// Writes the snapshots of one run into DIR/vtk/step_<n>.vtp and keeps DIR/snapshots.pvd
/// listing them (rewritten atomically after each file, so a stopped run leaves a valid set).
class VtkSeries {
 public:
  VtkSeries(std::filesystem::path dir, std::vector<BeamEnds> initial_beams)
      : dir_(std::move(dir)), initial_(std::move(initial_beams)) {}
  void write(const Model& model, std::uint64_t step, double time_s);
  const std::vector<PvdEntry>& entries() const { return entries_; }
  std::filesystem::path pvd_path() const { return dir_ / "snapshots.pvd"; }

 private:
  std::filesystem::path dir_;
  std::vector<BeamEnds> initial_;
  std::vector<PvdEntry> entries_;
};

/// The job's `output` object: snapshots at the first progress check (every 50 steps) at or
/// after each of output.vtk_times_us (the .pvd records the actual time), and at the end when
/// output.vtk_final is true.
class VtkSchedule {
 public:
  /// Null when the job asks for no snapshots or `dir` is empty. Call before the run (it records
  /// the intact beams).
  static std::optional<VtkSchedule> for_job(const nlohmann::json& output,
                                            const std::filesystem::path& dir, const Model& model);
  void on_check(const Model& model, std::uint64_t step, double time_s);
  /// True when on_check at `time_s` would write a snapshot (a run split over ranks gathers the
  /// whole model for it only then).
  bool due(double time_s) const {
    return next_ < times_s_.size() && time_s >= times_s_[next_] * (1 - 1e-12);
  }
  void at_end(const Model& model, std::uint64_t step, double time_s);
  /// {"pvd": path, "files": n}
  nlohmann::json to_json() const;

 private:
  VtkSchedule(VtkSeries series, std::vector<double> times_s, bool final)
      : series_(std::move(series)), times_s_(std::move(times_s)), final_(final) {}
  VtkSeries series_;
  std::vector<double> times_s_;  // sorted
  std::size_t next_ = 0;
  bool final_ = false;
};

}  // namespace brisance
