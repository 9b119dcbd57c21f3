#include "dmg/io/states_file.hpp"

#include <istream>
#include <stdexcept>
#include <vector>

#include "core/detail/input_file.hpp"
#include "dmg/core/number_list.hpp"
#include "dmg/core/se2.hpp"

namespace dmg {

void forEachState(const std::string& path,
                  const std::function<void(double, double, double)>& state) {
  // Streamed, so unbounded in size; only a regular file (core/detail/input_file.hpp).
  detail::InputFile file(path, "states file (x,y,theta CSV)");
  std::istream& in = file.stream();
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1) detail::stripUtf8Bom(line);  // as spreadsheets on Windows save a CSV
    if (!line.empty() && line.back() == '\r') line.pop_back();  // and their line ends
    if (line.empty() || line[0] == '#') continue;
    if (number == 1 && line[0] == 'x') continue;  // the header: no number starts with x
    // The one number-list parser (dmg/core/number_list.hpp), its message led by file and line:
    // "states file 'P' line N: expected x,y,theta (...), got 'LINE': theta is not a finite number".
    std::vector<double> v;
    try {
      v = parseNumberList(line,
                          poseList("states file '" + path + "' line " + std::to_string(number)));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());  // a bad file, not a bad option
    }
    // θ in OMPL's SE(2) range, which `dmg check` hands the state to: θ + 2πk is the same state.
    state(v[0], v[1], wrapAngleSo2(v[2]));
  }
}

}  // namespace dmg
