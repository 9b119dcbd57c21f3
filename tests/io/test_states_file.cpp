// The states reader (dmg/io/states_file.hpp) parses its lines with the one number-list parser
// (dmg/core/number_list.hpp): every malformed line gets that parser's message, led by the file
// and the line, as a std::runtime_error (a bad file, not a bad option).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/core/number_list.hpp"
#include "dmg/io/states_file.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

std::vector<double> readStates(const std::string& path) {
  std::vector<double> v;
  forEachState(path, [&](double x, double y, double t) { v.insert(v.end(), {x, y, t}); });
  return v;
}

// What the reader says about a second line `bad` (after a good first one).
std::string messageFor(const std::string& dir, const std::string& bad, std::string& path) {
  path = test::writeFile(dir, "bad.csv", "1,2,0.5\n" + bad + "\n");
  try {
    (void)readStates(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(StatesFile, MessagesNameFileLineAndField) {
  const std::string dir = test::scratchDir();
  const struct {
    const char* line;
    const char* why;
  } cases[] = {
      {"1,2", "2 numbers, not 3"},
      {"1,2,3,4", "4 numbers, not 3"},
      {"1,,3", "y is empty"},
      {"1,2,", "a trailing comma"},
      {"east,2,3", "x 'east' is not a number"},
      {"1,north,3", "y 'north' is not a number"},
      {"1,2,0.5rad", "theta '0.5rad' is not a number"},
      {"1,2,nan", "theta is not a finite number"},
      {"inf,2,3", "x is not a finite number"},
      {"1,-1e999,3", "y is not a finite number"},
      {" \t ", "nothing"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.line);
    std::string path;
    const std::string msg = messageFor(dir, c.line, path);
    // Exactly the number-list parser's message, the file and line as its "option".
    std::string expected;
    try {
      (void)parseNumberList(c.line, poseList("states file '" + path + "' line 2"));
    } catch (const std::invalid_argument& e) {
      expected = e.what();
    }
    EXPECT_EQ(msg, expected);
    for (const std::string& part : {"states file '" + path + "'", std::string(" line 2: "),
                                    std::string("expected x,y,theta"), std::string(c.why)})
      EXPECT_NE(msg.find(part), std::string::npos) << "message lacks '" << part << "': " << msg;
  }
}

TEST(StatesFile, HeaderCommentsBlankLinesAndCrlf) {
  const std::string dir = test::scratchDir();
  const std::vector<double> v = readStates(
      test::writeFile(dir, "ok.csv", "x,y,theta\r\n# a comment\r\n\r\n1, 2 ,\t0.5\r\n-3,4e-1,1\n"));
  EXPECT_EQ(v, (std::vector<double>{1, 2, 0.5, -3, 0.4, 1}));
  // A header is only the first line: later, "x,y,theta" is a malformed state.
  std::string path;
  const std::string msg = messageFor(dir, "x,y,theta", path);
  EXPECT_NE(msg.find("line 2: expected x,y,theta"), std::string::npos) << msg;
  EXPECT_NE(msg.find("x 'x' is not a number"), std::string::npos) << msg;
}

}  // namespace
}  // namespace dmg
