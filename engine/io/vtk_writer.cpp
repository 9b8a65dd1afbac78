#include "engine/io/vtk_writer.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/analysis/fit_api.h"
#include "engine/io/json_file.h"
#include "engine/kernel/step_schedule.h"

namespace brisance {

namespace fs = std::filesystem;

namespace {

std::uint64_t key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t{a} << 32) | b;
}

/// Tuple-major copy of three structure-of-arrays components.
std::vector<double> interleave(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& z) {
  std::vector<double> v(3 * x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    v[3 * i] = x[i];
    v[3 * i + 1] = y[i];
    v[3 * i + 2] = z[i];
  }
  return v;
}

std::string snapshot_name(std::uint64_t step) { return "vtk/step_" + std::to_string(step) + ".vtp"; }

}  // namespace

std::vector<BeamEnds> beam_ends(const BeamStore& beams) {
  std::vector<BeamEnds> out;
  out.reserve(beams.size());
  for (std::size_t b = 0; b < beams.size(); ++b)
    if (beams.intact[b]) out.push_back({beams.i[b], beams.j[b]});
  return out;
}

std::vector<BeamEnds> broken_beams(const std::vector<BeamEnds>& initial, const BeamStore& current) {
  std::vector<std::uint64_t> intact;
  intact.reserve(current.size());
  for (std::size_t b = 0; b < current.size(); ++b)
    if (current.intact[b]) intact.push_back(key(current.i[b], current.j[b]));
  std::sort(intact.begin(), intact.end());
  std::vector<BeamEnds> out;
  for (const BeamEnds& e : initial)
    if (!std::binary_search(intact.begin(), intact.end(), key(e.i, e.j))) out.push_back(e);
  return out;
}

VtkReference VtkReference::of(const Model& model) {
  VtkReference r;
  r.beams = beam_ends(model.beams);
  r.beams_of.assign(model.particles.size(), 0);
  for (const BeamEnds& e : r.beams) {
    ++r.beams_of[e.i];
    ++r.beams_of[e.j];
  }
  r.x0 = model.particles.px;
  r.y0 = model.particles.py;
  r.z0 = model.particles.pz;
  return r;
}

VtkSnapshot make_snapshot(const Model& model, const VtkReference& reference, std::uint64_t step,
                          double time_s) {
  VtkSnapshot s;
  s.particles = &model.particles;
  s.reference = &reference;
  s.step = step;
  s.time_s = time_s;
  const std::size_t n = model.particles.size();
  const analysis::FragmentLabels labels =
      analysis::label_fragments(n, model.beams.i.data(), model.beams.j.data(),
                                model.beams.intact.data(), model.beams.size());
  s.fragment_id = labels.fragment_of;
  s.fragment_size.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    s.fragment_size[i] = static_cast<std::uint32_t>(labels.size[labels.fragment_of[i]]);
  std::vector<std::uint32_t> intact(n, 0);
  const BeamStore& b = model.beams;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (b.intact[k]) {
      ++intact[b.i[k]];
      ++intact[b.j[k]];
    }
  s.damage.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t n0 = i < reference.beams_of.size() ? reference.beams_of[i] : 0;
    s.damage[i] = n0 > 0 ? static_cast<float>(1.0 - double(std::min(intact[i], n0)) / n0) : 0.0f;
  }
  s.broken = broken_beams(reference.beams, model.beams);
  return s;
}

std::string vtp_text(const VtkSnapshot& s, VtkEncoding enc) {
  const ParticleStore& p = *s.particles;
  const VtkReference& ref = *s.reference;
  const std::size_t n = p.size(), nl = s.broken.size();
  VtkXmlArrays arrays(enc);
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\"";
  out += arrays.file_attributes();
  out += ">\n<PolyData>\n<FieldData>\n";
  arrays.data_array(out, "TimeValue", std::vector<double>{s.time_s * 1e6}, 1, 1);
  arrays.data_array(out, "step", std::vector<std::int64_t>{static_cast<std::int64_t>(s.step)}, 1, 1);
  std::vector<std::string> bits;
  for (const tag::Bit& b : tag::bits)
    bits.push_back(std::to_string(b.value) + " " + b.name + ": " + b.meaning);
  arrays.string_array(out, "tag_bits", bits);
  out += "</FieldData>\n";
  out += "<Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" +
         std::to_string(n) + "\" NumberOfLines=\"" + std::to_string(nl) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "<PointData Scalars=\"fragment_size\" Vectors=\"velocity\">\n";
  arrays.data_array(out, "fragment_id", s.fragment_id);
  arrays.data_array(out, "fragment_size", s.fragment_size);
  arrays.data_array(out, "damage", s.damage);
  arrays.data_array(out, "velocity", interleave(p.vx, p.vy, p.vz), 3);
  arrays.data_array(out, "angular_velocity", interleave(p.wx, p.wy, p.wz), 3);
  {
    std::vector<double> d = interleave(p.px, p.py, p.pz);
    const bool have_ref = ref.x0.size() == n;
    for (std::size_t i = 0; i < n && have_ref; ++i) {
      d[3 * i] -= ref.x0[i];
      d[3 * i + 1] -= ref.y0[i];
      d[3 * i + 2] -= ref.z0[i];
    }
    if (!have_ref) std::fill(d.begin(), d.end(), 0.0);
    arrays.data_array(out, "displacement", d, 3);
  }
  arrays.data_array(out, "radius", p.radius);
  arrays.data_array(out, "tag", p.tag);
  arrays.data_array(out, "region", std::vector<std::uint32_t>(p.region.begin(), p.region.end()));
  out += "</PointData>\n<Points>\n";
  arrays.data_array(out, "position", interleave(p.px, p.py, p.pz), 3);
  out += "</Points>\n<Verts>\n";
  std::vector<std::int64_t> ids(n);
  for (std::size_t k = 0; k < n; ++k) ids[k] = static_cast<std::int64_t>(k);
  arrays.data_array(out, "connectivity", ids);
  for (std::size_t k = 0; k < n; ++k) ids[k] = static_cast<std::int64_t>(k + 1);
  arrays.data_array(out, "offsets", ids);
  out += "</Verts>\n<Lines>\n";
  std::vector<std::int64_t> ends(2 * nl), offsets(nl);
  for (std::size_t k = 0; k < nl; ++k) {
    ends[2 * k] = s.broken[k].i;
    ends[2 * k + 1] = s.broken[k].j;
    offsets[k] = static_cast<std::int64_t>(2 * (k + 1));
  }
  arrays.data_array(out, "connectivity", ends);
  arrays.data_array(out, "offsets", offsets);
  out += "</Lines>\n</Piece>\n</PolyData>\n";
  out += arrays.appended_data();
  out += "</VTKFile>\n";
  return out;
}

void write_vtp(const fs::path& path, const VtkSnapshot& s, VtkEncoding enc) {
  write_file_atomic(path, vtp_text(s, enc));
}

std::string pvd_text(const std::vector<PvdEntry>& entries) {
  std::ostringstream o;
  o.precision(17);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n<Collection>\n";
  // timestep in µs: ParaView shows it as the time value.
  for (const PvdEntry& e : entries)
    o << "<DataSet timestep=\"" << e.time_us << "\" group=\"\" part=\"0\" file=\"" << e.file
      << "\"/>\n";
  o << "</Collection>\n</VTKFile>\n";
  return o.str();
}

void write_pvd(const fs::path& path, const std::vector<PvdEntry>& entries) {
  write_file_atomic(path, pvd_text(entries));
}

std::size_t VtkSeries::remove_unlisted() const {
  std::size_t removed = 0;
  std::error_code ec;
  std::vector<std::string> listed;
  for (const PvdEntry& e : entries_) listed.push_back(fs::path(e.file).filename().string());
  if (fs::is_directory(dir_ / "vtk", ec))
    for (const auto& f : fs::directory_iterator(dir_ / "vtk", ec)) {
      const std::string name = f.path().filename().string();
      const bool ours = name.rfind("step_", 0) == 0 && f.path().extension() == ".vtp";
      if (ours && std::find(listed.begin(), listed.end(), name) == listed.end() &&
          fs::remove(f.path(), ec))
        ++removed;
    }
  if (entries_.empty() && fs::remove(pvd_path(), ec)) ++removed;
  return removed;
}

void VtkSeries::write(const Model& model, std::uint64_t step, double time_s) {
  const std::string name = snapshot_name(step);
  write_vtp(dir_ / name, make_snapshot(model, reference_, step, time_s));
  if (entries_.empty() || entries_.back().file != name) entries_.push_back({time_s * 1e6, name});
  write_pvd(pvd_path(), entries_);
}

std::vector<std::uint64_t> VtkSchedule::steps(const nlohmann::json& output, double dt_s, double t_end_s,
                                              std::vector<std::string>* warnings) {
  std::vector<std::uint64_t> steps;
  if (!output.is_object()) return steps;
  const std::uint64_t last = step_at(t_end_s, dt_s);
  if (output.contains("vtk_times_us"))
    for (const auto& t : output["vtk_times_us"]) {
      const double t_us = t.get<double>();
      const std::uint64_t k = step_at(t_us * 1e-6, dt_s);
      if (k <= last) {
        steps.push_back(k);
      } else if (warnings) {
        std::ostringstream m;
        m << "output.vtk_times_us: no snapshot at " << t_us << " us, after run.t_end_us = "
          << t_end_s * 1e6;
        warnings->push_back(m.str());
      }
    }
  const double every_us = output.value("vtk_every_us", 0.0);
  if (every_us > 0)
    for (std::uint64_t k = 0; step_at(k * every_us * 1e-6, dt_s) <= last; ++k)
      steps.push_back(step_at(k * every_us * 1e-6, dt_s));
  if (output.value("vtk_final", false)) steps.push_back(last);
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  return steps;
}

std::optional<VtkSchedule> VtkSchedule::for_job(const nlohmann::json& output, const fs::path& dir,
                                                const Model& model, double dt_s, double t_end_s) {
  if (dir.empty()) return std::nullopt;
  std::vector<std::string> warnings;
  std::vector<std::uint64_t> at = steps(output, dt_s, t_end_s, &warnings);
  if (at.empty()) return std::nullopt;
  VtkSchedule s(VtkSeries(dir, VtkReference::of(model)), std::move(at));
  s.warnings_ = std::move(warnings);
  return s;
}

bool VtkSchedule::at_step(const Model& model, std::uint64_t step, double time_s) {
  if (next_ >= steps_.size() || steps_[next_] != step) return false;
  ++next_;
  series_.write(model, step, time_s);
  return true;
}

void VtkSchedule::resume(std::vector<PvdEntry> written, std::uint64_t step) {
  series_.restore_entries(std::move(written));
  next_ = static_cast<std::size_t>(std::upper_bound(steps_.begin(), steps_.end(), step) - steps_.begin());
  series_.remove_unlisted();
  if (!series_.entries().empty()) write_pvd(series_.pvd_path(), series_.entries());
}

nlohmann::json VtkSchedule::to_json() const {
  nlohmann::json times = nlohmann::json::array();
  for (const PvdEntry& e : series_.entries()) times.push_back(e.time_us);
  return {{"pvd", series_.pvd_path().string()}, {"files", series_.entries().size()}, {"times_us", times}};
}

nlohmann::json VtkSchedule::entries_json() const {
  nlohmann::json j = nlohmann::json::array();
  for (const PvdEntry& e : series_.entries()) j.push_back({e.time_us, e.file});
  return j;
}

std::vector<PvdEntry> VtkSchedule::entries_from_json(const nlohmann::json& j) {
  std::vector<PvdEntry> out;
  for (const auto& e : j) out.push_back({e[0].get<double>(), e[1].get<std::string>()});
  return out;
}

}  // namespace brisance
