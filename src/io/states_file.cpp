#include "dmg/io/states_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dmg {

void forEachState(const std::string& path, const std::function<void(double, double, double)>& state) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("states file '" + path + "': cannot open");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double x, y, t;
    char c1 = 0, c2 = 0;
    if (!(fields >> x >> c1 >> y >> c2 >> t) || c1 != ',' || c2 != ',' || !(fields >> std::ws).eof() ||
        !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(t)) {
      if (number == 1 && line.rfind("x", 0) == 0) continue;
      throw std::runtime_error("states file '" + path + "' line " + std::to_string(number) +
                               ": expected x,y,theta (three finite numbers), got '" + line + "'");
    }
    state(x, y, t);
  }
}

}  // namespace dmg
