// The output rule (output_file.hpp): unique temporaries, fsync and rename, under a folder lock.
#include "core/detail/output_file.hpp"

#include "core/detail/input_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>

namespace dmg::detail {
namespace {

struct Identity {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  off_t size = 0;
  long long mtimeNs = 0;
  bool operator==(const Identity& o) const {
    return exists == o.exists &&
           (!exists || (dev == o.dev && ino == o.ino && size == o.size && mtimeNs == o.mtimeNs));
  }
};

struct Policy {
  std::mutex mutex;
  bool force = false;
  std::vector<std::pair<dev_t, ino_t>> inputs;
  std::map<std::string, Identity> claims;  // by resolved target path
};

Policy& policy() {
  static Policy p;
  return p;
}

// The policy's --force and inputs as they are now (commands set them before writing).
struct PolicyView {
  bool force;
  std::vector<std::pair<dev_t, ino_t>> inputs;
};
PolicyView policyView() {
  Policy& p = policy();
  std::lock_guard<std::mutex> lock(p.mutex);
  return {p.force, p.inputs};
}

[[noreturn]] void fail(const std::string& what, const std::string& path, const std::string& why) {
  // "grid file 'g.dmgc': why", or without a name "g.npy: why" (the style of the .npy and PNG code)
  throw std::runtime_error(what.empty() ? path + ": " + why : what + " '" + path + "': " + why);
}

std::string errnoText() { return std::strerror(errno); }

Identity identityOf(const std::string& target) {
  struct stat st {};
  Identity id;
  if (::stat(target.c_str(), &st) != 0) return id;
  id.exists = true;
  id.dev = st.st_dev;
  id.ino = st.st_ino;
  id.size = st.st_size;
  id.mtimeNs = static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  return id;
}

std::string folderOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

/// The path a write lands on: symlinks followed (a dangling one to the file it names).
std::string resolveTarget(const std::string& what, const std::string& path) {
  std::string p = path;
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    if (hops == 40) fail(what, path, "too many levels of symbolic links");
    std::vector<char> buffer(static_cast<std::size_t>(st.st_size > 0 ? st.st_size : 4096) + 1);
    const ssize_t n = ::readlink(p.c_str(), buffer.data(), buffer.size() - 1);
    if (n < 0) fail(what, path, "cannot read the symbolic link: " + errnoText());
    const std::string link(buffer.data(), static_cast<std::size_t>(n));
    p = !link.empty() && link[0] == '/' ? link : folderOf(p) + "/" + link;
  }
}

std::string headOf(const std::string& target) {
  const int fd = ::open(target.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return {};
  char buffer[64];
  const ssize_t n = ::read(fd, buffer, sizeof buffer);
  ::close(fd);
  return n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : std::string();
}

/// A prefix of `magic` (a file cut short while it was written is still ours) or starting with it.
bool startsWith(const std::string& head, const char* magic, std::size_t size) {
  const std::size_t n = std::min(head.size(), size);
  return std::memcmp(head.data(), magic, n) == 0;
}

std::string firstLine(const std::string& head) {
  return head.substr(0, head.find_first_of("\r\n"));
}

/// The rules that hold before and again under the lock; `head` of an existing regular file.
void checkTarget(const std::string& path, const std::string& target, OutputKind kind,
                 const std::string& what, bool force,
                 const std::vector<std::pair<dev_t, ino_t>>& inputs) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      fail(what, path,
           std::string("not a regular file (") + fileTypeName(st.st_mode) +
               "); dmg writes only regular files");
    for (const auto& in : inputs)
      if (in.first == st.st_dev && in.second == st.st_ino)
        fail(what, path, "the same file as an input of this command; refusing to overwrite it");
    if (!force && !holdsKind(kind, headOf(target)))
      fail(what, path,
           "holds " + describeFile(target) + ", not a " + outputKindName(kind) +
               "; refusing to overwrite it (--force replaces it)");
  } else if (errno != ENOENT) {
    fail(what, path, "cannot inspect: " + errnoText());
  }
}

/// A new, empty temporary beside `target`, opened O_CREAT|O_EXCL; its mode that of the target.
std::string createTemporary(const std::string& target, const std::string& what,
                            const std::string& path) {
  static const char letters[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::random_device device;
  std::mt19937_64 random(device() ^ (static_cast<std::uint64_t>(::getpid()) << 32));
  struct stat old {};
  const bool exists = ::stat(target.c_str(), &old) == 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string temp = target + ".part-";
    for (int i = 0; i < 10; ++i) temp += letters[random() % (sizeof letters - 1)];
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      fail(what, path,
           "cannot open for writing (cannot create '" + temp + "': " + errnoText() +
               "); it cannot be written: does its folder exist, may it be written?");
    }
    if (exists) (void)::fchmod(fd, old.st_mode & 07777);
    ::close(fd);
    return temp;
  }
  fail(what, path, "cannot find a free temporary name beside it");
}

/// flock on a folder, released by the destructor; what it locks out is another dmg writing
/// into the same folder, for the short time from the temporary's creation to the rename.
class FolderLock {
 public:
  FolderLock(const std::string& folder, const std::string& what, const std::string& path)
      : fd_(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0)
      fail(what, path,
           "cannot open for writing (cannot create a temporary in its folder '" + folder +
               "': " + errnoText() + "); does its folder exist?");
    // A file system without flock on folders (some network mounts: ENOLCK, EBADF) writes
    // unlocked; the claim (claimOutput) still notices another writer there.
    while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
    }
  }
  ~FolderLock() {
    if (fd_ >= 0) {
      (void)::fsync(fd_);  // the renames in it
      ::flock(fd_, LOCK_UN);
      ::close(fd_);
    }
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_;
};

/// Flushes the temporary's data to the disk.
void syncFile(const std::string& temp, const std::string& what, const std::string& path) {
  const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string why = errnoText();
    if (fd >= 0) ::close(fd);
    fail(what, path, "write failed (disk full or I/O error?): " + why);
  }
  ::close(fd);
}

/// Under the folder's lock: the rules again, the claim, then the rename.
/// Rules 2–5 at the moment of writing, under the folder's lock (rule 5: the claim made when the
/// run started still describes the target).
void checkReplace(const std::string& path, const std::string& target, OutputKind kind,
                  const std::string& what) {
  Policy& p = policy();
  bool force;
  std::vector<std::pair<dev_t, ino_t>> inputs;
  Identity claimed;
  bool hasClaim = false;
  {
    std::lock_guard<std::mutex> lock(p.mutex);
    force = p.force;
    inputs = p.inputs;
    const auto it = p.claims.find(target);
    if (it != p.claims.end()) claimed = it->second, hasClaim = true;
  }
  checkTarget(path, target, kind, what, force, inputs);
  if (hasClaim && !force && !(identityOf(target) == claimed))
    fail(what, path,
         "was written by another process while this one ran; refusing to overwrite it (--force "
         "replaces it)");
}

/// The rename, after checkReplace; a claimed target is then ours (a second write by this run
/// is fine).
void renameInto(const std::string& path, const std::string& target, const std::string& temp,
                const std::string& what) {
  if (::rename(temp.c_str(), target.c_str()) != 0)
    fail(what, path, "cannot rename '" + temp + "' onto it: " + errnoText());
  Policy& p = policy();
  std::lock_guard<std::mutex> lock(p.mutex);
  if (const auto it = p.claims.find(target); it != p.claims.end()) it->second = identityOf(target);
}

void replace(const std::string& path, const std::string& target, const std::string& temp,
             OutputKind kind, const std::string& what) {
  checkReplace(path, target, kind, what);
  renameInto(path, target, temp, what);
}

}  // namespace

const char* outputKindName(OutputKind kind) {
  switch (kind) {
    case OutputKind::Grid: return "grid file";
    case OutputKind::TailCache: return "tail cache";
    case OutputKind::Npy: return ".npy array";
    case OutputKind::Png: return "PNG image";
    case OutputKind::Csv: return "CSV file written by dmg";
  }
  return "file";
}

void setOutputForce(bool force) {
  std::lock_guard<std::mutex> lock(policy().mutex);
  policy().force = force;
}

bool outputForced() {
  std::lock_guard<std::mutex> lock(policy().mutex);
  return policy().force;
}

void addOutputInput(const std::string& path) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return;
  std::lock_guard<std::mutex> lock(policy().mutex);
  policy().inputs.emplace_back(st.st_dev, st.st_ino);
}

void clearOutputInputs() {
  std::lock_guard<std::mutex> lock(policy().mutex);
  policy().inputs.clear();
  policy().claims.clear();
}

bool holdsKind(OutputKind kind, const std::string& head) {
  if (head.empty()) return true;  // nothing to lose
  switch (kind) {
    case OutputKind::Grid: return startsWith(head, "DMGCSPACE\0\0\0\0\0\0", 16);
    case OutputKind::TailCache: return startsWith(head, "DMGTAILS\0\0\0\0\0\0\0", 16);
    case OutputKind::Npy: return startsWith(head, "\x93NUMPY", 6);
    case OutputKind::Png: return startsWith(head, "\x89PNG\r\n\x1a\n", 8);
    case OutputKind::Csv: {  // the headers of the CSV files dmg writes
      const std::string line = firstLine(head);
      return line == "x,y,theta,overlap,class" || line == "x,y,theta,valid,source";
    }
  }
  return false;
}

std::string describeFile(const std::string& path) {
  const std::string head = headOf(path);
  if (head.empty()) return "an empty file";
  for (OutputKind k :
       {OutputKind::Grid, OutputKind::TailCache, OutputKind::Npy, OutputKind::Png, OutputKind::Csv})
    if (holdsKind(k, head)) return std::string("a ") + outputKindName(k);
  std::string shown;
  for (char c : firstLine(head).substr(0, 32)) shown += (c >= 32 && c < 127) ? c : '?';
  return "another kind of file (it begins '" + shown + "')";
}

void checkCachePath(const std::string& path, OutputKind kind, const std::string& what) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return;
  if (!S_ISREG(st.st_mode))
    fail(what, path,
         std::string("not a regular file (") + fileTypeName(st.st_mode) +
             "); choose another cache path");
  if (!outputForced() && !holdsKind(kind, headOf(path)))
    fail(what, path,
         "holds " + describeFile(path) + ", not a " + outputKindName(kind) +
             "; refusing to replace it (choose another cache path, or --force)");
}

void claimOutput(const std::string& path, OutputKind kind, const std::string& what) {
  if (path.empty()) fail(what, path, "empty path");
  const std::string target = resolveTarget(what, path);
  const PolicyView view = policyView();
  checkTarget(path, target, kind, what, view.force, view.inputs);
  const Identity now = identityOf(target);
  Policy& p = policy();
  ::unlink(createTemporary(target, what, path).c_str());  // the folder may be written
  std::lock_guard<std::mutex> lock(p.mutex);
  p.claims.emplace(target, now);
}

void writeOutput(const std::string& path, OutputKind kind, const std::string& what,
                 const std::function<void(std::ostream&)>& write) {
  if (path.empty()) fail(what, path, "empty path");
  const std::string target = resolveTarget(what, path);
  {
    const PolicyView view = policyView();
    checkTarget(path, target, kind, what, view.force, view.inputs);  // before the work of writing
  }
  FolderLock lock(folderOf(target), what, path);
  const std::string temp = createTemporary(target, what, path);
  try {
    {
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out) fail(what, path, "cannot open '" + temp + "'");
      write(out);
      out.flush();
      if (!out) fail(what, path, "write failed (disk full or I/O error?)");
      out.close();
      if (!out) fail(what, path, "write failed (disk full or I/O error?)");
    }
    syncFile(temp, what, path);
    replace(path, target, temp, kind, what);
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
}

OutputFiles::~OutputFiles() {
  for (const File& f : files_) ::unlink(f.temp.c_str());
}

std::string OutputFiles::reserve(const std::string& path, OutputKind kind,
                                 const std::string& what) {
  claimOutput(path, kind, what);
  const std::string target = resolveTarget(what, path);
  files_.push_back({path, target, createTemporary(target, what, path), what, kind});
  return files_.back().temp;
}

void OutputFiles::commit() {
  // One lock per folder (two flocks of one folder by one process would wait on each other).
  std::vector<std::unique_ptr<FolderLock>> locks;
  std::vector<std::pair<dev_t, ino_t>> locked;
  for (const File& f : files_) {
    const std::string folder = folderOf(f.target);
    struct stat st {};
    if (::stat(folder.c_str(), &st) != 0) fail(f.what, f.path, "its folder is gone");
    bool have = false;
    for (const auto& l : locked) have |= l.first == st.st_dev && l.second == st.st_ino;
    if (have) continue;
    locked.emplace_back(st.st_dev, st.st_ino);
    locks.push_back(std::make_unique<FolderLock>(folder, f.what, f.path));
  }
  for (const File& f : files_) syncFile(f.temp, f.what, f.path);
  // Every file is checked before any is renamed, so a refusal (another writer, a file that
  // became foreign) leaves all targets as they were. Only a rename failing after others (an
  // I/O error: the temporaries sit in the targets' own folders) can leave some renamed.
  for (const File& f : files_) checkReplace(f.path, f.target, f.kind, f.what);
  for (const File& f : files_) renameInto(f.path, f.target, f.temp, f.what);
  files_.clear();
}

}  // namespace dmg::detail
