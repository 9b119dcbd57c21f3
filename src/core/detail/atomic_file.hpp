// Writing a file all or nothing (private header): into `<path>.part`, then renamed onto path,
// so a reader never sees half a file and a failed write leaves nothing behind.
#pragma once

#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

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

}  // namespace dmg::detail
