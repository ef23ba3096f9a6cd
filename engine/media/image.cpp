#include "engine/media/image.h"

#include "engine/file_io.h"

#include <stb_image.h>
#include <stb_image_write.h>
#include <cstring>
#include <string>

namespace a3d {

Image image_from_bottom_up_rows(int width, int height, const std::uint8_t* rgba) {
  Image image{width, height, std::vector<std::uint8_t>(std::size_t(width) * height * 4)};
  const std::size_t row_bytes = std::size_t(width) * 4;
  for (int y = 0; y < height; ++y) {
    std::memcpy(image.rgba.data() + y * row_bytes, rgba + (height - 1 - y) * row_bytes, row_bytes);
  }
  return image;
}

std::vector<std::uint8_t> encode_png(const Image& image) {
  std::vector<std::uint8_t> encoded;
  auto append = [](void* context, void* data, int size) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(context);
    out->insert(out->end(), static_cast<const std::uint8_t*>(data),
                static_cast<const std::uint8_t*>(data) + size);
  };
  if (image.width <= 0 || image.height <= 0 ||
      !stbi_write_png_to_func(append, &encoded, image.width, image.height, 4, image.rgba.data(),
                              image.width * 4))
    return {};
  return encoded;
}

std::optional<Image> decode_image(const std::uint8_t* bytes, std::size_t size) {
  int width = 0, height = 0, channels = 0;
  stbi_uc* pixels = stbi_load_from_memory(bytes, int(size), &width, &height, &channels, 4);
  if (!pixels) return std::nullopt;
  Image image{width, height,
              std::vector<std::uint8_t>(pixels, pixels + std::size_t(width) * height * 4)};
  stbi_image_free(pixels);
  return image;
}

void write_png(const std::filesystem::path& file, const Image& image) {
  const std::vector<std::uint8_t> encoded = encode_png(image);
  if (encoded.empty())
    throw FileError(file, "could not encode a " + std::to_string(image.width) + "x" +
                              std::to_string(image.height) + " PNG");
  write_file_atomically(
      file, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

Image read_image(const std::filesystem::path& file) {
  const std::string bytes = read_file(file);
  std::optional<Image> image =
      decode_image(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  if (!image) throw FileError(file, std::string("not a readable image: ") + stbi_failure_reason());
  return std::move(*image);
}

}  // namespace a3d
