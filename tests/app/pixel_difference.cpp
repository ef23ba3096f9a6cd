// pixel_difference A B MAX_MEAN: two raw 8-bit pictures or videos (ffmpeg's rawvideo output:
// every frame's bytes one after the other) compared byte by byte. Prints the mean absolute
// difference (of 255), the largest one and how many values differ; exits 0 when both have the
// same number of bytes, more than none, and a mean of at most MAX_MEAN, else 1 (2 on usage).
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

namespace {

bool read_bytes(const char* file, std::vector<std::uint8_t>& bytes) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: pixel_difference A B MAX_MEAN\n";
    return 2;
  }
  char* end = nullptr;
  const double max_mean = std::strtod(argv[3], &end);
  if (end == argv[3] || *end != '\0' || max_mean < 0.0) {
    std::cerr << "pixel_difference: MAX_MEAN must be a number >= 0, not '" << argv[3] << "'\n";
    return 2;
  }
  std::vector<std::uint8_t> a, b;
  for (const auto& [file, bytes] : {std::pair{argv[1], &a}, std::pair{argv[2], &b}})
    if (!read_bytes(file, *bytes)) {
      std::cerr << "pixel_difference: cannot read " << file << '\n';
      return 1;
    }
  if (a.empty() || a.size() != b.size()) {
    std::cout << "pixel_difference: " << argv[1] << " has " << a.size() << " bytes, " << argv[2]
              << " " << b.size() << ": not the same pictures\n";
    return 1;
  }
  std::uint64_t sum = 0, differing = 0;
  int largest = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const int d = std::abs(int(a[i]) - int(b[i]));
    sum += std::uint64_t(d);
    differing += d != 0;
    if (d > largest) largest = d;
  }
  const double mean = double(sum) / double(a.size());
  std::cout << "pixel_difference: mean absolute difference " << mean << " of 255 over " << a.size()
            << " values (largest " << largest << ", "
            << 100.0 * double(differing) / double(a.size()) << "% differ); at most " << max_mean
            << " allowed\n";
  return mean <= max_mean ? 0 : 1;
}
