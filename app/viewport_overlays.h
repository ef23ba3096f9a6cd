// What the viewport can show over the mesh, by name: the one list the window's View menu, its
// scripts, `open --overlay` and the document layer read. No window: plain names.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace a3d {

// What the viewport can show over the mesh (`open --overlay`, the script's `overlay`): the
// thinned voxels, the pruned curve skeleton, the control skeleton, comparison graphs, the
// wireframe, a see-through surface, the selected joint's weights as a heat map, and the
// file's own (artist's) skeleton.
enum class Overlay { kThinned, kPruned, kControl, kGraph, kWireframe, kXray, kWeights, kArtist };
constexpr Overlay kOverlays[] = {Overlay::kThinned, Overlay::kPruned,    Overlay::kControl,
                                 Overlay::kGraph,   Overlay::kWireframe, Overlay::kXray,
                                 Overlay::kWeights, Overlay::kArtist};
const char* overlay_name(Overlay overlay);  // "thinned", "pruned", ... "artist"
// "Thinned skeleton points", "Wireframe overlay": as the View menu lists it.
const char* overlay_label(Overlay overlay);
std::optional<Overlay> parse_overlay(std::string_view name);
std::string overlay_names();  // "thinned, pruned, ..., weights or artist", for messages

}  // namespace a3d
