#pragma once
// The data arrays of a VTK XML file (PolyData here), in one of two encodings:
//   compressed  format="appended": every array's bytes follow the XML in one raw
//               <AppendedData> block, cut into 32 KiB blocks, each compressed with zlib
//               (compressor="vtkZLibDataCompressor", header_type="UInt64": per array the UInt64
//               header [blocks, block size, last block size (0: full), compressed sizes...]),
//               the layout VTK's own writer uses; blocks are compressed in parallel.
//   ascii       values inline as text, for eyeballing and diffs.
// Little-endian host assumed (x86-64, aarch64), as the byte_order attribute says.
#include <cstdint>
#include <string>
#include <vector>

namespace brisance {

enum class VtkEncoding { compressed, ascii };

class VtkXmlArrays {
 public:
  explicit VtkXmlArrays(VtkEncoding encoding) : encoding_(encoding) {}

  /// Appends a <DataArray> element for `values` (tuples × components, tuple-major) to `xml`.
  /// `tuples` > 0 adds NumberOfTuples (field data needs it).
  template <class T>
  void data_array(std::string& xml, const char* name, const std::vector<T>& values,
                  int components = 1, std::size_t tuples = 0);
  /// A vtkStringArray (field data): each string's characters and a terminating zero.
  void string_array(std::string& xml, const char* name, const std::vector<std::string>& values);

  /// The <VTKFile ...> attributes this encoding needs after header_type.
  const char* file_attributes() const;
  /// The <AppendedData> element (empty for ascii); call after the last array.
  std::string appended_data() const;

 private:
  void element(std::string& xml, const char* type, const char* name, int components,
               std::size_t tuples, const void* bytes, std::size_t size, const std::string& text,
               bool string_array = false);
  VtkEncoding encoding_;
  std::string appended_;
};

/// The VTK type name of T (Float64, Float32, Int64, UInt32, UInt8...).
template <class T>
const char* vtk_type_name();

}  // namespace brisance
