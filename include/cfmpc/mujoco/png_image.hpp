#pragma once

#include <string>

namespace cfmpc {

// Writes an 8-bit RGB image as a PNG file. `rgb` holds height rows of width pixels, the top row
// first, three bytes (red, green, blue) per pixel. The image data is stored without compression
// (deflate's stored blocks), so no zlib or libpng is needed: a 640 x 480 frame takes 0.9 MB.
// Throws std::invalid_argument for a size that is not positive or too large for one PNG data
// chunk, and std::runtime_error naming the path when the file cannot be written.
void writePng(const std::string& path, int width, int height, const unsigned char* rgb);

}  // namespace cfmpc
