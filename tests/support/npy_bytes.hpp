// Hand-made .npy bytes for tests that must not go through our own writer.
#pragma once

#include <string>

namespace dmg::test {

/// A v1.0 .npy file laid out the way numpy writes it: dict padded with spaces and '\n' to a
/// multiple of 64 bytes including the 10-byte preamble, then the raw data.
inline std::string npyV1(const std::string& dict, const std::string& data) {
  std::string header = dict;
  header.append(63 - (10 + header.size()) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xFF);
  out += static_cast<char>(header.size() >> 8);
  return out + header + data;
}

}  // namespace dmg::test
