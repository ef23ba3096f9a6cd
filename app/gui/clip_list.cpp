#include "app/gui/clip_list.h"

#include "app/gui/application.h"

#include <algorithm>
#include <functional>

namespace a3d {
namespace {

bool refuse(AppState& state, const std::string& message) {
  state.log.error(message);
  return false;
}

bool valid_clip(AppState& state, int index, const std::string& what) {
  if (!state.document) return refuse(state, "Cannot " + what + ": no model is open");
  if (index >= 0 && index < int(state.document->clips.size())) return true;
  return refuse(state, "Cannot " + what + ": the document has no clip " + std::to_string(index));
}

// One clip-list edit: `change` makes it on the document and says which clip is active after
// (and at which frame); it is recorded as one step.
void edit_clips(AppState& state, const std::string& name,
                const std::function<void(Document&, int& active, double& frame)>& change) {
  Document& document = *state.document;
  ClipListSnapshot before = snapshot_clip_list(document);
  int active = document.active_clip;
  double frame = document.animation ? document.animation->frame : 1.0;
  change(document, active, frame);
  make_clip_active(document, active, frame);
  document.history.push(
      make_clip_list_change(name, std::move(before), snapshot_clip_list(document)));
  state.log.info(name);
  rebind_animation(state);
}

}  // namespace

std::string unique_clip_name(const Document& document, const std::string& wanted) {
  std::vector<std::string> taken;
  for (const DocumentClip& clip : document.clips) taken.push_back(clip.name);
  return unique_clip_name(taken, wanted);
}

int find_clip(const Document& document, const std::string& name) {
  for (std::size_t c = 0; c < document.clips.size(); ++c)
    if (document.clips[c].name == name) return int(c);
  return -1;
}

bool add_clip(AppState& state, DocumentClip clip, const std::string& edit) {
  if (!state.document || !state.document->rig)
    return refuse(state, "Cannot add the clip '" + clip.name +
                             "': there is no skeleton to move (rig the model first)");
  if (!clip.clip) clip.clip = std::make_shared<Clip>();
  edit_clips(state, edit, [&](Document& document, int& active, double& frame) {
    clip.name = unique_clip_name(document, clip.name);
    frame = clip.clip->first_frame;
    document.clips.push_back(std::move(clip));
    active = int(document.clips.size()) - 1;
  });
  return true;
}

bool replace_active_clip(AppState& state, Clip clip, const std::filesystem::path& file,
                         const std::string& edit) {
  if (!state.document || state.document->active_clip < 0)
    return refuse(state, "Cannot " + edit + ": there is no clip to replace");
  edit_clips(state, edit, [&](Document& document, int& active, double& frame) {
    DocumentClip& replaced = document.clips[std::size_t(active)];
    frame = clip.first_frame;
    // A new object: the clip before is kept, whole, by the history's snapshot.
    replaced.clip = std::make_shared<Clip>(std::move(clip));
    replaced.file = file;
  });
  return true;
}

bool switch_clip(AppState& state, int index) {
  if (!valid_clip(state, index, "switch clips")) return false;
  if (index == state.document->active_clip) return true;
  edit_clips(state, "Switch to clip " + state.document->clips[std::size_t(index)].name,
             [&](Document& document, int& active, double& frame) {
               active = index;
               frame = document.clips[std::size_t(index)].clip->first_frame;
             });
  return true;
}

bool rename_clip(AppState& state, int index, const std::string& name) {
  if (!valid_clip(state, index, "rename the clip")) return false;
  Document& document = *state.document;
  const std::string old = document.clips[std::size_t(index)].name;
  if (name.empty()) return refuse(state, "Cannot rename clip '" + old + "': the name is empty");
  if (name == old) return true;
  if (find_clip(document, name) >= 0)
    return refuse(state,
                  "Cannot rename clip '" + old + "' to '" + name + "': another clip has that name");
  edit_clips(state, "Rename clip " + old + " to " + name,
             [&](Document& d, int&, double&) { d.clips[std::size_t(index)].name = name; });
  return true;
}

bool duplicate_clip(AppState& state, int index) {
  if (!valid_clip(state, index, "duplicate the clip")) return false;
  const DocumentClip& source = state.document->clips[std::size_t(index)];
  DocumentClip copy{unique_clip_name(*state.document, source.name + " copy"),
                    std::make_shared<Clip>(*source.clip),
                    {}};
  return add_clip(state, std::move(copy), "Duplicate clip " + source.name);
}

bool delete_clip(AppState& state, int index) {
  if (!valid_clip(state, index, "delete the clip")) return false;
  edit_clips(state, "Delete clip " + state.document->clips[std::size_t(index)].name,
             [&](Document& document, int& active, double& frame) {
               document.clips.erase(document.clips.begin() + index);
               if (active > index || (active == index && active > 0)) --active;
               if (active >= int(document.clips.size())) active = int(document.clips.size()) - 1;
               if (active >= 0) frame = document.clips[std::size_t(active)].clip->first_frame;
             });
  return true;
}

bool set_document_clips(AppState& state, std::vector<ProjectClip> clips,
                        const std::filesystem::path& folder) {
  if (!state.document) return false;
  Document& document = *state.document;
  document.clips.clear();
  document.active_clip = -1;
  document.animation.reset();
  document.history.clear();  // its steps were of the clips these replace
  if (clips.empty()) return true;
  if (!document.rig) return false;
  for (ProjectClip& clip : clips) {
    const std::string name = unique_clip_name(document, clip.name);
    document.clips.push_back(
        {name, std::make_shared<Clip>(std::move(clip.clip)), folder / (name + ".a3d")});
  }
  make_clip_active(document, 0, document.clips.front().clip->first_frame);
  document.animation->playing = true;
  rebind_animation(state);
  return true;
}

std::vector<ProjectClip> document_project_clips(const Document& document) {
  std::vector<ProjectClip> clips;
  for (const DocumentClip& clip : document.clips) clips.push_back({clip.name, *clip.clip});
  return clips;
}

}  // namespace a3d
