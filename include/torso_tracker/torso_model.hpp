// The old name of torso_tracking.hpp (the header defines TorsoTracker, the torso's tracking over time; the
// model is one part of it). Kept so existing includes, src/core/torso_model.cpp's among them, still work.
#pragma once

#include <torso_tracker/torso_tracking.hpp>
