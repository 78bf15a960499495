#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <mujoco/mujoco.h>

#include "cfmpc/mujoco/frame_recorder.hpp"
#include "cfmpc/mujoco/mujoco_renderer.hpp"
#include "cfmpc/mujoco/png_image.hpp"

namespace {

// The checksums are recomputed here bit by bit from their definitions (the library uses a table),
// so an error in the library's version is not repeated in the check.
std::uint32_t crc32BitByBit(const unsigned char* bytes, std::size_t size) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) {
    c ^= bytes[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

std::uint32_t adler32Plain(const std::vector<unsigned char>& bytes) {
  std::uint64_t a = 1, b = 0;
  for (unsigned char byte : bytes) {
    a = (a + byte) % 65521;
    b = (b + a) % 65521;
  }
  return static_cast<std::uint32_t>((b << 16) | a);
}

std::uint32_t bigEndian(const std::vector<unsigned char>& bytes, std::size_t at) {
  return (std::uint32_t{bytes.at(at)} << 24) | (std::uint32_t{bytes.at(at + 1)} << 16) |
         (std::uint32_t{bytes.at(at + 2)} << 8) | std::uint32_t{bytes.at(at + 3)};
}

std::vector<unsigned char> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string scratchDirectory(const std::string& name) {
  return ::testing::TempDir() + "cfmpc_" + name + "_" + std::to_string(::getpid());
}

struct Chunk {
  std::string type;
  std::vector<unsigned char> data;
};

// Splits a PNG file into chunks, checking the signature and every chunk's CRC on the way.
std::vector<Chunk> readChunks(const std::vector<unsigned char>& file) {
  const std::vector<unsigned char> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  EXPECT_GE(file.size(), signature.size());
  EXPECT_TRUE(std::equal(signature.begin(), signature.end(), file.begin()));
  std::vector<Chunk> chunks;
  std::size_t at = signature.size();
  while (at + 12 <= file.size()) {
    const std::uint32_t length = bigEndian(file, at);
    EXPECT_LE(at + 12 + length, file.size());
    if (at + 12 + length > file.size()) break;
    Chunk chunk;
    chunk.type.assign(file.begin() + static_cast<std::ptrdiff_t>(at + 4),
                      file.begin() + static_cast<std::ptrdiff_t>(at + 8));
    chunk.data.assign(file.begin() + static_cast<std::ptrdiff_t>(at + 8),
                      file.begin() + static_cast<std::ptrdiff_t>(at + 8 + length));
    EXPECT_EQ(bigEndian(file, at + 8 + length), crc32BitByBit(file.data() + at + 4, 4 + length))
        << "CRC of chunk " << chunk.type;
    chunks.push_back(chunk);
    at += 12 + length;
  }
  EXPECT_EQ(at, file.size()) << "bytes after the last chunk";
  return chunks;
}

// Undoes a zlib stream made of stored deflate blocks only (RFC 1950, RFC 1951 3.2.4), checking each
// block's LEN against NLEN and the Adler-32 at the end.
std::vector<unsigned char> inflateStored(const std::vector<unsigned char>& stream) {
  std::vector<unsigned char> out;
  EXPECT_GE(stream.size(), 2u + 5u + 4u);
  if (stream.size() < 11) return out;
  EXPECT_EQ(stream[0] & 0x0F, 8) << "compression method deflate";
  EXPECT_EQ((stream[0] * 256 + stream[1]) % 31, 0) << "zlib header check bits";
  EXPECT_EQ(stream[1] & 0x20, 0) << "no preset dictionary";
  std::size_t at = 2;
  bool last = false;
  int blocks = 0;
  while (!last && at + 5 <= stream.size()) {
    last = (stream[at] & 0x01) != 0;
    EXPECT_EQ((stream[at] >> 1) & 0x03, 0) << "block " << blocks << " is not stored";
    const unsigned length = stream[at + 1] | (stream[at + 2] << 8);
    const unsigned complement = stream[at + 3] | (stream[at + 4] << 8);
    EXPECT_EQ(length ^ 0xFFFFu, complement) << "NLEN of block " << blocks;
    at += 5;
    EXPECT_LE(at + length, stream.size());
    if (at + length > stream.size()) return out;
    out.insert(out.end(), stream.begin() + static_cast<std::ptrdiff_t>(at),
               stream.begin() + static_cast<std::ptrdiff_t>(at + length));
    at += length;
    ++blocks;
  }
  EXPECT_TRUE(last) << "no final block";
  EXPECT_EQ(at + 4, stream.size()) << "Adler-32 does not end the stream";
  if (at + 4 == stream.size()) {
    EXPECT_EQ(bigEndian(stream, at), adler32Plain(out)) << "Adler-32";
  }
  return out;
}

// The references themselves, against the published check values: CRC-32 of "123456789" (ISO 3309,
// as in PNG) and Adler-32 of "Wikipedia".
TEST(PngImage, ReferenceChecksumsMatchTheirCheckValues) {
  const std::string digits = "123456789";
  EXPECT_EQ(crc32BitByBit(reinterpret_cast<const unsigned char*>(digits.data()), digits.size()), 0xCBF43926u);
  const std::string word = "Wikipedia";
  EXPECT_EQ(adler32Plain(std::vector<unsigned char>(word.begin(), word.end())), 0x11E60398u);
}

TEST(PngImage, RoundTripOfGradients) {
  // 200 x 120 needs two stored blocks (601 bytes a row with its filter byte, 65535 a block).
  for (const auto& [width, height] : std::vector<std::pair<int, int>>{{3, 2}, {200, 120}}) {
    SCOPED_TRACE(std::to_string(width) + " x " + std::to_string(height));
    std::vector<unsigned char> rgb;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        rgb.push_back(static_cast<unsigned char>(255 * x / (width - 1)));
        rgb.push_back(static_cast<unsigned char>(255 * y / (height - 1)));
        rgb.push_back(static_cast<unsigned char>((x + 3 * y) % 256));
      }
    }
    const std::string path = scratchDirectory("png") + ".png";
    cfmpc::writePng(path, width, height, rgb.data());
    const std::vector<Chunk> chunks = readChunks(readFile(path));
    std::filesystem::remove(path);

    ASSERT_GE(chunks.size(), 3u);
    EXPECT_EQ(chunks.front().type, "IHDR");
    EXPECT_EQ(chunks.back().type, "IEND");
    EXPECT_TRUE(chunks.back().data.empty());
    const std::vector<unsigned char>& header = chunks.front().data;
    ASSERT_EQ(header.size(), 13u);
    EXPECT_EQ(bigEndian(header, 0), static_cast<std::uint32_t>(width));
    EXPECT_EQ(bigEndian(header, 4), static_cast<std::uint32_t>(height));
    EXPECT_EQ(header[8], 8) << "bit depth";
    EXPECT_EQ(header[9], 2) << "colour type RGB";
    EXPECT_EQ(header[10], 0) << "compression method";
    EXPECT_EQ(header[11], 0) << "filter method";
    EXPECT_EQ(header[12], 0) << "interlace method";

    std::vector<unsigned char> stream;
    for (const Chunk& chunk : chunks) {
      if (chunk.type == "IDAT") stream.insert(stream.end(), chunk.data.begin(), chunk.data.end());
    }
    std::vector<unsigned char> expected;
    for (int y = 0; y < height; ++y) {
      expected.push_back(0);  // filter type None
      expected.insert(expected.end(), rgb.begin() + 3 * width * y, rgb.begin() + 3 * width * (y + 1));
    }
    EXPECT_EQ(inflateStored(stream), expected);
  }
}

TEST(PngImage, ErrorsNameThePath) {
  const unsigned char pixel[3] = {1, 2, 3};
  const std::string path = "/nonexistent-cfmpc-directory/frame.png";
  try {
    cfmpc::writePng(path, 1, 1, pixel);
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
  }
  EXPECT_THROW(cfmpc::writePng("x.png", 0, 1, pixel), std::invalid_argument);
}

// A floor, a red box resting on it and a light; offwidth/offheight as given.
std::string boxScene(int offwidth, int offheight) {
  return "<mujoco>"
         "  <visual><global offwidth='" + std::to_string(offwidth) + "' offheight='" + std::to_string(offheight) +
         "'/></visual>"
         "  <worldbody>"
         "    <light pos='0 0 3' dir='0 0 -1'/>"
         "    <geom type='plane' size='1 1 0.1' rgba='0.5 0.5 0.5 1'/>"
         "    <body pos='0 0 0.1'><freejoint/><geom type='box' size='0.1 0.1 0.1' rgba='0.9 0.1 0.1 1'/></body>"
         "  </worldbody>"
         "</mujoco>";
}

struct ModelDelete {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct DataDelete {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDelete>;
using DataPtr = std::unique_ptr<mjData, DataDelete>;

ModelPtr loadFromString(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();  // 2 MB of file names: not for the stack
  mj_defaultVFS(vfs.get());
  EXPECT_EQ(mj_makeEmptyFileVFS(vfs.get(), "scene.xml", static_cast<int>(xml.size())), 0);
  const int file = mj_findFileVFS(vfs.get(), "scene.xml");
  EXPECT_GE(file, 0);
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  char error[1000] = "";
  ModelPtr model(mj_loadXML("scene.xml", vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  EXPECT_TRUE(model) << error;
  return model;
}

cfmpc::RenderSettings smallView() {
  cfmpc::RenderSettings settings;
  settings.width = 64;
  settings.height = 48;
  settings.lookat = {0.0, 0.0, 0.1};
  settings.distance = 1.0;
  settings.azimuth = 90.0;
  settings.elevation = -30.0;
  return settings;
}

// A renderer, or null with the reason in `why` where no OpenGL context can be made (no EGL, no driver):
// the test then skips, saying why.
std::unique_ptr<cfmpc::MujocoRenderer> rendererOrNull(const mjModel* model, const cfmpc::RenderSettings& view,
                                                      std::string& why) {
  try {
    return std::make_unique<cfmpc::MujocoRenderer>(model, view);
  } catch (const cfmpc::RenderContextError& error) {
    why = error.what();
    return nullptr;
  }
}

TEST(MujocoRenderer, DrawsTheBoxAndRepeatsItself) {
  const ModelPtr model = loadFromString(boxScene(640, 480));
  ASSERT_TRUE(model);
  const DataPtr data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  EXPECT_GT(data->ncon, 0) << "the box should touch the floor, so contacts are drawn too";

  std::string why;
  const std::unique_ptr<cfmpc::MujocoRenderer> renderer = rendererOrNull(model.get(), smallView(), why);
  if (!renderer) GTEST_SKIP() << why;
  EXPECT_TRUE(renderer->pixels().empty());
  renderer->render(data.get());
  const std::vector<unsigned char> first = renderer->pixels();
  ASSERT_EQ(first.size(), 64u * 48u * 3u);

  bool uniform = true, some_red = false;
  for (std::size_t i = 0; i < first.size(); i += 3) {
    uniform = uniform && std::equal(first.begin() + static_cast<std::ptrdiff_t>(i),
                                    first.begin() + static_cast<std::ptrdiff_t>(i + 3), first.begin());
    some_red = some_red || (first[i] > 2 * first[i + 1] + 20 && first[i] > 2 * first[i + 2] + 20);
  }
  EXPECT_FALSE(uniform);
  EXPECT_TRUE(some_red) << "the red box is not in the image";
  const std::size_t centre = 3 * (24 * 64 + 32);
  EXPECT_GT(first[centre], 2 * first[centre + 1]) << "the camera looks at the box: the centre should be red";

  renderer->render(data.get());
  EXPECT_EQ(renderer->pixels(), first) << "the same state drew a different image";

  data->qpos[0] += 5.0;  // the box far outside the view
  mj_forward(model.get(), data.get());
  renderer->render(data.get());
  EXPECT_NE(renderer->pixels(), first) << "the image did not follow the state";
}

// Each renderer makes its own context current before drawing, and deleting one leaves the other's.
TEST(MujocoRenderer, TwoRenderersKeepTheirOwnContexts) {
  const ModelPtr model = loadFromString(boxScene(640, 480));
  ASSERT_TRUE(model);
  const DataPtr data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  cfmpc::RenderSettings wide = smallView();
  wide.distance = 3.0;
  std::string why;
  std::unique_ptr<cfmpc::MujocoRenderer> close = rendererOrNull(model.get(), smallView(), why);
  std::unique_ptr<cfmpc::MujocoRenderer> far = close ? rendererOrNull(model.get(), wide, why) : nullptr;
  if (!close || !far) GTEST_SKIP() << why;
  close->render(data.get());
  const std::vector<unsigned char> close_image = close->pixels();
  far->render(data.get());
  const std::vector<unsigned char> far_image = far->pixels();
  EXPECT_NE(close_image, far_image);
  close->render(data.get());
  EXPECT_EQ(close->pixels(), close_image);
  close.reset();
  far->render(data.get());
  EXPECT_EQ(far->pixels(), far_image);
}

TEST(MujocoRenderer, NamesAnOffscreenBufferTooSmall) {
  const ModelPtr model = loadFromString(boxScene(32, 48));
  ASSERT_TRUE(model);
  try {
    cfmpc::MujocoRenderer renderer(model.get(), smallView());
    FAIL() << "no exception";
  } catch (const cfmpc::RenderContextError& error) {
    FAIL() << "the size is checked before any context is made: " << error.what();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("offwidth"), std::string::npos) << error.what();
  }
}

TEST(MujocoRenderer, RefusesDataOfAnotherModel) {
  const ModelPtr model = loadFromString(boxScene(640, 480));
  const ModelPtr other = loadFromString("<mujoco><worldbody><geom type='plane' size='1 1 0.1'/></worldbody></mujoco>");
  ASSERT_TRUE(model && other);
  const DataPtr other_data(mj_makeData(other.get()));
  std::string why;
  const std::unique_ptr<cfmpc::MujocoRenderer> renderer = rendererOrNull(model.get(), smallView(), why);
  if (!renderer) GTEST_SKIP() << why;
  EXPECT_THROW(renderer->render(other_data.get()), std::invalid_argument);
  EXPECT_THROW(renderer->writePng(scratchDirectory("never") + ".png"), std::runtime_error) << "nothing rendered yet";
}

TEST(FrameRecorder, WritesFramesAtTheFrameRate) {
  const ModelPtr model = loadFromString(boxScene(640, 480));
  ASSERT_TRUE(model);
  const DataPtr data(mj_makeData(model.get()));
  std::string why;
  const std::unique_ptr<cfmpc::MujocoRenderer> renderer = rendererOrNull(model.get(), smallView(), why);
  if (!renderer) GTEST_SKIP() << why;
  const std::string directory = scratchDirectory("frames");
  std::ostringstream log;
  cfmpc::FrameRecorder recorder(*renderer, directory, 25.0, &log);
  EXPECT_EQ(recorder.defaultVideoPath(), directory + ".mp4");

  // 0.01 s steps summed up: frames at 0, 0.04, ..., 0.20 s, although the sums miss them by rounding.
  int written = 0;
  for (int step = 0; step <= 20; ++step) {
    mj_step(model.get(), data.get());
    written += recorder.record(0.01 * step, data.get());
  }
  EXPECT_EQ(written, 6);
  EXPECT_EQ(recorder.frameCount(), 6);
  for (int frame = 0; frame < 6; ++frame) {
    EXPECT_TRUE(std::filesystem::exists(directory + "/frame_0000" + std::to_string(frame) + ".png")) << frame;
  }
  EXPECT_FALSE(std::filesystem::exists(directory + "/frame_00006.png"));
  EXPECT_EQ(recorder.record(0.31, data.get()), 2) << "a jump over 0.24 and 0.28 s writes a frame for each";

  const bool made = recorder.finish();
  if (made) {
    EXPECT_TRUE(std::filesystem::exists(recorder.defaultVideoPath()));
  } else {
    EXPECT_NE(log.str().find("ffmpeg"), std::string::npos) << log.str();
  }
  std::filesystem::remove_all(directory);
  std::filesystem::remove(recorder.defaultVideoPath());
}

}  // namespace
