#include "png_header.hpp"

#include <torso_tracker/pipeline.hpp>

#include <cstring>
#include <fstream>

namespace torso_tracker
{
namespace track_bag
{

// Width and height from a PNG's IHDR chunk (bytes 16..23 of the file); false if it does not start like a PNG.
bool pngHeaderSize(const std::string& file, uint32_t* width, uint32_t* height)
{
  std::ifstream f(file, std::ios::binary);
  unsigned char b[24] = {0};
  f.read(reinterpret_cast<char*>(b), sizeof b);
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (f.gcount() != static_cast<std::streamsize>(sizeof b) || std::memcmp(b, kSignature, 8) != 0 ||
      std::memcmp(b + 12, "IHDR", 4) != 0)
    return false;
  auto be32 = [](const unsigned char* p) {
    return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
  };
  *width = be32(b + 16);
  *height = be32(b + 20);
  return true;
}

std::string beyondSizeLimit(const std::string& what, uint64_t width, uint64_t height)
{
  const torso_tracker::PipelineParams limits;
  if (width <= static_cast<uint64_t>(limits.max_image_side) && height <= static_cast<uint64_t>(limits.max_image_side) &&
      width * height <= static_cast<uint64_t>(limits.max_image_pixels))
    return std::string();
  return what + ", beyond the size limit (" + std::to_string(limits.max_image_side) + " px a side, " +
         std::to_string(limits.max_image_pixels) + " px)";
}

// Why a file of a PNG folder must not be decoded, or "": it does not start like a PNG (cv::imread picks its decoder
// by the content, and the DICOM one aborts the process on a malformed file: fuzz_track_bag_png's find), or its
// header is beyond the tracker's size limit.
std::string pngNotDecodable(const std::string& file)
{
  uint32_t w = 0, h = 0;
  if (!pngHeaderSize(file, &w, &h))
    return "'" + file + "' is not a PNG (it does not start with the PNG signature and IHDR); not decoded";
  const std::string beyond =
      beyondSizeLimit("'" + file + "' is " + std::to_string(w) + "x" + std::to_string(h) + " by its header", w, h);
  return beyond.empty() ? beyond : beyond + "; not decoded";
}

}  // namespace track_bag
}  // namespace torso_tracker
