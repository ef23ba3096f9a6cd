#include "app/gui/library_panel.h"

#include "app/document/library_store.h"
#include "app/gui/application.h"
#include "engine/media/thumbnail.h"
#include "skeleton/shape_descriptor.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

namespace a3d {
namespace {

constexpr std::size_t kMatchesShown = 6;  // rows of the panel's table

std::string library_location(const AppState& state) {
  return state.library.library.empty() ? default_library_path().string() : state.library.library;
}

// The store at `location`; the default file's folder is made on first use.
std::unique_ptr<LibraryStore> open_location(const std::string& location) {
  if (location.empty()) throw LibraryStoreError("no library file (HOME is not set)");
  if (!is_postgresql_location(location)) {
    std::error_code ignored;
    std::filesystem::create_directories(std::filesystem::path(location).parent_path(), ignored);
  }
  return open_library_store(location);
}

}  // namespace

bool library_busy(const AppState& state) {
  return state.library.worker.running() || state.library.shared != nullptr;
}

float library_progress(const AppState& state) {
  return state.library.shared ? state.library.shared->progress.load(std::memory_order_relaxed)
                              : 0.0f;
}

bool start_library_match(AppState& state) {
  if (!state.document || library_busy(state)) return false;
  LibrarySession& library = state.library;
  library.shared = std::make_shared<LibrarySession::Shared>();
  library.kind = LibrarySession::Kind::kMatch;
  library.document_revision = state.document_revision;
  library.message =
      "Matching against " + library_location_for_display(library_location(state)) + "...";
  // The worker gets its own copy of the mesh: the user may open another file meanwhile.
  library.worker.start([shared = library.shared, mesh = state.document->mesh.raw,
                        location = library_location(state)](const std::atomic<bool>&) {
    try {
      const std::unique_ptr<LibraryStore> store = open_location(location);
      // Only the models that can reach the panel's rows or the decision are read in full.
      StorePlan matched = plan_from_store(*store, compute_shape_descriptor(mesh), LibraryParams{},
                                          {kMatchesShown}, &mesh);
      shared->entries = std::move(matched.pruned.entries);
      shared->models = matched.models;
      for (const LibraryEntry& entry : shared->entries)
        if (const auto png = store->thumbnail(entry.id))
          if (auto image = decode_image(png->data(), png->size()))
            shared->thumbnails.emplace(entry.id, std::move(*image));
      shared->plan = std::move(matched.pruned.plan);
    } catch (const std::exception& error) {
      shared->error = error.what();
    }
  });
  return true;
}

bool use_library_match(AppState& state, std::size_t rank) {
  LibrarySession& library = state.library;
  if (!state.document || library_busy(state) || !library.plan ||
      library.matched_revision != state.document_revision || rank >= library.plan->ranked.size())
    return false;
  const LibraryMatch& match = library.plan->ranked[rank];
  const LibraryEntry& entry = library.entries[match.entry];
  library.shared = std::make_shared<LibrarySession::Shared>();
  library.kind = LibrarySession::Kind::kUse;
  library.document_revision = state.document_revision;
  library.message = "Placing " + entry.name + "'s skeleton and computing weights...";
  // Only the chosen entry, and thresholds that make its similarity a reuse: the user's pick,
  // through the same job `animate3d library rig` runs.
  LibraryParams params;
  params.reuse_threshold = std::clamp(match.similarity, 1e-6, 1.0);
  params.average_threshold = params.reuse_threshold;
  library.worker.start([shared = library.shared, mesh = state.document->mesh.raw,
                        entries = std::vector<LibraryEntry>{entry}, params,
                        rig = state.rig_params](const std::atomic<bool>& cancel) {
    try {
      const LibraryRigJob job{&mesh, &entries, params, rig};
      Progress progress;
      progress.cancel_requested = &cancel;
      progress.on_update = [&shared](float fraction) {
        shared->progress.store(fraction, std::memory_order_relaxed);
      };
      shared->rig = job.Run(progress);
    } catch (const Cancelled&) {
      shared->cancelled = true;
    } catch (const std::exception& error) {
      shared->error = error.what();
    }
  });
  return true;
}

void collect_library_task(AppState& state) {
  LibrarySession& library = state.library;
  if (!library.worker.finished()) return;
  library.worker.join();
  const std::shared_ptr<LibrarySession::Shared> shared = std::exchange(library.shared, nullptr);
  if (!shared) return;
  if (!shared->error.empty()) {
    library.message = "Skeleton library: " + shared->error;
    state.log.error(library.message);
    return;
  }
  if (shared->cancelled) {
    library.message = "Cancelled; the rig that was there stays.";
    return;
  }
  if (!state.document || library.document_revision != state.document_revision) {
    library.message.clear();
    return;  // for a model that is no longer open
  }
  if (library.kind == LibrarySession::Kind::kMatch) {
    library.entries = std::move(shared->entries);
    library.plan = std::move(shared->plan);
    library.thumbnails = std::move(shared->thumbnails);
    library.textures.clear();
    library.matched_revision = library.document_revision;
    library.message =
        library.plan->ranked.empty()
            ? "The library is empty: rig a model and add it (animate3d library add)."
            : std::string(library_action_name(library.plan->action)) + ": " + library.plan->reason;
    state.log.info("Skeleton library: " + std::to_string(shared->models) + " models (" +
                   std::to_string(library.entries.size()) + " compared in full); " +
                   library.message);
    return;
  }
  LibraryRigResult& result = *shared->rig;
  const std::string source = result.computed ? "the pipeline" : "the skeleton library";
  if (install_rig(state, std::move(result.skeleton), std::move(result.weights),
                  state.document->mesh.file.filename().string() + " (" + source + ")")) {
    state.document->rig_file.clear();
    library.message = std::string(result.computed ? "Computed" : "Placed from the library") + ": " +
                      result.plan.reason;
    state.log.info(library.message);
  }
}

void draw_library_section(AppState& state) {
  LibrarySession& library = state.library;
  const bool busy = library_busy(state) || rig_running(state);
  ImGui::BeginDisabled(!state.document || busy);
  if (ImGui::Button("Find similar", ImVec2(-1, 0))) start_library_match(state);
  ImGui::EndDisabled();
  ImGui::BeginDisabled(!state.document || !state.document->rig || busy);
  if (ImGui::Button("Add this rig to the library", ImVec2(-1, 0))) add_to_library(state);
  ImGui::EndDisabled();
  if (library_busy(state) && library.kind == LibrarySession::Kind::kUse)
    ImGui::ProgressBar(library_progress(state), ImVec2(-1, 0));
  if (!library.message.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("%s", library.message.c_str());
    ImGui::PopTextWrapPos();
  }
  if (!library.plan || library.matched_revision != state.document_revision) return;
  const LibraryPlan& plan = *library.plan;
  if (ImGui::BeginTable("matches", 5, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    for (std::size_t r = 0; r < plan.ranked.size() && r < kMatchesShown; ++r) {
      const LibraryEntry& entry = library.entries[plan.ranked[r].entry];
      ImGui::PushID(int(r));
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      // The model's picture, where the library has one (added from this version on).
      if (const auto picture = library.thumbnails.find(entry.id);
          picture != library.thumbnails.end()) {
        auto& texture = library.textures[entry.id];
        if (!texture) texture = std::make_unique<Texture>(picture->second);
        ImGui::Image(reinterpret_cast<ImTextureID>(std::intptr_t(texture->id())), ImVec2(48, 48));
      } else {
        ImGui::Dummy(ImVec2(48, 48));
      }
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(entry.name.c_str());
      ImGui::TableNextColumn();
      ImGui::TextDisabled("%zu joints", entry.skeleton.joints.size());
      ImGui::TableNextColumn();
      ImGui::Text("%.3f", plan.ranked[r].similarity);
      ImGui::TableNextColumn();
      ImGui::BeginDisabled(busy);
      if (ImGui::SmallButton("Use")) use_library_match(state, r);
      ImGui::EndDisabled();
      ImGui::PopID();
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("Decision: %s", library_action_name(plan.action));
  ImGui::BeginDisabled(busy);
  if (ImGui::Button("Rig from scratch", ImVec2(-1, 0))) start_rig(state);
  ImGui::EndDisabled();
}

bool add_to_library(AppState& state) {
  if (!state.document || !state.document->rig) return false;
  const Document& document = *state.document;
  try {
    const std::unique_ptr<LibraryStore> store = open_location(library_location(state));
    LibraryModel model;
    model.name = document.mesh.file.stem().string();
    model.source = document.mesh.file.string();
    model.descriptor = compute_shape_descriptor(document.mesh.raw);
    model.unit_skeleton = normalize_skeleton(document.rig->skeleton, model.descriptor);
    model.vertices = int(document.mesh.raw.positions.size());
    model.triangles = int(document.mesh.raw.triangles.size());
    model.thumbnail = encode_png(render_thumbnail(document.mesh.raw, document.up_axis.axis));
    const std::int64_t id = store->add(model);  // with its picture, in one transaction
    state.library.message =
        "Added #" + std::to_string(id) + " '" + model.name + "' to " + store->location();
    state.log.info(state.library.message);
    state.library.plan.reset();  // a new match will see it
    return true;
  } catch (const std::exception& error) {
    state.library.message = error.what();
    state.log.error(std::string("Cannot add to the library: ") + error.what());
    return false;
  }
}

}  // namespace a3d
