// The one rule for every file dmg reads (private header; the reading side of output_file.hpp):
//
//  1. Never blocks on open: the path is opened O_RDONLY|O_NONBLOCK|O_CLOEXEC, so a FIFO
//     without a writer (or a device that waits for carrier) returns at once instead of
//     hanging the run.
//  2. Only regular files: the OPEN DESCRIPTOR is fstat()ed (not the path, which could be
//     swapped between a check and the open) and anything else is refused before one byte is
//     read: "<path>: not a regular file (a FIFO); expected a YAML file". A symlink is followed.
//     Reading a FIFO would consume what its writer sent; a directory would fail later with a
//     misleading "bad magic number" or "file too large".
//  3. Then O_NONBLOCK is cleared, so reads are the ordinary blocking ones of a regular file.
//  4. Bounded where the caller gives a bound: a file over maxBytes is refused by its size
//     before anything is allocated ("expected a YAML file of at most 64 MiB, got ...").
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <istream>
#include <memory>
#include <string>

namespace dmg::detail {

/// An open regular file, read-only; the descriptor is closed by the destructor.
class InputFile {
 public:
  /// Opens `path` by the rule above. `kind` names what the caller expects ("YAML file",
  /// ".npy array") in the messages; maxBytes 0 means no bound. Throws std::runtime_error whose
  /// message begins with the path: "cannot open for reading: <reason>; expected a <kind>",
  /// "not a regular file (a directory); expected a <kind>", "expected a <kind> of at most
  /// N MiB, got M bytes".
  InputFile(const std::string& path, const std::string& kind, std::uint64_t maxBytes = 0);
  ~InputFile();
  InputFile(InputFile&& other) noexcept;
  InputFile& operator=(InputFile&& other) noexcept;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  int fd() const { return fd_; }
  /// The size fstat() gave at open.
  std::uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }
  const std::string& kind() const { return kind_; }

  /// Up to n bytes from the current offset; fewer only at the end of the file. Throws on a
  /// read error (naming the path).
  std::size_t read(void* dst, std::size_t n);
  /// Moves the offset back to the start (after a probe of the first bytes).
  void rewind();
  /// The whole file from its start, to its end (also when it changed size since the open),
  /// refusing more than maxBytes when a bound was given.
  std::string readAll();

  /// A buffered std::istream over the descriptor (tellg/seekg work), for parsers written
  /// against streams; valid while this object lives.
  std::istream& stream();
  /// A stdio stream over a duplicate of the descriptor (same offset), for C libraries such as
  /// libpng; closed by this object's destructor.
  std::FILE* stdio();

 private:
  struct Streams;
  std::string path_, kind_;
  std::uint64_t maxBytes_ = 0, size_ = 0;
  int fd_ = -1;
  std::unique_ptr<Streams> streams_;
};

/// The whole file at `path` by the rule above (for text: YAML, .cfg, CSV, COLLADA). A UTF-8
/// byte order mark (EF BB BF) at its start is removed when stripBom is true: editors on Windows
/// write one, and no format dmg reads gives those bytes a meaning.
std::string readWholeFile(const std::string& path, std::uint64_t maxBytes, const std::string& kind,
                          bool stripBom = true);

/// Removes a leading UTF-8 byte order mark; true when there was one.
bool stripUtf8Bom(std::string& text);

/// "a YAML file", "an arm file": the kind with its article, for messages.
std::string withArticle(const std::string& kind);

/// What a file that is not a regular one is, for the input and output rules' messages:
/// "a directory", "a character device", "a block device", "a FIFO", "a socket", "not a file";
/// `mode` is a stat() st_mode.
const char* fileTypeName(unsigned mode);

}  // namespace dmg::detail
