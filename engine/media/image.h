// RGBA8 images: the screenshots the app writes and the tests read back.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace a3d {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // rows top to bottom, 4 bytes a pixel
};

// Turns rows read from OpenGL (bottom to top) into an Image.
Image image_from_bottom_up_rows(int width, int height, const std::uint8_t* rgba);

// PNG bytes in memory (empty if the image cannot be encoded), and any stb_image format back.
std::vector<std::uint8_t> encode_png(const Image& image);
std::optional<Image> decode_image(const std::uint8_t* bytes, std::size_t size);

// Writes a PNG atomically; throws FileError.
void write_png(const std::filesystem::path& file, const Image& image);
// Reads a PNG (or any format stb_image knows); throws FileError.
Image read_image(const std::filesystem::path& file);

}  // namespace a3d
