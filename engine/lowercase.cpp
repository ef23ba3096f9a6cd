#include "engine/lowercase.h"

namespace a3d {

std::string lowercase(std::string_view text) {
  std::string folded(text);
  for (char& c : folded)
    if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
  return folded;
}

std::string lowercase_extension(const std::filesystem::path& file) {
  return lowercase(file.extension().string());
}

}  // namespace a3d
