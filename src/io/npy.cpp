// NumPy .npy reader and writer (format spec: numpy.lib.format). Every error names the file
// and what was expected; sizes read from the header are checked against the file size
// before anything is allocated, so a hostile header cannot make us allocate without bound.
#include "dmg/io/npy.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "core/detail/input_file.hpp"
#include "core/detail/output_file.hpp"

namespace dmg {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

std::string shapeString(const std::vector<std::size_t>& shape) {
  // Python's tuple repr, which is also what numpy writes: (), (5,), (2, 3).
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(shape[i]);
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// a·b, or false when it does not fit in size_t.
bool mulChecked(std::size_t a, std::size_t b, std::size_t& out) {
  if (b != 0 && a > std::numeric_limits<std::size_t>::max() / b) return false;
  out = a * b;
  return true;
}

// ---- header dictionary -------------------------------------------------------------------

struct Header {
  std::string descr;
  bool fortranOrder = false;
  std::vector<std::size_t> shape;
};

/// Parses the subset of Python literal syntax numpy writes in a header:
/// {'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), } with keys in any order.
class HeaderParser {
 public:
  HeaderParser(const std::string& path, const std::string& text) : path_(path), s_(text) {}

  Header parse() {
    Header h;
    bool seenDescr = false, seenOrder = false, seenShape = false;
    expect('{');
    while (true) {
      skipSpace();
      if (peek() == '}') break;
      const std::string key = parseString();
      expect(':');
      if (key == "descr") {
        if (seenDescr) error("expected each key once, 'descr' repeats");
        skipSpace();
        if (peek() != '\'' && peek() != '"')
          error("expected dtype '<f4' or '<f8', got a structured or non-string 'descr'");
        h.descr = parseString();
        seenDescr = true;
      } else if (key == "fortran_order") {
        if (seenOrder) error("expected each key once, 'fortran_order' repeats");
        h.fortranOrder = parseBool();
        seenOrder = true;
      } else if (key == "shape") {
        if (seenShape) error("expected each key once, 'shape' repeats");
        h.shape = parseShape();
        seenShape = true;
      } else {
        error("expected keys 'descr', 'fortran_order' and 'shape', got '" + key + "'");
      }
      skipSpace();
      if (peek() == ',') {
        ++pos_;
      } else if (peek() != '}') {
        error("expected ',' or '}' in the header dictionary");
      }
    }
    ++pos_;  // '}'
    skipSpace();
    if (pos_ != s_.size()) error("expected only padding after the header dictionary");
    if (!seenDescr) error("expected key 'descr' in the header");
    if (!seenOrder) error("expected key 'fortran_order' in the header");
    if (!seenShape) error("expected key 'shape' in the header");
    return h;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    // Quote the header without its padding, cut short: it may be long or binary junk.
    const std::size_t end = s_.find_last_not_of(" \n");
    const std::string shown =
        s_.substr(0, end == std::string::npos ? 0 : std::min(end + 1, std::size_t{200}));
    fail(path_, what + " (header: " + shown + ")");
  }
  char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void skipSpace() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  void expect(char c) {
    skipSpace();
    if (peek() != c) error(std::string("header does not parse: expected '") + c + "'");
    ++pos_;
  }
  std::string parseString() {
    skipSpace();
    const char quote = peek();
    if (quote != '\'' && quote != '"') error("header does not parse: expected a quoted key");
    const std::size_t end = s_.find(quote, pos_ + 1);
    if (end == std::string::npos) error("header does not parse: unterminated string");
    std::string out = s_.substr(pos_ + 1, end - pos_ - 1);
    pos_ = end + 1;
    return out;
  }
  bool parseBool() {
    skipSpace();
    for (const bool value : {false, true}) {
      const char* word = value ? "True" : "False";
      if (s_.compare(pos_, std::strlen(word), word) == 0) {
        pos_ += std::strlen(word);
        return value;
      }
    }
    error("expected fortran_order True or False");
  }
  std::size_t parseInt() {
    skipSpace();
    if (!std::isdigit(static_cast<unsigned char>(peek())))
      error("expected 'shape' to be a tuple of non-negative integers");
    std::size_t v = 0;
    while (std::isdigit(static_cast<unsigned char>(peek()))) {
      const std::size_t digit = static_cast<std::size_t>(s_[pos_++] - '0');
      if (!mulChecked(v, 10, v) || v > std::numeric_limits<std::size_t>::max() - digit)
        error("expected 'shape' dimensions that fit in 64 bits");
      v += digit;
    }
    if (peek() == 'L') ++pos_;  // Python 2 era files wrote long integers as 3L
    return v;
  }
  std::vector<std::size_t> parseShape() {
    expect('(');
    std::vector<std::size_t> shape;
    skipSpace();
    if (peek() == ')') {  // ()
      ++pos_;
      return shape;
    }
    while (true) {
      shape.push_back(parseInt());
      skipSpace();
      if (peek() == ')') {
        // (5) is an int in Python, not a tuple; numpy always writes (5,).
        if (shape.size() == 1) error("expected 'shape' to be a tuple, got (n) without a comma");
        ++pos_;
        return shape;
      }
      if (peek() != ',') error("expected 'shape' to be a tuple of non-negative integers");
      ++pos_;
      skipSpace();
      if (peek() == ')') {  // trailing comma: (5,) or (2, 3,)
        ++pos_;
        return shape;
      }
    }
  }

  const std::string& path_;
  const std::string& s_;
  std::size_t pos_ = 0;
};

// ---- little-endian element encoding, independent of the host's byte order ---------------

template <class Bits>
Bits loadLittle(const unsigned char* p) {
  Bits v = 0;
  for (std::size_t b = 0; b < sizeof(Bits); ++b) v |= static_cast<Bits>(p[b]) << (8 * b);
  return v;
}

template <class Bits>
void storeLittle(Bits v, unsigned char* p) {
  for (std::size_t b = 0; b < sizeof(Bits); ++b) p[b] = static_cast<unsigned char>(v >> (8 * b));
}

template <class T>
using BitsOf = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;

template <class T>
void decode(const std::vector<unsigned char>& bytes, std::vector<double>& out) {
  out.resize(bytes.size() / sizeof(T));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const BitsOf<T> bits = loadLittle<BitsOf<T>>(bytes.data() + i * sizeof(T));
    T v;
    std::memcpy(&v, &bits, sizeof v);
    out[i] = v;
  }
}

}  // namespace

NpyArray readNpy(const std::string& path) {
  // Only a regular file, opened without blocking on a FIFO (core/detail/input_file.hpp); its
  // size, from fstat of the open descriptor, bounds every allocation below.
  detail::InputFile file(path, ".npy array");
  std::istream& in = file.stream();
  const std::uint64_t fileSize = file.size();

  // Preamble: magic, version, header length (2 bytes in v1, 4 bytes in v2 and v3).
  unsigned char pre[12] = {};
  if (fileSize < 10 || !in.read(reinterpret_cast<char*>(pre), 10))
    fail(path, "truncated: expected at least the 10-byte .npy preamble");
  if (std::memcmp(pre, kMagic, kMagicSize) != 0)
    fail(path, "expected the .npy magic string \\x93NUMPY (not a .npy file?)");
  const int major = pre[6];
  if (major < 1 || major > 3)
    fail(path, "expected .npy format version 1, 2 or 3, got " + std::to_string(major) + "." +
                   std::to_string(pre[7]));
  std::uint64_t headerLen = loadLittle<std::uint16_t>(pre + 8), prefix = 10;
  if (major >= 2) {
    if (fileSize < 12 || !in.read(reinterpret_cast<char*>(pre + 10), 2))
      fail(path, "truncated: expected the 12-byte .npy preamble of format version 2/3");
    headerLen = loadLittle<std::uint32_t>(pre + 8);
    prefix = 12;
  }
  if (headerLen > fileSize - prefix)
    fail(path, "truncated: header claims " + std::to_string(headerLen) + " bytes, file has " +
                   std::to_string(fileSize - prefix) + " after the preamble");
  std::string text(static_cast<std::size_t>(headerLen), '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(headerLen)))
    fail(path, "truncated while reading the header");

  const Header h = HeaderParser(path, text).parse();
  NpyArray array;
  if (h.descr == "<f4") {
    array.dtype = NpyDtype::Float32;
  } else if (h.descr == "<f8") {
    array.dtype = NpyDtype::Float64;
  } else if (h.descr == ">f4" || h.descr == ">f8") {
    fail(path, "expected dtype '<f4' or '<f8', got '" + h.descr + "': big-endian is not supported");
  } else {
    fail(path, "expected dtype '<f4' or '<f8', got '" + h.descr + "'");
  }
  if (h.fortranOrder) fail(path, "expected fortran_order False (C order), got True");

  const std::size_t itemSize = array.dtype == NpyDtype::Float32 ? 4 : 8;
  std::size_t count = 1, bytes = 0;
  for (std::size_t d : h.shape)
    if (!mulChecked(count, d, count))
      fail(path, "shape " + shapeString(h.shape) + " overflows the element count");
  if (!mulChecked(count, itemSize, bytes))
    fail(path, "shape " + shapeString(h.shape) + " overflows the data size");
  const std::uint64_t available = fileSize - prefix - headerLen;
  if (bytes != available)
    fail(path, "shape " + shapeString(h.shape) + " expects " + std::to_string(bytes) +
                   " data bytes, file has " + std::to_string(available));

  // Only now, with the size proven by the file itself, allocate.
  std::vector<unsigned char> raw(bytes);
  if (bytes && !in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(bytes)))
    fail(path, "truncated while reading the data");
  if (array.dtype == NpyDtype::Float32)
    decode<float>(raw, array.values);
  else
    decode<double>(raw, array.values);
  for (std::size_t i = 0; i < array.values.size(); ++i)
    if (!std::isfinite(array.values[i]))
      fail(path,
           "expected finite values, element " + std::to_string(i) + " is " + str(array.values[i]));
  array.shape = h.shape;
  return array;
}

template <class T>
void writeNpy(const std::string& path, const std::vector<std::size_t>& shape, const T* values) {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>, "float or double only");
  std::size_t count = 1;
  for (std::size_t d : shape)
    if (!mulChecked(count, d, count))
      fail(path, "shape " + shapeString(shape) + " overflows the element count");
  if (count && !values) fail(path, "no values given for shape " + shapeString(shape));

  std::string header = std::string("{'descr': '") + (sizeof(T) == 4 ? "<f4" : "<f8") +
                       "', 'fortran_order': False, 'shape': " + shapeString(shape) + ", }";
  // Pad with spaces and a final '\n' so the data starts at a multiple of 64 bytes; version
  // 2.0 only when the header does not fit v1.0's 16-bit length field.
  auto paddedLength = [&](std::size_t prefix) {
    return (prefix + header.size() + 1 + 63) / 64 * 64 - prefix;
  };
  std::size_t prefix = 10;
  std::size_t headerLen = paddedLength(prefix);
  if (headerLen > 0xFFFF) prefix = 12, headerLen = paddedLength(prefix);
  header.append(headerLen - header.size() - 1, ' ');
  header += '\n';

  // By the output rule (core/detail/output_file.hpp): an existing .npy is replaced whole or
  // not at all, and a file of another kind is never overwritten.
  detail::writeOutput(path, detail::OutputKind::Npy, "", [&](std::ostream& out) {
    unsigned char pre[12];
    std::memcpy(pre, kMagic, kMagicSize);
    pre[6] = prefix == 10 ? 1 : 2;
    pre[7] = 0;
    if (prefix == 10)
      storeLittle(static_cast<std::uint16_t>(headerLen), pre + 8);
    else
      storeLittle(static_cast<std::uint32_t>(headerLen), pre + 8);
    out.write(reinterpret_cast<const char*>(pre), static_cast<std::streamsize>(prefix));
    out.write(header.data(), static_cast<std::streamsize>(header.size()));

    // Encode in bounded chunks: byte order is explicit and memory stays small for big fields.
    constexpr std::size_t kChunk = 1 << 16;
    std::vector<unsigned char> buffer(std::min(count, kChunk) * sizeof(T));
    for (std::size_t begin = 0; begin < count && out; begin += kChunk) {
      const std::size_t n = std::min(kChunk, count - begin);
      for (std::size_t i = 0; i < n; ++i) {
        BitsOf<T> bits;
        std::memcpy(&bits, values + begin + i, sizeof bits);
        storeLittle(bits, buffer.data() + i * sizeof(T));
      }
      out.write(reinterpret_cast<const char*>(buffer.data()),
                static_cast<std::streamsize>(n * sizeof(T)));
    }
  });
}

template <class T>
Field<T> readFieldNpy(const std::string& path, double cell) {
  NpyArray a = readNpy(path);
  if (a.shape.size() != 2 && a.shape.size() != 3)
    fail(path, "expected shape (N, ny, nx) or (ny, nx), got " + shapeString(a.shape));
  for (std::size_t d : a.shape)
    if (d == 0 || d > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      fail(path, "expected every dimension in [1, 2^31), got shape " + shapeString(a.shape));
  const std::size_t r = a.shape.size();
  const int nx = static_cast<int>(a.shape[r - 1]);
  const int ny = static_cast<int>(a.shape[r - 2]);
  const int n = r == 3 ? static_cast<int>(a.shape[0]) : 1;
  if (std::is_same_v<T, float>)
    for (std::size_t i = 0; i < a.values.size(); ++i)
      if (std::abs(a.values[i]) > std::numeric_limits<float>::max())
        fail(path, "expected values that fit in float, element " + std::to_string(i) + " is " +
                       str(a.values[i]));
  return Field<T>(GridSpec::centered(nx, ny, n, cell),
                  std::vector<T>(a.values.begin(), a.values.end()));
}

template <class T>
void writeFieldNpy(const std::string& path, const Field<T>& field) {
  const GridSpec& g = field.spec();
  const std::vector<std::size_t> shape = {static_cast<std::size_t>(g.orientations),
                                          static_cast<std::size_t>(g.ny),
                                          static_cast<std::size_t>(g.nx)};
  if (field.size() != g.size()) fail(path, "field has no values for grid " + g.describe());
  writeNpy(path, shape, field.data());
}

template void writeNpy<float>(const std::string&, const std::vector<std::size_t>&, const float*);
template void writeNpy<double>(const std::string&, const std::vector<std::size_t>&, const double*);
template Field<float> readFieldNpy<float>(const std::string&, double);
template Field<double> readFieldNpy<double>(const std::string&, double);
template void writeFieldNpy<float>(const std::string&, const Field<float>&);
template void writeFieldNpy<double>(const std::string&, const Field<double>&);

}  // namespace dmg
