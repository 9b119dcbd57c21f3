// Writing files all or nothing (private header): into temporaries beside them, then renamed
// onto their paths, so a reader never sees half a file and a failed write leaves nothing behind.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dmg::detail {

/// `what` names the kind of file in messages ("grid file", "tail cache").
inline void writeFileAtomically(const std::string& path, const std::string& what,
                                const std::function<void(std::ostream&)>& write) {
  const std::string temp = path + ".part";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(what + " '" + path + "': cannot create '" + temp + "'");
    write(out);
    out.flush();
    if (!out) {
      out.close();
      std::remove(temp.c_str());
      throw std::runtime_error(what + " '" + path + "': write failed (disk full?)");
    }
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    std::remove(temp.c_str());
    throw std::runtime_error(what + " '" + path + "': cannot rename '" + temp + "' onto it");
  }
}

/// Several outputs of one run, all or nothing: each path is reserved (its temporary created)
/// before the work, so an unwritable path fails at once rather than after it; the caller
/// writes the temporaries, and commit() renames them into place. Until then the destructor
/// removes them, so a failing run leaves no file behind. The temporaries carry the process
/// id, since they live for the whole run and two runs may aim at one output.
class AtomicFiles {
 public:
  AtomicFiles() = default;
  AtomicFiles(const AtomicFiles&) = delete;
  AtomicFiles& operator=(const AtomicFiles&) = delete;
  ~AtomicFiles() {
    for (const File& f : files_) std::remove(f.temp.c_str());
  }
  /// The temporary to write in place of `path`.
  std::string reserve(const std::string& path) {
    const std::string temp = path + ".part" + std::to_string(::getpid());
    if (!std::ofstream(temp, std::ios::binary)) throw std::runtime_error(path + ": cannot open for writing");
    files_.push_back({path, temp});
    return temp;
  }
  void commit() {
    for (const File& f : files_) {
      std::error_code ec;
      std::filesystem::rename(f.temp, f.path, ec);
      if (ec) throw std::runtime_error(f.path + ": cannot write: " + ec.message());
    }
    files_.clear();
  }

 private:
  struct File {
    std::string path, temp;
  };
  std::vector<File> files_;
};

/// Fails before long work when `path` cannot be created (no folder, no permission), naming it
/// as `what`; leaves nothing behind.
inline void checkWritable(const std::string& path, const std::string& what) {
  if (!std::ofstream(path + ".probe", std::ios::binary | std::ios::trunc))
    throw std::runtime_error(what + " '" + path + "': cannot be written (does its folder exist?)");
  std::remove((path + ".probe").c_str());
}

}  // namespace dmg::detail
