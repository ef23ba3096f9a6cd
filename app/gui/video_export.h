// Recording an AVI preview: the model rendered off screen frame by frame (posed by its clip,
// or turning once around on a turntable when it has none) and encoded on a worker thread.
//
// VideoExport runs a frame per step(), so the window can record without freezing (a few steps
// a frame, then redraw) and the command line can simply loop. It needs the OpenGL context of
// the thread that made it for its whole life. A cancelled or failed export leaves nothing
// under the chosen name (see engine/media/video_encoder.h).
#pragma once

#include "animation/clip.h"
#include "animation/skinning.h"
#include "engine/camera.h"
#include "engine/loaded_mesh.h"
#include "engine/media/video_encoder.h"
#include "engine/render/scene_renderer.h"
#include "skeleton/skeleton.h"

#include <filesystem>
#include <memory>
#include <string>

namespace a3d {

struct VideoExportJob {
  // The scene. The pointers must outlive the export; skeleton, weights and clip may be null
  // (no clip: a turntable over the frame range).
  const LoadedMesh* mesh = nullptr;
  const Skeleton* skeleton = nullptr;
  const SkinWeights* weights = nullptr;
  const Clip* clip = nullptr;
  SkinningMethod method = SkinningMethod::kLinear;
  CameraPose camera;            // where the camera starts (a turntable orbits from here)
  UpAxis up_axis = UpAxis::kY;  // the mesh axis the picture stands up, as in the viewport
  ViewportStyle style;          // grid, x-ray, wireframe as in the viewport
  bool draw_skeleton = false;   // the control skeleton over the surface

  // The video.
  std::filesystem::path file;
  VideoSettings video;
  int first_frame = 1;  // inclusive
  int last_frame = 48;

  std::string Validate() const;  // empty when it can run, else what is wrong, in words
};

struct VideoExportTimings {
  double pose_ms = 0.0;      // clip evaluation and skinning
  double render_ms = 0.0;    // drawing into the off-screen framebuffer
  double readback_ms = 0.0;  // pixels back from the GPU
  double conversion_ms = 0.0;
  double encoding_ms = 0.0;
};

class VideoExport {
 public:
  // Throws a3d::Error (usage) when Validate() fails, VideoError when the file or codec
  // cannot be opened.
  explicit VideoExport(const VideoExportJob& job);
  ~VideoExport();  // cancels an unfinished export
  VideoExport(const VideoExport&) = delete;
  VideoExport& operator=(const VideoExport&) = delete;

  // Renders and queues the next frame; false once every frame is queued.
  bool step();
  // Waits for the encoder and moves the file into place. Throws VideoError.
  void finish();
  void cancel();

  int frames_done() const;
  int frame_count() const;
  // Meaningful after finish(); the encoder's phases are measured on its own thread.
  VideoExportTimings timings() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace a3d
