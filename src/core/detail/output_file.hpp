// The one rule for every file dmg writes (private header; docs/formats.md "Writing files"):
//
//  1. Whole or not at all: the bytes go to a temporary of a unique name beside the target
//     (`<name>.part-XXXXXX`, created with O_CREAT|O_EXCL), are fsync'ed, and the temporary is
//     renamed over the target. A crash, a kill -9 or a full disk leaves the old file intact
//     (and at most a `.part-` temporary beside it).
//  2. Only regular files: a directory, device, FIFO or socket at the path is refused ("not a
//     regular file"); a symlink is followed, so its target is written and the link kept.
//  3. Never an input: an output that is the same file (st_dev, st_ino) as an input registered
//     with addOutputInput() is refused before anything is written.
//  4. Never a file that is not ours: an existing file must be empty or hold the kind being
//     written (by its magic: a grid "DMGCSPACE", a tail cache "DMGTAILS", "\x93NUMPY", "\x89PNG";
//     a CSV whose first line is a header dmg writes); anything else is refused, naming the path
//     and what it holds, unless forced (setOutputForce, the tool's --force).
//  5. One writer at a time: an flock on the target's folder is held from before the temporary
//     is written until after the rename. A path claimed at the start of a run (claimOutput)
//     that another process wrote meanwhile is not overwritten (unless forced): the process
//     that reports success is the one whose file is in place.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace dmg::detail {

enum class OutputKind { Grid, TailCache, Npy, Png, Csv };

/// "grid file", "tail cache", ".npy array", "PNG image", "CSV file".
const char* outputKindName(OutputKind kind);

/// Process-wide: overwrite files of another kind and files changed meanwhile (--force). The
/// other rules hold regardless.
void setOutputForce(bool force);
bool outputForced();

/// Process-wide: a file this run reads, which no output may be (a path that does not exist
/// is ignored).
void addOutputInput(const std::string& path);
void clearOutputInputs();

/// Whether `head` (the first bytes of a file, at most 64 are looked at) is empty or of `kind`.
bool holdsKind(OutputKind kind, const std::string& head);
/// What the file at `path` holds, for messages: "a .npy array", "another kind of file (it
/// begins '[problem]')".
std::string describeFile(const std::string& path);

/// In every function, `what` names the file in messages ("output grid 'g.dmgc': ..."); when
/// empty, a message begins with the path ("g.npy: ...").

/// Checks every rule that can be checked before the work (not a regular file, an input, a
/// foreign file, an unwritable folder) and remembers the target's state, so that a later
/// write notices another writer. Throws std::runtime_error naming `what` and the path.
void claimOutput(const std::string& path, OutputKind kind, const std::string& what);

/// A cache path (read, and rebuilt when stale or corrupt) may hold only a file of its kind:
/// anything else there (not a regular file; unless forced, a file of another kind) is the
/// user's and refused, so that it is never "rebuilt" over. A missing path is fine.
void checkCachePath(const std::string& path, OutputKind kind, const std::string& what);

/// Writes `path` by the rule above; `write` fills the stream (its failure throws, and the
/// target is untouched).
void writeOutput(const std::string& path, OutputKind kind, const std::string& what,
                 const std::function<void(std::ostream&)>& write);

/// Several outputs of one run, all or nothing: reserve() claims each path and creates its
/// temporary before the work; the caller writes the temporaries (by path), and commit()
/// checks every target under the folders' locks before it renames any into place, so a refusal
/// changes none of them. Until then the destructor removes the temporaries.
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();
  /// The temporary to write in place of `path`.
  std::string reserve(const std::string& path, OutputKind kind, const std::string& what);
  void commit();

 private:
  struct File {
    std::string path, target, temp, what;
    OutputKind kind;
  };
  std::vector<File> files_;
};

}  // namespace dmg::detail
