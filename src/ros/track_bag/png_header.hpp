// A PNG's size from its header, so an image beyond the tracker's limits is never decoded.
#pragma once

#include <cstdint>
#include <string>

namespace torso_tracker
{
namespace track_bag
{

// Width and height from a PNG's IHDR chunk (bytes 16..23 of the file); false if it does not start like a PNG.
bool pngHeaderSize(const std::string& file, uint32_t* width, uint32_t* height);

// Why an image of width x height (`what` names it) is beyond the tracker's size limit, or "".
std::string beyondSizeLimit(const std::string& what, uint64_t width, uint64_t height);

// Why a file must not be decoded as a PNG (not a PNG by its first bytes, or larger than the tracker's size limit by
// its header), or "".
std::string pngNotDecodable(const std::string& file);

}  // namespace track_bag
}  // namespace torso_tracker
