// Small Dear ImGui pieces the panels share: the fixed panel frame, the text colours, hover
// help, and the name/value rows of the property tables.
#pragma once

#include <imgui.h>

namespace a3d {

// Panels sit where the layout puts them; the user neither moves nor resizes them.
inline constexpr ImGuiWindowFlags kPanelFlags =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
    ImGuiWindowFlags_NoBringToFrontOnFocus;

inline const ImVec4 kWarningColor(1.0f, 0.78f, 0.35f, 1.0f);
inline const ImVec4 kErrorColor(1.0f, 0.45f, 0.40f, 1.0f);
inline const ImVec4 kMutedColor(0.62f, 0.64f, 0.68f, 1.0f);

// The next window (a dialog) opens in the middle of the screen; the user may move it after.
void center_next_window();

// A dialog of a fixed width that grows with its content: opened, centred and begun as a modal
// popup named `title`. True while it shows; the caller then ends it with EndPopup().
bool begin_fixed_width_dialog(const char* title, float width);

// A dialog's Close button, Escape alike: clears `open` and closes the popup.
void dialog_close_button(bool& open);

// A panel's place in the window, in screen pixels.
struct Rect {
  ImVec2 pos, size;
};

// ImGui::Begin for a panel at `rect`; End it whatever this returns, as for ImGui::Begin.
bool begin_panel(const char* name, const Rect& rect, ImGuiWindowFlags extra = 0);

// `text`, wrapped, while the pointer rests on the last item (disabled items too).
void tooltip(const char* text);

// A property's name, dim, with its value to follow on the same line at a fixed indent.
void property_label(const char* name);

// Names left, values right, the split fixed so tables never squeeze their names. End it with
// ImGui::EndTable when it returns true.
bool begin_two_column_table(const char* id);

}  // namespace a3d
