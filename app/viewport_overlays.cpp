#include "app/viewport_overlays.h"

#include <iterator>

namespace a3d {

const char* overlay_name(Overlay overlay) {
  switch (overlay) {
    case Overlay::kThinned:
      return "thinned";
    case Overlay::kPruned:
      return "pruned";
    case Overlay::kControl:
      return "control";
    case Overlay::kGraph:
      return "graph";
    case Overlay::kWireframe:
      return "wireframe";
    case Overlay::kXray:
      return "xray";
    case Overlay::kWeights:
      return "weights";
    case Overlay::kArtist:
      return "artist";
  }
  return "control";
}

const char* overlay_label(Overlay overlay) {
  switch (overlay) {
    case Overlay::kThinned:
      return "Thinned skeleton points";
    case Overlay::kPruned:
      return "Pruned skeleton points";
    case Overlay::kControl:
      return "Control skeleton";
    case Overlay::kGraph:
      return "Comparison graphs";
    case Overlay::kWireframe:
      return "Wireframe overlay";
    case Overlay::kXray:
      return "X-ray surface";
    case Overlay::kWeights:
      return "Weight heat map";
    case Overlay::kArtist:
      return "Artist skeleton (the file's own)";
  }
  return "Control skeleton";
}

std::optional<Overlay> parse_overlay(std::string_view name) {
  for (const Overlay overlay : kOverlays)
    if (name == overlay_name(overlay)) return overlay;
  return std::nullopt;
}

std::string overlay_names() {
  std::string names;
  const std::size_t count = std::size(kOverlays);
  for (std::size_t i = 0; i < count; ++i)
    names.append(i == 0 ? "" : i + 1 == count ? " or " : ", ").append(overlay_name(kOverlays[i]));
  return names;
}

}  // namespace a3d
