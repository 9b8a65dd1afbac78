#include "engine/io/vtk_xml.h"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <type_traits>

#include "engine/common/error.h"

namespace brisance {

namespace {

constexpr std::size_t kBlockBytes = 32768;  // VTK's own default

/// zlib blocks of `size` bytes with VTK's UInt64 header in front.
std::string compress_blocks(const unsigned char* data, std::size_t size) {
  const std::size_t blocks = (size + kBlockBytes - 1) / kBlockBytes;
  std::vector<std::string> out(blocks);
  int failed = 0;
  // Each block on its own: the bytes are the same for any thread count.
#pragma omp parallel for schedule(dynamic, 16) reduction(|| : failed)
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t n = std::min(kBlockBytes, size - b * kBlockBytes);
    uLongf len = compressBound(n);
    out[b].resize(len);
    // Level 1: doubles compress little better at higher levels, and a snapshot of a large
    // scene must not stall the run for seconds.
    failed = failed ||
             compress2(reinterpret_cast<Bytef*>(out[b].data()), &len, data + b * kBlockBytes, n, 1) != Z_OK;
    out[b].resize(len);
  }
  if (failed) throw RunError("VTK snapshot: zlib could not compress a block (out of memory?)");
  std::vector<std::uint64_t> header = {blocks, kBlockBytes, size % kBlockBytes};
  for (const auto& b : out) header.push_back(b.size());
  std::string s(reinterpret_cast<const char*>(header.data()), header.size() * 8);
  for (const auto& b : out) s += b;
  return s;
}

template <class T>
std::string ascii_text(const std::vector<T>& values) {
  std::string s;
  s.reserve(values.size() * 12);
  char buf[40];
  for (std::size_t k = 0; k < values.size(); ++k) {
    std::to_chars_result r;
    if constexpr (std::is_same_v<T, std::uint8_t>)
      r = std::to_chars(buf, buf + sizeof buf, static_cast<unsigned>(values[k]));
    else
      r = std::to_chars(buf, buf + sizeof buf, values[k]);
    s.append(buf, r.ptr);
    s += (k + 1) % 12 == 0 || k + 1 == values.size() ? '\n' : ' ';
  }
  return s;
}

}  // namespace

template <> const char* vtk_type_name<double>() { return "Float64"; }
template <> const char* vtk_type_name<float>() { return "Float32"; }
template <> const char* vtk_type_name<std::int64_t>() { return "Int64"; }
template <> const char* vtk_type_name<std::uint64_t>() { return "UInt64"; }
template <> const char* vtk_type_name<std::uint32_t>() { return "UInt32"; }
template <> const char* vtk_type_name<std::uint8_t>() { return "UInt8"; }

void VtkXmlArrays::element(std::string& xml, const char* type, const char* name, int components,
                           std::size_t tuples, const void* bytes, std::size_t size,
                           const std::string& text, bool string_array) {
  xml += string_array ? "<Array type=\"" : "<DataArray type=\"";
  xml += type;
  xml += "\" Name=\"";
  xml += name;
  xml += "\"";
  if (components > 1) xml += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  if (tuples > 0) xml += " NumberOfTuples=\"" + std::to_string(tuples) + "\"";
  const char* close = string_array ? "</Array>\n" : "</DataArray>\n";
  if (encoding_ == VtkEncoding::ascii) {
    xml += " format=\"ascii\">\n";
    xml += text;
    xml += close;
    return;
  }
  xml += " format=\"appended\" offset=\"" + std::to_string(appended_.size()) + "\"/>\n";
  appended_ += compress_blocks(static_cast<const unsigned char*>(bytes), size);
}

template <class T>
void VtkXmlArrays::data_array(std::string& xml, const char* name, const std::vector<T>& values,
                              int components, std::size_t tuples) {
  element(xml, vtk_type_name<T>(), name, components, tuples, values.data(),
          values.size() * sizeof(T),
          encoding_ == VtkEncoding::ascii ? ascii_text(values) : std::string());
}

void VtkXmlArrays::string_array(std::string& xml, const char* name,
                                const std::vector<std::string>& values) {
  std::vector<std::uint8_t> bytes;
  for (const std::string& v : values) {
    bytes.insert(bytes.end(), v.begin(), v.end());
    bytes.push_back(0);
  }
  element(xml, "String", name, 1, values.size(), bytes.data(), bytes.size(),
          encoding_ == VtkEncoding::ascii ? ascii_text(bytes) : std::string(), true);
}

const char* VtkXmlArrays::file_attributes() const {
  return encoding_ == VtkEncoding::compressed ? " compressor=\"vtkZLibDataCompressor\"" : "";
}

std::string VtkXmlArrays::appended_data() const {
  if (encoding_ == VtkEncoding::ascii) return {};
  std::string s = "<AppendedData encoding=\"raw\">\n_";
  s += appended_;
  s += "\n</AppendedData>\n";
  return s;
}

template void VtkXmlArrays::data_array(std::string&, const char*, const std::vector<double>&, int, std::size_t);
template void VtkXmlArrays::data_array(std::string&, const char*, const std::vector<float>&, int, std::size_t);
template void VtkXmlArrays::data_array(std::string&, const char*, const std::vector<std::int64_t>&, int, std::size_t);
template void VtkXmlArrays::data_array(std::string&, const char*, const std::vector<std::uint32_t>&, int, std::size_t);
template void VtkXmlArrays::data_array(std::string&, const char*, const std::vector<std::uint8_t>&, int, std::size_t);

}  // namespace brisance
