// The package's generated messages, safe to include next to the core headers.
//
// The message torso_tracker/Segment generates `typedef Segment_<...> Segment` in namespace torso_tracker,
// which clashes with the core's `struct torso_tracker::Segment`. Renaming the typedef token while the
// generated headers are read keeps both usable: the message is torso_tracker::SegmentMsg here
// (Segment_<std::allocator<void>>, so the mangled names are unchanged). Include this header instead of
// <torso_tracker/Segment.h>, TorsoStamped.h, TrackedTorso.h or TorsoArray.h in every file that also sees the core.
#pragma once

#ifdef Segment
#error "torso_tracker/ros/msgs.hpp: the macro Segment is already defined"
#endif
#define Segment SegmentMsg
#include <torso_tracker/Segment.h>
#include <torso_tracker/TorsoArray.h>
#include <torso_tracker/TorsoStamped.h>
#include <torso_tracker/TrackedTorso.h>
#undef Segment
