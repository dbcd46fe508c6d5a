// A parameter's value as the number of its table row (cfg/TorsoTracker.cfg): enums by their int value.
#pragma once

#include <type_traits>

namespace torso_tracker
{
template <typename T>
double paramNumber(T v)
{
  if constexpr (std::is_enum_v<T>)
    return static_cast<int>(v);
  else
    return static_cast<double>(v);
}
}  // namespace torso_tracker
