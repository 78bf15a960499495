#include "cfmpc/mujoco/png_image.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfmpc {
namespace {

// CRC-32 of PNG chunks (ISO 3309, reflected polynomial 0xEDB88320), one table lookup per byte.
std::array<std::uint32_t, 256> makeCrcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

std::uint32_t crc32(const unsigned char* bytes, std::size_t size) {
  static const std::array<std::uint32_t, 256> table = makeCrcTable();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = table[(c ^ bytes[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// Adler-32 of the uncompressed data, which closes a zlib stream (RFC 1950).
std::uint32_t adler32(const std::vector<unsigned char>& bytes) {
  constexpr std::uint32_t modulus = 65521;
  std::uint32_t a = 1, b = 0;
  for (unsigned char byte : bytes) {
    a = (a + byte) % modulus;
    b = (b + a) % modulus;
  }
  return (b << 16) | a;
}

void appendBigEndian(std::vector<unsigned char>& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<unsigned char>(value >> shift));
}

// A chunk is length, type, data, and the CRC of type and data (PNG specification, 5.3).
void appendChunk(std::vector<unsigned char>& out, const char (&type)[5], const std::vector<unsigned char>& data) {
  appendBigEndian(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t type_start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  appendBigEndian(out, crc32(out.data() + type_start, out.size() - type_start));
}

// A zlib stream (RFC 1950) of stored deflate blocks (RFC 1951, 3.2.4): each block is a header byte
// (BFINAL on the last, BTYPE 00), LEN and its complement NLEN little-endian, then LEN raw bytes.
std::vector<unsigned char> storedZlibStream(const std::vector<unsigned char>& raw) {
  constexpr std::size_t max_block = 65535;
  std::vector<unsigned char> out;
  out.reserve(raw.size() + 5 * (raw.size() / max_block + 1) + 6);
  out.push_back(0x78);  // CMF: deflate with a 32 KiB window
  out.push_back(0x01);  // FLG: no dictionary, and (CMF * 256 + FLG) % 31 == 0
  std::size_t offset = 0;
  do {
    const std::size_t length = std::min(max_block, raw.size() - offset);
    const bool last = offset + length == raw.size();
    out.push_back(last ? 0x01 : 0x00);
    out.push_back(static_cast<unsigned char>(length & 0xFFu));
    out.push_back(static_cast<unsigned char>(length >> 8));
    out.push_back(static_cast<unsigned char>(~length & 0xFFu));
    out.push_back(static_cast<unsigned char>((~length >> 8) & 0xFFu));
    out.insert(out.end(), raw.begin() + static_cast<std::ptrdiff_t>(offset),
               raw.begin() + static_cast<std::ptrdiff_t>(offset + length));
    offset += length;
  } while (offset < raw.size());
  appendBigEndian(out, adler32(raw));
  return out;
}

}  // namespace

void writePng(const std::string& path, int width, int height, const unsigned char* rgb) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("writePng(" + path + "): image size " + std::to_string(width) + " x " +
                                std::to_string(height) + ", expected both positive");
  }
  if (rgb == nullptr) throw std::invalid_argument("writePng(" + path + "): no pixel data (null pointer)");
  const std::size_t row_bytes = 3 * static_cast<std::size_t>(width);
  // One filter byte per row. The whole stream goes into one IDAT chunk, whose length is at most
  // 2^31 - 1 bytes; the stored-block headers and the zlib header and trailer add a little.
  const std::size_t raw_size = (row_bytes + 1) * static_cast<std::size_t>(height);
  constexpr std::size_t max_chunk = std::numeric_limits<std::int32_t>::max();
  if (raw_size > max_chunk - max_chunk / 65535 * 5 - 1024) {
    throw std::invalid_argument("writePng(" + path + "): image " + std::to_string(width) + " x " +
                                std::to_string(height) + " is too large for one uncompressed PNG data chunk");
  }

  std::vector<unsigned char> raw;
  raw.reserve(raw_size);
  for (int row = 0; row < height; ++row) {
    raw.push_back(0);  // filter type None: the bytes are the pixels
    const unsigned char* begin = rgb + static_cast<std::size_t>(row) * row_bytes;
    raw.insert(raw.end(), begin, begin + row_bytes);
  }

  std::vector<unsigned char> header;
  appendBigEndian(header, static_cast<std::uint32_t>(width));
  appendBigEndian(header, static_cast<std::uint32_t>(height));
  header.push_back(8);  // bit depth
  header.push_back(2);  // colour type: truecolour (RGB)
  header.push_back(0);  // compression method: deflate
  header.push_back(0);  // filter method: adaptive, per-row filter byte
  header.push_back(0);  // interlace: none

  std::vector<unsigned char> file = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  appendChunk(file, "IHDR", header);
  appendChunk(file, "IDAT", storedZlibStream(raw));
  appendChunk(file, "IEND", {});

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("writePng: cannot open " + path + " for writing");
  out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
  out.close();
  if (!out) throw std::runtime_error("writePng: could not write " + path);
}

}  // namespace cfmpc
