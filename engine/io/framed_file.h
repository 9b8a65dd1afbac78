#pragma once
// The frame shared by brisance's binary files (checkpoints, packings): a header that says what
// the file is and which layout it holds, a payload written in parts, and a trailer with the
// payload's length and CRC-32, so a reader can tell a file that is cut short, padded or damaged
// from one written by another version.
//
// Layout (host byte order, recorded in the header):
//   header   16-byte magic, u32 format, u32 byte-order mark 0x01020304, 40-byte writer
//            ("<version> git <commit>", zero-padded)
//   payload  whatever the file's own code writes through StateWriter (engine/kernel/state_io.h)
//   trailer  u64 payload bytes, u32 CRC-32 (zlib) of the payload, "END\0"
// Written through AtomicFile (temporary file, fsync, rename, directory fsync).
#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/io/atomic_file.h"
#include "engine/kernel/state_io.h"

namespace brisance {

/// What distinguishes one kind of framed file, and the words its errors use.
struct FrameKind {
  const char* magic;   ///< at most 15 characters; the header holds them zero-padded to 16
  std::uint32_t format;  ///< the payload layout this build writes and reads
  const char* noun;    ///< "checkpoint", "packing file"
  /// Appended to the messages about a damaged or cut file, e.g. "it cannot be resumed".
  const char* consequence;
};

/// "<version> git <commit>" of this build, as written into the header.
std::string frame_writer_text();

/// Writes one framed file. The payload goes to disk part by part (a part is filled into a
/// buffer, checksummed and written), so a large file never sits in memory twice.
class FramedWriter {
 public:
  FramedWriter(const std::filesystem::path& path, const FrameKind& kind);
  template <class Fill>
  void part(Fill fill) {
    buffer_.clear();
    StateWriter w(buffer_);
    fill(w);
    add(buffer_);
  }
  /// Writes the trailer and renames the file into place.
  void commit();

 private:
  void add(const std::string& bytes);
  AtomicFile file_;
  std::string buffer_;
  unsigned long crc_;
  std::uint64_t bytes_ = 0;
};

/// A framed file's payload, read whole and checked.
struct FramedPayload {
  std::string file;    ///< the whole file (the payload is not copied out of it)
  std::size_t offset = 0, size = 0;  ///< where the payload lies in `file`
  std::string writer;  ///< who wrote it, from the header
  const char* data() const { return file.data() + offset; }
};

/// Reads `path` and checks magic, byte order, format, length and CRC-32. Throws
/// InputError(path, ...) saying what is wrong: `missing` is the message for a file that is not
/// there; another magic, the other byte order, another format version (naming the writer),
/// cut short, padded or damaged each get their own message.
FramedPayload read_framed(const std::filesystem::path& path, const FrameKind& kind,
                          const std::string& missing);

}  // namespace brisance
