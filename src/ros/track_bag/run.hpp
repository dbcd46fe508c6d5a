// One track_bag run: parameters, input, output, the frame loop and the summary. Returns the exit status.
#pragma once

#include "options.hpp"

#include <string>

namespace torso_tracker
{
namespace track_bag
{

int run(const Options& opt);

/// Prints "track_bag: error: MESSAGE" and returns 1 (bad input or output).
int fail(const std::string& message);

}  // namespace track_bag
}  // namespace torso_tracker
