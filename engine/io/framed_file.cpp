#include "engine/io/framed_file.h"

#include <zlib.h>

#include <cstring>
#include <fstream>

#include "engine/common/error.h"
#include "engine/common/version.h"

namespace brisance {

namespace {

constexpr std::uint32_t kByteOrder = 0x01020304;
constexpr std::size_t kMagicBytes = 16;
constexpr std::size_t kWriterBytes = 40;
constexpr std::size_t kHeaderBytes = kMagicBytes + 4 + 4 + kWriterBytes;
constexpr char kEnd[4] = {'E', 'N', 'D', '\0'};
constexpr std::size_t kTrailerBytes = 8 + 4 + 4;

void magic_bytes(const FrameKind& kind, char out[kMagicBytes]) {
  std::memset(out, 0, kMagicBytes);
  std::memcpy(out, kind.magic, std::min(std::strlen(kind.magic), kMagicBytes - 1));
}

}  // namespace

std::string frame_writer_text() { return std::string(version()) + " git " + git_commit(); }

FramedWriter::FramedWriter(const std::filesystem::path& path, const FrameKind& kind)
    : file_(path), crc_(crc32_z(0, nullptr, 0)) {
  char header[kHeaderBytes] = {};
  magic_bytes(kind, header);
  std::memcpy(header + kMagicBytes, &kind.format, 4);
  std::memcpy(header + kMagicBytes + 4, &kByteOrder, 4);
  const std::string writer = frame_writer_text();
  std::memcpy(header + kMagicBytes + 8, writer.data(), std::min(writer.size(), kWriterBytes - 1));
  file_.write(header, sizeof header);
}

void FramedWriter::add(const std::string& bytes) {
  crc_ = crc32_z(crc_, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size());
  bytes_ += bytes.size();
  file_.write(bytes);
}

void FramedWriter::commit() {
  char trailer[kTrailerBytes];
  const auto crc = static_cast<std::uint32_t>(crc_);
  std::memcpy(trailer, &bytes_, 8);
  std::memcpy(trailer + 8, &crc, 4);
  std::memcpy(trailer + 12, kEnd, 4);
  file_.write(trailer, sizeof trailer);
  file_.commit();
}

FramedPayload read_framed(const std::filesystem::path& path, const FrameKind& kind,
                          const std::string& missing) {
  const std::string where = path.string();
  const std::string noun = kind.noun;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(where, missing);
  std::ifstream in(path, std::ios::binary);
  FramedPayload out;
  std::string& data = out.file;
  data.assign(std::filesystem::file_size(path, ec), '\0');
  if (ec || !in.read(data.data(), static_cast<std::streamsize>(data.size())))
    throw InputError(where, "cannot read the " + noun);

  char magic[kMagicBytes];
  magic_bytes(kind, magic);
  if (data.size() < kMagicBytes || std::memcmp(data.data(), magic, kMagicBytes) != 0)
    throw InputError(where, "not a brisance " + noun);
  if (data.size() < kHeaderBytes + kTrailerBytes)
    throw InputError(where, "the " + noun + " is cut short (" + std::to_string(data.size()) +
                                " bytes); " + kind.consequence);
  std::uint32_t format = 0, order = 0;
  std::memcpy(&format, data.data() + kMagicBytes, 4);
  std::memcpy(&order, data.data() + kMagicBytes + 4, 4);
  out.writer.assign(data.data() + kMagicBytes + 8, strnlen(data.data() + kMagicBytes + 8, kWriterBytes));
  if (order != kByteOrder)
    throw InputError(where, "the " + noun + " was written on a machine of the other byte order");
  if (format != kind.format)
    throw InputError(where, noun + " format " + std::to_string(format) + " (written by brisance " +
                                out.writer + "); this build (" + frame_writer_text() +
                                ") reads format " + std::to_string(kind.format) +
                                " only: read it with the version that wrote it");
  const char* tail = data.data() + data.size() - kTrailerBytes;
  std::uint64_t bytes = 0;
  std::uint32_t crc = 0;
  std::memcpy(&bytes, tail, 8);
  std::memcpy(&crc, tail + 8, 4);
  const std::size_t payload_bytes = data.size() - kHeaderBytes - kTrailerBytes;
  if (std::memcmp(tail + 12, kEnd, 4) != 0 || bytes != payload_bytes)
    throw InputError(where, "the " + noun + " is cut short or padded (" + std::to_string(data.size()) +
                                " bytes); " + kind.consequence);
  const char* payload = data.data() + kHeaderBytes;
  if (crc32_z(crc32_z(0, nullptr, 0), reinterpret_cast<const Bytef*>(payload), payload_bytes) != crc)
    throw InputError(where, "the " + noun + " is damaged (its CRC-32 does not match); " + kind.consequence);
  out.offset = kHeaderBytes;
  out.size = payload_bytes;
  return out;
}

}  // namespace brisance
