#include "core/detail/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <streambuf>
#include <utility>

namespace dmg::detail {

namespace {

std::string errnoText() { return std::strerror(errno); }

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

std::string sizeText(std::uint64_t bytes) {
  constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;
  if (bytes >= kMiB && bytes % kMiB == 0) return std::to_string(bytes / kMiB) + " MiB";
  return std::to_string(bytes) + " bytes";
}

/// read(2) retried on EINTR; -1 with errno on failure.
ssize_t readSome(int fd, void* dst, std::size_t n) {
  for (;;) {
    const ssize_t got = ::read(fd, dst, n);
    if (got >= 0 || errno != EINTR) return got;
  }
}

/// A read buffer over a descriptor it does not own. Seeking drops the buffer and moves the
/// descriptor; tellg (a seek by 0 from the current position) moves nothing.
class FdBuffer : public std::streambuf {
 public:
  explicit FdBuffer(int fd) : fd_(fd) { setg(buffer_, buffer_, buffer_); }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    const ssize_t got = readSome(fd_, buffer_, sizeof buffer_);
    if (got <= 0) return traits_type::eof();  // the stream sees a short read
    setg(buffer_, buffer_, buffer_ + got);
    return traits_type::to_int_type(*gptr());
  }

  std::streamsize xsgetn(char* dst, std::streamsize n) override {
    std::streamsize done = 0;
    const std::streamsize buffered = std::min<std::streamsize>(n, egptr() - gptr());
    std::memcpy(dst, gptr(), static_cast<std::size_t>(buffered));
    gbump(static_cast<int>(buffered));
    done += buffered;
    while (done < n) {  // large reads go straight to the descriptor
      if (n - done < static_cast<std::streamsize>(sizeof buffer_)) {
        if (underflow() == traits_type::eof()) break;
        const std::streamsize take = std::min<std::streamsize>(n - done, egptr() - gptr());
        std::memcpy(dst + done, gptr(), static_cast<std::size_t>(take));
        gbump(static_cast<int>(take));
        done += take;
      } else {
        const ssize_t got = readSome(fd_, dst + done, static_cast<std::size_t>(n - done));
        if (got <= 0) break;
        done += got;
      }
    }
    return done;
  }

  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    const off_type ahead = egptr() - gptr();  // read from the descriptor, not yet by the stream
    if (dir == std::ios_base::cur && off == 0) {
      const off_t at = ::lseek(fd_, 0, SEEK_CUR);
      return at < 0 ? pos_type(off_type(-1)) : pos_type(at - ahead);
    }
    const int whence = dir == std::ios_base::beg   ? SEEK_SET
                       : dir == std::ios_base::cur ? SEEK_CUR
                                                   : SEEK_END;
    if (dir == std::ios_base::cur) off -= ahead;
    const off_t at = ::lseek(fd_, off, whence);
    if (at < 0) return pos_type(off_type(-1));
    setg(buffer_, buffer_, buffer_);
    return pos_type(at);
  }

  pos_type seekpos(pos_type pos, std::ios_base::openmode mode) override {
    return seekoff(off_type(pos), std::ios_base::beg, mode);
  }

 private:
  int fd_;
  char buffer_[1 << 16];
};

}  // namespace

struct InputFile::Streams {
  explicit Streams(int fd) : buffer(fd), in(&buffer) {}
  FdBuffer buffer;
  std::istream in;
  std::FILE* stdio = nullptr;  // over a duplicate of the descriptor
};

InputFile::InputFile(const std::string& path, const std::string& kind, std::uint64_t maxBytes)
    : path_(path), kind_(kind), maxBytes_(maxBytes) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    fail(path, "cannot open for reading: " + errnoText() + "; expected " + withArticle(kind));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const std::string reason = errnoText();
    ::close(fd_);
    fail(path, "cannot inspect: " + reason);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd_);
    fail(path, std::string("not a regular file (") + fileTypeName(st.st_mode) + "); expected " +
                   withArticle(kind));
  }
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags < 0 || ::fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    const std::string reason = errnoText();
    ::close(fd_);
    fail(path, "cannot set blocking reads: " + reason);
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
  if (maxBytes_ > 0 && size_ > maxBytes_) {
    ::close(fd_);
    fail(path, "expected " + withArticle(kind) + " of at most " + sizeText(maxBytes_) + ", got " +
                   std::to_string(size_) + " bytes");
  }
}

InputFile::~InputFile() {
  if (streams_ && streams_->stdio) std::fclose(streams_->stdio);
  if (fd_ >= 0) ::close(fd_);
}

InputFile::InputFile(InputFile&& other) noexcept
    : path_(std::move(other.path_)),
      kind_(std::move(other.kind_)),
      maxBytes_(other.maxBytes_),
      size_(other.size_),
      fd_(other.fd_),
      streams_(std::move(other.streams_)) {
  other.fd_ = -1;
}

InputFile& InputFile::operator=(InputFile&& other) noexcept {
  if (this != &other) {
    std::swap(path_, other.path_);
    std::swap(kind_, other.kind_);
    std::swap(maxBytes_, other.maxBytes_);
    std::swap(size_, other.size_);
    std::swap(fd_, other.fd_);
    std::swap(streams_, other.streams_);
  }
  return *this;  // `other` closes what was ours
}

std::size_t InputFile::read(void* dst, std::size_t n) {
  std::size_t done = 0;
  auto* out = static_cast<char*>(dst);
  while (done < n) {
    const ssize_t got = readSome(fd_, out + done, n - done);
    if (got < 0) fail(path_, "cannot read: " + errnoText());
    if (got == 0) break;
    done += static_cast<std::size_t>(got);
  }
  return done;
}

void InputFile::rewind() {
  if (::lseek(fd_, 0, SEEK_SET) != 0) fail(path_, "cannot seek: " + errnoText());
  if (streams_) streams_->in.clear(), streams_->in.seekg(0);
}

std::string InputFile::readAll() {
  rewind();
  std::string text;
  text.reserve(static_cast<std::size_t>(size_));
  char chunk[1 << 16];
  for (;;) {
    const std::size_t got = read(chunk, sizeof chunk);
    if (maxBytes_ > 0 && text.size() + got > maxBytes_)  // grew since the open
      fail(path_, "expected " + withArticle(kind_) + " of at most " + sizeText(maxBytes_));
    text.append(chunk, got);
    if (got < sizeof chunk) return text;
  }
}

std::istream& InputFile::stream() {
  if (!streams_) streams_ = std::make_unique<Streams>(fd_);
  return streams_->in;
}

std::FILE* InputFile::stdio() {
  if (!streams_) streams_ = std::make_unique<Streams>(fd_);
  if (!streams_->stdio) {
    const int copy = ::fcntl(fd_, F_DUPFD_CLOEXEC, 0);
    if (copy < 0) fail(path_, "cannot duplicate the descriptor: " + errnoText());
    streams_->stdio = ::fdopen(copy, "rb");
    if (!streams_->stdio) {
      const std::string reason = errnoText();
      ::close(copy);
      fail(path_, "cannot open a stdio stream: " + reason);
    }
  }
  return streams_->stdio;
}

bool stripUtf8Bom(std::string& text) {
  if (text.compare(0, 3, "\xEF\xBB\xBF") != 0) return false;
  text.erase(0, 3);
  return true;
}

std::string readWholeFile(const std::string& path, std::uint64_t maxBytes, const std::string& kind,
                          bool stripBom) {
  InputFile file(path, kind, maxBytes);
  std::string text = file.readAll();
  if (stripBom) stripUtf8Bom(text);
  return text;
}

const char* fileTypeName(unsigned mode) {
  const mode_t m = static_cast<mode_t>(mode);
  return S_ISDIR(m)    ? "a directory"
         : S_ISCHR(m)  ? "a character device"
         : S_ISBLK(m)  ? "a block device"
         : S_ISFIFO(m) ? "a FIFO"
         : S_ISSOCK(m) ? "a socket"
                       : "not a file";
}

std::string withArticle(const std::string& kind) {
  const bool vowel = !kind.empty() && std::strchr("aeiouAEIOU", kind[0]) != nullptr;
  return (vowel ? "an " : "a ") + kind;
}

}  // namespace dmg::detail
