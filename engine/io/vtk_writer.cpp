#include "engine/io/vtk_writer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "engine/analysis/fit_api.h"
#include "engine/io/json_file.h"

namespace brisance {

namespace {

std::uint64_t key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t{a} << 32) | b;
}

void base64(const std::vector<unsigned char>& in, std::string& out) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::size_t k = 0;
  for (; k + 2 < in.size(); k += 3) {
    const unsigned v = (in[k] << 16) | (in[k + 1] << 8) | in[k + 2];
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (k < in.size()) {
    const unsigned v = (in[k] << 16) | (k + 1 < in.size() ? in[k + 1] << 8 : 0);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += k + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += '=';
  }
}

/// One <DataArray> of `count` tuples; value(k) gives the k-th scalar (tuple-major).
template <class T, class Value>
void data_array(std::string& out, const char* type, const char* name, int components,
                std::size_t scalars, Value value, VtkEncoding enc) {
  out += "<DataArray type=\"";
  out += type;
  out += "\"";
  if (name) {
    out += " Name=\"";
    out += name;
    out += "\"";
  }
  if (components > 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  out += enc == VtkEncoding::binary ? " format=\"binary\">\n" : " format=\"ascii\">\n";
  if (enc == VtkEncoding::binary) {
    // Little-endian host assumed (x86-64, aarch64), as VTK's byte_order attribute says.
    std::vector<unsigned char> bytes(8 + scalars * sizeof(T));
    const std::uint64_t n = scalars * sizeof(T);
    std::memcpy(bytes.data(), &n, 8);
    for (std::size_t k = 0; k < scalars; ++k) {
      const T v = static_cast<T>(value(k));
      std::memcpy(bytes.data() + 8 + k * sizeof(T), &v, sizeof(T));
    }
    base64(bytes, out);
    out += "\n";
  } else {
    char buf[40];
    for (std::size_t k = 0; k < scalars; ++k) {
      if constexpr (std::is_floating_point_v<T>)
        std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(value(k)));
      else
        std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(value(k)));
      out += buf;
      out += (k + 1) % 12 == 0 || k + 1 == scalars ? '\n' : ' ';
    }
  }
  out += "</DataArray>\n";
}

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

VtkSnapshot make_snapshot(const Model& model, const std::vector<BeamEnds>& initial) {
  VtkSnapshot s;
  s.particles = &model.particles;
  const analysis::FragmentLabels labels =
      analysis::label_fragments(model.particles.size(), model.beams.i.data(), model.beams.j.data(),
                                model.beams.intact.data(), model.beams.size());
  s.fragment_id = labels.fragment_of;
  s.fragment_size.resize(labels.fragment_of.size());
  for (std::size_t i = 0; i < labels.fragment_of.size(); ++i)
    s.fragment_size[i] = static_cast<std::uint32_t>(labels.size[labels.fragment_of[i]]);
  s.broken = broken_beams(initial, model.beams);
  return s;
}

std::string vtp_text(const VtkSnapshot& s, VtkEncoding enc) {
  const ParticleStore& p = *s.particles;
  const std::size_t n = p.size(), nl = s.broken.size();
  std::string out;
  out.reserve(n * (enc == VtkEncoding::binary ? 120 : 250) + nl * 40 + 1024);
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n<PolyData>\n";
  out += "<Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" +
         std::to_string(n) + "\" NumberOfLines=\"" + std::to_string(nl) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "<PointData Scalars=\"fragment_size\" Vectors=\"velocity\">\n";
  data_array<std::uint32_t>(out, "UInt32", "fragment_id", 1, n,
                            [&](std::size_t k) { return s.fragment_id[k]; }, enc);
  data_array<std::uint32_t>(out, "UInt32", "fragment_size", 1, n,
                            [&](std::size_t k) { return s.fragment_size[k]; }, enc);
  data_array<double>(out, "Float64", "velocity", 3, 3 * n, [&](std::size_t k) {
    const std::size_t i = k / 3;
    return k % 3 == 0 ? p.vx[i] : k % 3 == 1 ? p.vy[i] : p.vz[i];
  }, enc);
  data_array<double>(out, "Float64", "radius", 1, n, [&](std::size_t k) { return p.radius[k]; }, enc);
  data_array<std::uint32_t>(out, "UInt32", "tag", 1, n, [&](std::size_t k) { return p.tag[k]; }, enc);
  data_array<std::uint32_t>(out, "UInt32", "region", 1, n,
                            [&](std::size_t k) { return std::uint32_t{p.region[k]}; }, enc);
  out += "</PointData>\n<Points>\n";
  data_array<double>(out, "Float64", "position", 3, 3 * n, [&](std::size_t k) {
    const std::size_t i = k / 3;
    return k % 3 == 0 ? p.px[i] : k % 3 == 1 ? p.py[i] : p.pz[i];
  }, enc);
  out += "</Points>\n<Verts>\n";
  data_array<std::int64_t>(out, "Int64", "connectivity", 1, n, [](std::size_t k) { return k; }, enc);
  data_array<std::int64_t>(out, "Int64", "offsets", 1, n, [](std::size_t k) { return k + 1; }, enc);
  out += "</Verts>\n<Lines>\n";
  data_array<std::int64_t>(out, "Int64", "connectivity", 1, 2 * nl, [&](std::size_t k) {
    return k % 2 == 0 ? s.broken[k / 2].i : s.broken[k / 2].j;
  }, enc);
  data_array<std::int64_t>(out, "Int64", "offsets", 1, nl,
                           [](std::size_t k) { return 2 * (k + 1); }, enc);
  out += "</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return out;
}

void write_vtp(const std::filesystem::path& path, const VtkSnapshot& s, VtkEncoding enc) {
  write_file_atomic(path, vtp_text(s, enc));
}

std::string pvd_text(const std::vector<PvdEntry>& entries) {
  std::ostringstream o;
  o.precision(10);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n<Collection>\n";
  // timestep in µs: ParaView shows it as the time value.
  for (const PvdEntry& e : entries)
    o << "<DataSet timestep=\"" << e.time_us << "\" group=\"\" part=\"0\" file=\"" << e.file
      << "\"/>\n";
  o << "</Collection>\n</VTKFile>\n";
  return o.str();
}

void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries) {
  write_file_atomic(path, pvd_text(entries));
}

void VtkSeries::write(const Model& model, std::uint64_t step, double time_s) {
  const std::string name = "vtk/step_" + std::to_string(step) + ".vtp";
  write_vtp(dir_ / name, make_snapshot(model, initial_));
  // A final snapshot at a step already written (requested time = end) replaces, not repeats.
  if (entries_.empty() || entries_.back().file != name) entries_.push_back({time_s * 1e6, name});
  write_pvd(pvd_path(), entries_);
}

std::optional<VtkSchedule> VtkSchedule::for_job(const nlohmann::json& output,
                                                const std::filesystem::path& dir, const Model& model) {
  if (dir.empty() || !output.is_object()) return std::nullopt;
  std::vector<double> times_s;
  if (output.contains("vtk_times_us"))
    for (const auto& t : output["vtk_times_us"]) times_s.push_back(t.get<double>() * 1e-6);
  const bool final = output.value("vtk_final", false);
  if (times_s.empty() && !final) return std::nullopt;
  std::sort(times_s.begin(), times_s.end());
  return VtkSchedule(VtkSeries(dir, beam_ends(model.beams)), std::move(times_s), final);
}

void VtkSchedule::on_check(const Model& model, std::uint64_t step, double time_s) {
  // One file however many requested times this check passed (they would be identical).
  if (!due(time_s)) return;
  while (next_ < times_s_.size() && time_s >= times_s_[next_] * (1 - 1e-12)) ++next_;
  series_.write(model, step, time_s);
}

void VtkSchedule::at_end(const Model& model, std::uint64_t step, double time_s) {
  if (final_) series_.write(model, step, time_s);
}

nlohmann::json VtkSchedule::to_json() const {
  return {{"pvd", series_.pvd_path().string()}, {"files", series_.entries().size()}};
}

}  // namespace brisance
