// image_check IMAGE [--size WxH] [--skeleton] [--graph] [--heat] [--selected] [--highlight]
//             [--artist] [--upright] [--textured] [--dialog] [--differs OTHER.png]: exits 0
// when the image is a plausible screenshot of the window with a model in it, else prints why and
// exits 1.
//   - the size asked for;
//   - not blank: hundreds of distinct colours, as panels, text and shading give;
//   - a lit model: the middle of the image (the viewport) holds a spread of brightness, as a
//     shaded surface does, not one flat colour;
//   - with --skeleton: bones drawn, i.e. hundreds of pixels of the bones' steel blue (a hue no
//     other part of the window has: the surface is warm grey, the panels and background
//     neutral, the grid's blue axis far more saturated);
//   - with --graph: a comparison graph drawn, i.e. hundreds of pixels of its orange;
//   - with --heat: a weight heat map, i.e. hundreds of warm pixels (red to yellow, almost no
//     blue: the grid's red axis has too much) and hundreds of cold ones (deep blue, little
//     red or green: the grid's blue axis has too much green);
//   - with --selected: a selected joint drawn, i.e. a hundred pixels of its orange (the
//     skeleton renderer's kSelectedColor, lit: green a little over half the red, blue under a
//     quarter; the heat map's oranges have almost no blue, the label's text is too few);
//   - with --highlight: a part highlighted in the viewport, i.e. hundreds of pixels of the
//     highlight's sky blue (the renderer's kHighlightTint over the lit surface: red under 0.6 of
//     the green, blue about the green; the bones' steel blue has red near the green, the
//     grid's blue axis blue far over it);
//   - with --artist: a file's own skeleton drawn, i.e. hundreds of pixels of its pink
//     (kArtistSkeletonColor, lit: green a third to a half of the red, blue 0.6 to 0.9 of it; no
//     other layer has blue over green with this much red);
//   - with --upright: a standing figure, i.e. the lit grey surface's bounding box (pixels
//     brighter than any background, of nearly equal red, green and blue) at least one and a half
//     times as tall as it is wide (a person lying on its back is wider than tall);
//   - with --textured: a textured surface in the viewport, i.e. thousands of pixels of
//     saturated colour (the largest channel 40 over the smallest) in over 500 distinct colours:
//     the solid grey has none, vertex colours' smooth blends and the grid's axes few colours;
//   - with --dialog: a dialog open over the window, i.e. at least 20 rows of the middle band
//     (30-70% of the height) each holding a run of 300 pixels or more of the popup's near-black
//     (every channel under 32, grey): the panels, the viewport's gradient and the log are all
//     lighter, and a dialog's background spans its width between the lines of text;
//   - with --differs OTHER.png: the same size as OTHER and visibly different from it, i.e.
//     hundreds of pixels changed by more than a rendering's noise (two frames of an
//     animation, say).
#include "engine/file_io.h"
#include "engine/media/image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unordered_set>

namespace {

// How many pixels of the image have a colour the predicate accepts (r, g, b in 0-255).
template <typename Accept>
int count_pixels(const a3d::Image& image, Accept accept) {
  int count = 0;
  for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4)
    count += accept(double(image.rgba[i]), double(image.rgba[i + 1]), double(image.rgba[i + 2]));
  return count;
}

// False, after saying so, when an overlay the check asks for has fewer than `needed` pixels of
// its colour (`what`: "no graph drawn", the colour: "orange").
bool enough_pixels(const char* file, bool wanted, int pixels, int needed, const char* what,
                   const char* colour) {
  if (!wanted || pixels >= needed) return true;
  std::fprintf(stderr, "%s: %s (%d %s pixels)\n", file, what, pixels, colour);
  return false;
}

// Rows of the band [top, bottom) that hold a run of at least `run` pixels of a dialog's
// near-black background.
int rows_with_dialog_background(const a3d::Image& image, int top, int bottom, int run) {
  int rows = 0;
  for (int y = top; y < bottom; ++y) {
    int length = 0, longest = 0;
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = &image.rgba[(std::size_t(y) * image.width + x) * 4];
      const bool dark = std::max({p[0], p[1], p[2]}) < 32 &&
                        std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) < 8;
      length = dark ? length + 1 : 0;
      longest = std::max(longest, length);
    }
    rows += longest >= run;
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: image_check IMAGE [--size WxH]\n");
    return 2;
  }
  a3d::Image image;
  try {
    image = a3d::read_image(argv[1]);
  } catch (const a3d::FileError& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 1;
  }
  bool want_skeleton = false, want_graph = false, want_heat = false, want_selected = false,
       want_highlight = false, want_artist = false, want_upright = false, want_textured = false,
       want_dialog = false;
  const char* other_file = nullptr;
  for (int i = 2; i < argc; ++i) {
    const std::string option = argv[i];
    if (option == "--skeleton") {
      want_skeleton = true;
    } else if (option == "--selected") {
      want_selected = true;
    } else if (option == "--highlight") {
      want_highlight = true;
    } else if (option == "--graph") {
      want_graph = true;
    } else if (option == "--upright") {
      want_upright = true;
    } else if (option == "--artist") {
      want_artist = true;
    } else if (option == "--heat") {
      want_heat = true;
    } else if (option == "--textured") {
      want_textured = true;
    } else if (option == "--dialog") {
      want_dialog = true;
    } else if (option == "--differs" && i + 1 < argc) {
      other_file = argv[++i];
    } else if (option == "--size" && i + 1 < argc) {
      int width = 0, height = 0;
      ++i;
      if (std::sscanf(argv[i], "%dx%d", &width, &height) != 2 || width != image.width ||
          height != image.height) {
        std::fprintf(stderr, "%s is %dx%d, not %s\n", argv[1], image.width, image.height, argv[i]);
        return 1;
      }
    } else {
      std::fprintf(stderr, "image_check: unknown option %s\n", option.c_str());
      return 2;
    }
  }
  std::unordered_set<std::uint32_t> colours;
  for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
    colours.insert(std::uint32_t(image.rgba[i]) << 16 | std::uint32_t(image.rgba[i + 1]) << 8 |
                   image.rgba[i + 2]);
  }
  if (colours.size() < 200) {
    std::fprintf(stderr, "%s looks blank: only %zu distinct colours\n", argv[1], colours.size());
    return 1;
  }
  // Brightness spread over the central region (the viewport sits in the middle).
  double sum = 0.0, sum_squares = 0.0;
  int count = 0;
  for (int y = image.height * 3 / 10; y < image.height * 6 / 10; ++y) {
    for (int x = image.width * 3 / 10; x < image.width * 7 / 10; ++x) {
      const std::uint8_t* p = &image.rgba[(std::size_t(y) * image.width + x) * 4];
      const double luminance = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      sum += luminance;
      sum_squares += luminance * luminance;
      ++count;
    }
  }
  const double mean = sum / count;
  const double deviation = std::sqrt(std::max(0.0, sum_squares / count - mean * mean));
  if (deviation < 12.0) {
    std::fprintf(stderr, "%s: the viewport looks empty (brightness deviation %.1f)\n", argv[1],
                 deviation);
    return 1;
  }
  // Only inside the viewport: the panels' buttons share the bones' hue.
  int bone_pixels = 0;
  for (int y = image.height / 10; y < image.height * 7 / 10; ++y) {
    for (int x = image.width / 4; x < image.width * 3 / 4; ++x) {
      const std::uint8_t* p = &image.rgba[(std::size_t(y) * image.width + x) * 4];
      const double r = p[0], g = p[1], b = p[2];
      if (r > 50 && b / r > 1.2 && b / r < 1.45 && g / r > 1.05 && g / r < 1.22) ++bone_pixels;
    }
  }
  if (!enough_pixels(argv[1], want_skeleton, bone_pixels, 300, "no skeleton drawn",
                     "bone-coloured"))
    return 1;
  const int graph_pixels = count_pixels(image, [](double r, double g, double b) {
    return r > 90 && g / r > 0.4 && g / r < 0.7 && b / r < 0.3;
  });
  if (!enough_pixels(argv[1], want_graph, graph_pixels, 300, "no graph drawn", "orange")) return 1;
  const int selected_pixels = count_pixels(image, [](double r, double g, double b) {
    return r > 100 && g / r > 0.55 && g / r < 0.70 && b / r > 0.12 && b / r < 0.24;
  });
  if (!enough_pixels(argv[1], want_selected, selected_pixels, 100, "no selected joint drawn",
                     "selection-orange"))
    return 1;
  const int highlight_pixels = count_pixels(image, [](double r, double g, double b) {
    return g > 80 && r < 0.6 * g && b > 0.95 * g && b < 1.45 * g;
  });
  if (!enough_pixels(argv[1], want_highlight, highlight_pixels, 300, "no part highlighted",
                     "highlight-blue"))
    return 1;
  const int artist_pixels = count_pixels(image, [](double r, double g, double b) {
    return r > 90 && g / r > 0.28 && g / r < 0.5 && b / r > 0.6 && b / r < 0.9;
  });
  if (!enough_pixels(argv[1], want_artist, artist_pixels, 300, "no artist skeleton drawn", "pink"))
    return 1;
  int surface_pixels = 0, top = image.height, bottom = -1, left = image.width, right = -1;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = &image.rgba[(std::size_t(y) * image.width + x) * 4];
      const int r = p[0], g = p[1], b = p[2];
      if (r < 110 || std::abs(r - g) > 25 || std::abs(g - b) > 30) continue;
      ++surface_pixels;
      top = std::min(top, y);
      bottom = std::max(bottom, y);
      left = std::min(left, x);
      right = std::max(right, x);
    }
  if (want_upright && (surface_pixels < 2000 || 2 * (bottom - top) < 3 * (right - left))) {
    std::fprintf(stderr, "%s: no upright figure (%d surface pixels in %d wide by %d tall)\n",
                 argv[1], surface_pixels, right - left + 1, bottom - top + 1);
    return 1;
  }
  if (want_textured) {
    int saturated = 0;
    std::unordered_set<std::uint32_t> saturated_colours;
    for (int y = image.height / 10; y < image.height * 9 / 10; ++y)
      for (int x = image.width / 10; x < image.width * 9 / 10; ++x) {
        const std::uint8_t* p = &image.rgba[(std::size_t(y) * image.width + x) * 4];
        if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) < 40) continue;
        ++saturated;
        saturated_colours.insert(std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2]);
      }
    if (saturated < 2000 || saturated_colours.size() < 500) {
      std::fprintf(stderr, "%s: no textured surface (%d saturated pixels in %zu colours)\n",
                   argv[1], saturated, saturated_colours.size());
      return 1;
    }
  }
  int warm_pixels = 0, cold_pixels = 0;
  for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
    const double r = image.rgba[i], g = image.rgba[i + 1], b = image.rgba[i + 2];
    if (r > 120 && b < 0.25 * r && g < 1.1 * r) ++warm_pixels;
    if (b > 120 && r < 0.35 * b && g < 0.5 * b) ++cold_pixels;
  }
  if (want_heat && (warm_pixels < 300 || cold_pixels < 300)) {
    std::fprintf(stderr, "%s: no weight heat map (%d warm and %d cold pixels)\n", argv[1],
                 warm_pixels, cold_pixels);
    return 1;
  }
  if (want_dialog) {
    const int rows =
        rows_with_dialog_background(image, image.height * 3 / 10, image.height * 7 / 10, 300);
    if (rows < 20) {
      std::fprintf(stderr, "%s: no dialog open (%d rows of its background in the middle)\n",
                   argv[1], rows);
      return 1;
    }
  }
  int changed_pixels = -1;
  if (other_file) {
    a3d::Image other;
    try {
      other = a3d::read_image(other_file);
    } catch (const a3d::FileError& error) {
      std::fprintf(stderr, "%s\n", error.what());
      return 1;
    }
    if (other.width != image.width || other.height != image.height) {
      std::fprintf(stderr, "%s is %dx%d but %s is %dx%d\n", argv[1], image.width, image.height,
                   other_file, other.width, other.height);
      return 1;
    }
    changed_pixels = 0;
    for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
      int largest = 0;
      for (std::size_t c = 0; c < 3; ++c)
        largest = std::max(largest, std::abs(int(image.rgba[i + c]) - int(other.rgba[i + c])));
      if (largest > 24) ++changed_pixels;
    }
    if (changed_pixels < 500) {
      std::fprintf(stderr, "%s hardly differs from %s (%d pixels changed)\n", argv[1], other_file,
                   changed_pixels);
      return 1;
    }
  }
  if (changed_pixels >= 0)
    std::printf("%s: %d pixels differ from %s\n", argv[1], changed_pixels, other_file);
  std::printf(
      "%s: %dx%d, %zu colours, viewport brightness mean %.0f deviation %.1f, %d bone pixels, %d "
      "graph pixels, %d warm and %d cold heat-map pixels, %d selection pixels, %d highlight "
      "pixels\n",
      argv[1], image.width, image.height, colours.size(), mean, deviation, bone_pixels,
      graph_pixels, warm_pixels, cold_pixels, selected_pixels, highlight_pixels);
  return 0;
}
