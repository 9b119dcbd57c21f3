// libFuzzer harness: the output rule (src/core/detail/output_file.hpp), the one way dmg writes
// files. The input is a small script: each step of 4 bytes puts a random thing at the output
// path in a fresh folder (nothing, a file of ours, a foreign file, symlinks to a file, a
// folder or nothing, a FIFO, a device, a socket, a folder, an input or a link to one), then
// writes the path by one of the rule's entry points with a random --force, kind and length,
// and checks what output_file.hpp promises:
//  * a folder, FIFO, device or socket at the path (or behind its symlinks) is never replaced,
//    and an input is never written or truncated, force or not;
//  * without force, a non-empty file of another kind is never replaced, and a claimed path
//    that another process replaced meanwhile is not overwritten;
//  * a refused or failed write leaves the target as it was (same file, same bytes);
//  * after a success the target, behind its symlinks (which stay links), holds exactly the
//    bytes written, and every write the rule allows succeeds;
//  * several outputs of one run (OutputFiles) are all or nothing: when one is refused at the
//    commit, the others are left as they were;
//  * no `.part-` temporary is left behind, whatever happened.
// A broken promise aborts (libFuzzer records the script); `fuzz_output_rule FILE` with
// DMG_FUZZ_VERBOSE=1 prints each step.
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "core/detail/output_file.hpp"
#include "fuzz_support.hpp"

namespace {

namespace fs = std::filesystem;
using dmg::detail::OutputKind;

enum Setup {
  Absent,
  Own,
  Empty,
  Foreign,
  OtherKind,
  LinkToOwn,
  LinkToForeign,
  LinkToFolder,
  Dangling,
  Fifo,
  Folder,
  Input,
  LinkToInput,
  HardLinkToInput,
  LinkToFifo,
  LinkLoop,
  Device,
  LinkChain,
  Socket,
  kSetups
};
const char* const kSetupNames[] = {"absent",
                                   "own file",
                                   "empty file",
                                   "foreign file",
                                   "file of another kind",
                                   "symlink to own file",
                                   "symlink to foreign file",
                                   "symlink to folder",
                                   "dangling symlink",
                                   "FIFO",
                                   "folder",
                                   "input",
                                   "symlink to input",
                                   "hard link to input",
                                   "symlink to FIFO",
                                   "symlink loop",
                                   "device",
                                   "symlink to symlink to own file",
                                   "socket"};

enum Mode {
  Write,
  ClaimThenWrite,
  Reserve,
  ClaimThenReplaced,
  ThrowingWrite,
  ClaimThenRewritten,
  ReserveTwo,
  kModes
};
const char* const kModeNames[] = {
    "writeOutput",
    "claimOutput + writeOutput",
    "OutputFiles reserve + commit",
    "claimOutput, another writer, writeOutput",
    "writeOutput whose writer throws",
    "claimOutput, another writer in place, writeOutput",
    "OutputFiles of the path and a second file another writer replaces"};

constexpr OutputKind kKinds[] = {OutputKind::Grid, OutputKind::TailCache, OutputKind::Npy,
                                 OutputKind::Png, OutputKind::Csv};

/// The bytes a file of `kind` begins with (what holdsKind looks for).
std::string magicOf(OutputKind kind) {
  switch (kind) {
    case OutputKind::Grid: return std::string("DMGCSPACE\0\0\0\0\0\0\0", 16);
    case OutputKind::TailCache: return std::string("DMGTAILS\0\0\0\0\0\0\0\0", 16);
    case OutputKind::Npy: return "\x93NUMPY\x01\x00";
    case OutputKind::Png: return "\x89PNG\r\n\x1a\n";
    case OutputKind::Csv: return "x,y,theta,valid,source\n";
  }
  return {};
}

[[noreturn]] void broken(const std::string& step, const std::string& what) {
  std::fprintf(stderr, "fuzz harness: accepted input breaks a promise: %s (%s)\n", what.c_str(),
               step.c_str());
  std::abort();
}

bool verbose() {
  static const bool v = std::getenv("DMG_FUZZ_VERBOSE") != nullptr;
  return v;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  if (!out) dmg::fuzz::ScratchDir::die("cannot write " + path);
}

/// What is at a path, following symlinks; the bytes only of a regular file.
struct State {
  bool exists = false;
  mode_t type = 0;  // S_IFMT bits of the file behind the links
  ino_t ino = 0;
  std::string bytes;
  bool operator==(const State& o) const {
    return exists == o.exists && type == o.type && ino == o.ino && bytes == o.bytes;
  }
};

State stateOf(const std::string& path) {
  State s;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return s;
  s.exists = true;
  s.type = st.st_mode & S_IFMT;
  s.ino = st.st_ino;
  if (S_ISREG(st.st_mode)) s.bytes = readFile(path);
  return s;
}

mode_t linkType(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 ? (st.st_mode & S_IFMT) : 0;
}

/// Every `.part-` temporary under `dir`.
std::string temporariesUnder(const std::string& dir) {
  std::string found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->path().filename().string().find(".part-") != std::string::npos)
      found += it->path().string() + " ";
  return found;
}

/// The file a path names behind its symlinks (the harness's own links end within 8 hops).
std::string behindLinks(std::string p) {
  for (int hop = 0; hop < 8 && linkType(p) == S_IFLNK; ++hop) {
    const fs::path link = fs::read_symlink(p);
    p = link.is_absolute() ? link.string() : (fs::path(p).parent_path() / link).string();
  }
  return p;
}

bool makeSocket(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof addr.sun_path) return ::close(fd), false;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return ok;
}

/// One step: the thing at the path, the write, the checks.
void step(const std::string& base, int index, std::uint8_t setupByte, std::uint8_t modeByte,
          std::uint8_t lengthByte, std::uint8_t fillByte) {
  const auto setup = static_cast<Setup>(setupByte % kSetups);
  const auto mode = static_cast<Mode>(modeByte % kModes);
  const OutputKind kind = kKinds[(modeByte / kModes) % 5];
  const bool force = (modeByte / (kModes * 5)) % 2 == 1;
  const bool relative = (modeByte / (kModes * 10)) % 2 == 1;  // relative to the current folder
  const std::string name = "case" + std::to_string(index);
  const std::string dir = base + "/" + name, sub = dir + "/sub";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(sub);
  // A relative path goes from the current folder (libFuzzer's paths are relative to it: the
  // harness does not change it).
  const std::string path =
      (relative ? fs::relative(dir, fs::current_path()).string() : dir) + "/out";
  const std::string abs = dir + "/out";
  const std::string what = std::string(kSetupNames[setup]) + ", " + kModeNames[mode] + ", " +
                           dmg::detail::outputKindName(kind) + (force ? ", forced" : "") +
                           (relative ? ", relative" : "");
  if (verbose()) std::fprintf(stderr, "step %d: %s\n", index, what.c_str());

  dmg::detail::clearOutputInputs();
  dmg::detail::setOutputForce(force);
  const std::string own = magicOf(kind) + "old contents of ours";
  const std::string foreign = "[problem]\nrobot = r.yaml\n";
  const std::string other = magicOf(kKinds[(static_cast<int>(kind) + 1) % 5]) + "another kind";
  const std::string inputPath = sub + "/input";
  bool special = false, isInput = false;  // what the rule must refuse, force or not
  bool ours = true;                       // a file it may replace without force
  switch (setup) {
    case Absent: break;
    case Own: writeFile(abs, own); break;
    case Empty: writeFile(abs, ""); break;
    case Foreign: writeFile(abs, foreign), ours = false; break;
    case OtherKind: writeFile(abs, other), ours = false; break;
    case LinkToOwn: writeFile(sub + "/real", own), fs::create_symlink("sub/real", abs); break;
    case LinkToForeign:
      writeFile(sub + "/real", foreign), fs::create_symlink(sub + "/real", abs), ours = false;
      break;
    case LinkToFolder: fs::create_symlink("sub", abs), special = true; break;
    case Dangling: fs::create_symlink("sub/new", abs); break;
    case Fifo:
      special = ::mkfifo(abs.c_str(), 0644) == 0 || (broken(what, "mkfifo failed"), false);
      break;
    case Folder: fs::create_directory(abs), special = true; break;
    case Input:
      writeFile(abs, own);
      dmg::detail::addOutputInput(abs);
      isInput = true;
      break;
    case LinkToInput:
    case HardLinkToInput:
      writeFile(inputPath, own);
      dmg::detail::addOutputInput(inputPath);
      if (setup == LinkToInput)
        fs::create_symlink("sub/input", abs);
      else
        fs::create_hard_link(inputPath, abs);
      isInput = true;
      break;
    case LinkToFifo:
      if (::mkfifo((sub + "/fifo").c_str(), 0644) != 0) broken(what, "mkfifo failed");
      fs::create_symlink("sub/fifo", abs);
      special = true;
      break;
    case LinkLoop:
      fs::create_symlink("loop", abs), fs::create_symlink("out", dir + "/loop"), special = true;
      break;
    case Device:  // the null device (a root harness can make one); else a FIFO stands in
      special = ::mknod(abs.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0 ||
                ::mkfifo(abs.c_str(), 0644) == 0;
      if (!special) broken(what, "neither mknod nor mkfifo worked");
      break;
    case LinkChain:
      writeFile(sub + "/real", own), fs::create_symlink("real", sub + "/link"),
          fs::create_symlink("sub/link", abs);
      break;
    case Socket:
      special = makeSocket(abs);  // a path too long for a socket: nothing there
      break;
    case kSetups: break;
  }
  const State before = stateOf(abs);
  const mode_t linkBefore = linkType(abs);
  const std::string inputBefore =
      isInput ? (setup == Input ? before.bytes : readFile(inputPath)) : "";
  // Who is behind the path: a foreign file is "ours" when it is empty.
  if (before.exists && before.type == S_IFREG && before.bytes.empty()) ours = true;

  std::string content = magicOf(kind);
  for (int i = 0; i < lengthByte; ++i) content += static_cast<char>(fillByte + 31 * i);
  std::string replacedBy = magicOf(kind) + "written by another process meanwhile";

  bool ok = true, replaced = false;
  std::string why;
  try {
    const auto writer = [&](std::ostream& out) {
      if (mode == ThrowingWrite) {
        out << content.substr(0, content.size() / 2);
        throw std::runtime_error("the writer failed half-way");
      }
      out << content;
    };
    switch (mode) {
      case Write:
      case ThrowingWrite: dmg::detail::writeOutput(path, kind, "", writer); break;
      case ClaimThenWrite:
        dmg::detail::claimOutput(path, kind, "");
        dmg::detail::writeOutput(path, kind, "", writer);
        break;
      case ClaimThenReplaced: {
        dmg::detail::claimOutput(path, kind, "");
        // Another dmg process writes the same path the way the rule does: a new file renamed
        // over the target (behind the path's symlinks).
        const std::string target = behindLinks(abs);
        writeFile(target + ".other", replacedBy);
        fs::rename(target + ".other", target);
        replaced = true;
        dmg::detail::writeOutput(path, kind, "", writer);
        break;
      }
      case ClaimThenRewritten: {
        dmg::detail::claimOutput(path, kind, "");
        // A writer that does not follow the rule: the same file (inode) rewritten in place; of
        // the same length when it held as many bytes, or else created.
        const std::string target = behindLinks(abs);
        const std::string old = readFile(target);
        std::string bytes = magicOf(kind) + "rewritten in place by another process";
        if (old.size() >= magicOf(kind).size())
          bytes = magicOf(kind) + std::string(old.size() - magicOf(kind).size(), 'r');
        std::fstream f(target, std::ios::in | std::ios::out | std::ios::binary);
        if (f)
          f << bytes;
        else
          writeFile(target, bytes);
        f.close();
        replacedBy = bytes;
        replaced = true;
        dmg::detail::writeOutput(path, kind, "", writer);
        break;
      }
      case ReserveTwo: {
        // All or nothing: the second output is claimed, then replaced by another process; a
        // commit that refuses it must leave the first as it was too.
        const std::string second = dir + "/second";
        writeFile(second, magicOf(kind) + "second, before");
        dmg::detail::OutputFiles files;
        writeFile(files.reserve(path, kind, ""), content);
        writeFile(files.reserve(second, kind, ""), magicOf(kind) + "second, ours");
        writeFile(second + ".other", magicOf(kind) + "second, the other writer's");
        fs::rename(second + ".other", second);
        files.commit();
        break;
      }
      case Reserve: {
        dmg::detail::OutputFiles files;
        const std::string temp = files.reserve(path, kind, "");
        writeFile(temp, content);
        files.commit();
        break;
      }
      case kModes: break;
    }
  } catch (const std::exception& e) {
    ok = false;
    why = e.what();
  }
  if (verbose()) std::fprintf(stderr, "  %s%s\n", ok ? "written" : "refused: ", why.c_str());

  const State after = stateOf(abs);
  const std::string left = temporariesUnder(dir);
  if (!left.empty()) broken(what, "a temporary is left behind: " + left);
  if (isInput) {
    const std::string inputAfter = setup == Input ? after.bytes : readFile(inputPath);
    if (inputAfter != inputBefore) broken(what, "an input was changed");
  }
  if (special && ok)
    broken(what, "a folder, FIFO, device, socket or symlink loop was written over");
  if (isInput && ok) broken(what, "an input was written over");
  if (!force && !ours && ok) broken(what, "a file of another kind was replaced without force");
  if ((mode == ClaimThenReplaced || mode == ClaimThenRewritten || mode == ReserveTwo) && !force &&
      ok && !special && !isInput)
    broken(what,
           "a claimed path that another process wrote meanwhile was overwritten without force");
  if (mode == ThrowingWrite && ok) broken(what, "a write whose writer threw reported success");
  if (ok) {
    if (!after.exists || after.type != S_IFREG)
      broken(what, "after a success the target is not a regular file");
    if (after.bytes != content)
      broken(what, "after a success the target does not hold exactly the bytes written");
  } else if (!replaced) {
    if (!(after == before) && mode == ReserveTwo)
      broken(what,
             "OutputFiles::commit is not all or nothing: the first output was replaced though the "
             "second was refused (" +
                 why + ")");
    if (!(after == before))
      broken(what, "a refused or failed write changed the target (" + why + ")");
  } else if (after.bytes != replacedBy) {
    broken(what, "a refused write changed the file the other process wrote (" + why + ")");
  }
  if (linkType(abs) != linkBefore && !(linkBefore == 0 && (ok || replaced)))
    broken(what, "the thing at the path changed its type (a symlink must stay a symlink)");
  // Every write the rule allows goes through: a refusal of one is a broken promise too.
  const bool allowed =
      !special && !isInput && (force || ours) && mode != ThrowingWrite &&
      !((mode == ClaimThenReplaced || mode == ClaimThenRewritten || mode == ReserveTwo) &&
        !force) &&
      setup != Socket;
  if (allowed && !ok) broken(what, "an allowed write was refused: " + why);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string base = dmg::fuzz::ScratchDir::get().path();
  // At most 8 steps of 4 bytes: setup, mode/kind/force/relative, length, fill.
  for (std::size_t i = 0; i + 4 <= size && i < 32; i += 4)
    step(base, static_cast<int>(i / 4), data[i], data[i + 1], data[i + 2], data[i + 3]);
  dmg::detail::setOutputForce(false);
  dmg::detail::clearOutputInputs();
  return 0;
}
