#pragma once
// Snapshots for ParaView in VTK XML PolyData (.vtp), written by hand (no VTK dependency), and the
// .pvd collection that lists them with their times (DESIGN §3.6).
//
// A snapshot holds one point per particle (current position, m) with point arrays
//   fragment_id       UInt32   label of the particle's fragment (connected by intact beams)
//   fragment_size     UInt32   s, particles in that fragment
//   damage            Float32  broken fraction of the beams the particle started with (0–1;
//                              0 for a particle that had none)
//   velocity          Float64  3 components, m/s
//   angular_velocity  Float64  3 components, rad/s (world frame)
//   displacement      Float64  3 components, m, from the position at t = 0
//   radius            Float64  m
//   tag               UInt32   bit flags (tag_bits below)
//   region            UInt32   the scene's region/band id
// and field data
//   TimeValue         Float64  simulated time, µs (ParaView's time for a lone file)
//   step              Int64    time step number
//   tag_bits          String   the meaning of each bit of `tag` (tag::bits), one string per
//                              bit: "<value> <name>: <meaning>"
// One vertex cell per particle (so "Surface" rendering shows them; use Point Gaussian with the
// radius array for spheres), then one line cell per broken beam between its two particles'
// current positions: the crack network. Lines come after the vertices in cell order.
// Arrays are zlib-compressed appended data by default (vtk_xml.h); ascii is for eyeballing.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/io/vtk_xml.h"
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

/// What a run started with: its intact beams, each particle's count of them, its positions.
struct VtkReference {
  std::vector<BeamEnds> beams;
  std::vector<std::uint32_t> beams_of;  ///< per particle
  std::vector<double> x0, y0, z0;       ///< m
  static VtkReference of(const Model& model);
};

struct VtkSnapshot {
  const ParticleStore* particles = nullptr;
  const VtkReference* reference = nullptr;
  std::vector<std::uint32_t> fragment_id;    ///< per particle
  std::vector<std::uint32_t> fragment_size;  ///< per particle
  std::vector<float> damage;                 ///< per particle
  std::vector<BeamEnds> broken;
  double time_s = 0;
  std::uint64_t step = 0;
};

/// Labels fragments of `model` (intact beams), measures damage and lists the broken beams.
VtkSnapshot make_snapshot(const Model& model, const VtkReference& reference, std::uint64_t step,
                          double time_s);

std::string vtp_text(const VtkSnapshot& s, VtkEncoding encoding = VtkEncoding::compressed);
/// write_file_atomic of vtp_text.
void write_vtp(const std::filesystem::path& path, const VtkSnapshot& s,
               VtkEncoding encoding = VtkEncoding::compressed);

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
  VtkSeries(std::filesystem::path dir, VtkReference reference)
      : dir_(std::move(dir)), reference_(std::move(reference)) {}
  /// Removes every DIR/vtk/step_*.vtp and DIR/snapshots.pvd that `entries()` does not list
  /// (a fresh run: all of them, from an earlier run into the same folder; a resumed run: those
  /// written after its checkpoint). Returns the number of files removed.
  std::size_t remove_unlisted() const;
  void write(const Model& model, std::uint64_t step, double time_s);
  const std::vector<PvdEntry>& entries() const { return entries_; }
  void restore_entries(std::vector<PvdEntry> e) { entries_ = std::move(e); }
  std::filesystem::path pvd_path() const { return dir_ / "snapshots.pvd"; }

 private:
  std::filesystem::path dir_;
  VtkReference reference_;
  std::vector<PvdEntry> entries_;
};

/// The job's `output` object: a snapshot at the step nearest each of output.vtk_times_us, at
/// every multiple of output.vtk_every_us (t = 0 included), and at the last step when
/// output.vtk_final is true. Times past run.t_end_us are left out (warnings() says which).
class VtkSchedule {
 public:
  /// Null when the job asks for no snapshots or `dir` is empty. Call before the run (it records
  /// the reference state).
  static std::optional<VtkSchedule> for_job(const nlohmann::json& output,
                                            const std::filesystem::path& dir, const Model& model,
                                            double dt_s, double t_end_s);
  /// The steps the job's output asks snapshots at (sorted, unique; the same on every rank of a
  /// split run, which must gather the whole model at exactly these), and why a time was left out.
  static std::vector<std::uint64_t> steps(const nlohmann::json& output, double dt_s, double t_end_s,
                                          std::vector<std::string>* warnings = nullptr);
  /// Writes a snapshot if `step` is one of the scheduled steps. Returns true if it wrote one.
  bool at_step(const Model& model, std::uint64_t step, double time_s);
  const std::vector<std::string>& warnings() const { return warnings_; }
  VtkSeries& series() { return series_; }
  /// Continue after a checkpoint taken at `step`: the files it had written, later ones removed.
  void resume(std::vector<PvdEntry> written, std::uint64_t step);
  /// {"pvd": path, "files": n, "times_us": [...]}
  nlohmann::json to_json() const;
  /// The written files as saved in a checkpoint, and back.
  nlohmann::json entries_json() const;
  static std::vector<PvdEntry> entries_from_json(const nlohmann::json& j);

 private:
  VtkSchedule(VtkSeries series, std::vector<std::uint64_t> steps)
      : series_(std::move(series)), steps_(std::move(steps)) {}
  VtkSeries series_;
  std::vector<std::uint64_t> steps_;  // sorted, unique
  std::size_t next_ = 0;
  std::vector<std::string> warnings_;
};

}  // namespace brisance
