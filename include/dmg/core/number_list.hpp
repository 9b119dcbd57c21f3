// Lists of comma-separated numbers as options and parameters write them ("1.5,-2,0.3"): the
// one parser behind every such option (dmg ik, plan-arm, plan, cspace and the library's
// parsePose, parseTolerance and parseArmStates), so that one text gets one answer and one
// message whichever entry point reads it.
//
// The rules, the same for every list:
//  * items are split at every comma, as written: "1,,2" holds an empty item and "1,2," a
//    trailing comma; both are refused, as is an empty text;
//  * spaces and tabs around an item are ignored ("1, 2" is "1,2"); what remains must be one
//    whole number as std::strtod reads it in the C locale (so "1e-3" and "0x10" are numbers);
//  * every number must be finite: "nan", "inf" and an overflow such as "1e999" are refused
//    (strtod reads them as NaN or ±inf), the item named;
//  * an integer list (parseIntegerList) holds the same numbers plus: each a whole number in
//    the range of int ("3.0" is 3, "1.5" and "3e9" are refused).
// Every error is std::invalid_argument "OPTION: expected FORM, got 'TEXT': WHY", where WHY
// names the item (by its field name when the list has them, else "item k", from 1).
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "dmg/core/se2.hpp"

namespace dmg {

/// What a list must hold, and how its errors name it.
struct NumberList {
  NumberList(std::string option_, std::string form_, std::size_t count_ = 0,
             std::vector<std::string> fields_ = {}, double min_ = -HUGE_VAL)
      : option(std::move(option_)),
        form(std::move(form_)),
        count(count_),
        fields(std::move(fields_)),
        min(min_) {}

  std::string option;               ///< named first in every error, e.g. "--goal"
  std::string form;                 ///< what is expected, e.g. "x,y,theta (m, m, rad)"
  std::size_t count = 0;            ///< how many numbers; 0: one or more
  std::vector<std::string> fields;  ///< the items' names in errors (item k when absent)
  double min = -HUGE_VAL;           ///< every number must be >= min (e.g. 0 for tolerances)
};

/// The finite numbers of `text` by the rules above; throws std::invalid_argument.
std::vector<double> parseNumberList(const std::string& text, const NumberList& list);
/// The integers of `text`: parseNumberList's rules plus integrality and the range of int.
std::vector<int> parseIntegerList(const std::string& text, const NumberList& list);

/// The list of a pose "x,y,theta" (three finite numbers, the fields named x, y, theta), for
/// `option`: parsePose's, and that of a reader that bounds or keeps θ as written.
NumberList poseList(const std::string& option);
/// "x,y,theta": poseList's three numbers, theta wrapped into [−π, π) (wrapAngleSo2), so that θ
/// and θ + 2πk give the same frame. Errors name `option` and the field (x, y or theta).
Pose2 parsePose(const std::string& text, const std::string& option = "pose");

/// A goal tolerance on a frame: how far the position (metres) and the orientation (radians)
/// may be off.
struct PoseTolerance {
  double position = 0;
  double orientation = 0;
};
/// "POS,ANG": two finite numbers >= 0, position then orientation. Errors name `option`.
PoseTolerance parsePoseTolerance(const std::string& text, const std::string& option = "tolerance");

/// The shortest text that reads back as exactly `v` (std::to_chars: 10 → "10", 0.1 → "0.1",
/// 1e21 → "1e+21"; "nan", "inf", "-inf"), for messages and outputs that must give the value a
/// user wrote without 17-digit noise ("16.65", not "16.649999999999999").
std::string shortestNumber(double v);

}  // namespace dmg
