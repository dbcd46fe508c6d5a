// The text every callback logs when it catches at the nodelet boundary.
#pragma once

#include <string>

namespace torso_tracker
{

/// Call only inside a catch block: the exception in flight as log text, "cv_bridge error: ...", "OpenCV
/// error: ...", what() of any other std::exception, or "unknown exception". One catch (...) then serves a
/// callback instead of a ladder per exception type.
std::string describeCurrentException();

}  // namespace torso_tracker
