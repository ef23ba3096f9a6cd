#include "app/gui/render_command.h"

#include "engine/error.h"

#include "animation/clip_io.h"
#include "app/document/project.h"
#include "app/gui/render_context.h"
#include "app/gui/video_export.h"
#include "engine/media/video_encoder.h"
#include "engine/shared_library.h"
#include "engine/stop_signals.h"
#include "engine/stopwatch.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace a3d {
namespace {

// What a render works from, whether it came from a project or from files.
struct Scene {
  LoadedMesh mesh;
  std::optional<Skeleton> skeleton;
  std::optional<SkinWeights> weights;
  std::optional<Clip> clip;
  RenderSettings render;
  std::optional<CameraPose> camera;
  UpAxis up_axis = UpAxis::kY;
};

// Throws the readers' errors, each naming its file.
Scene load_scene(const RenderRequest& request, std::ostream& err) {
  Scene scene;
  if (is_project_path(request.input)) {
    LoadedProject loaded = load_project(request.input);
    for (const auto& problem : loaded.problems) err << "warning: " << problem << '\n';
    scene.mesh =
        loaded_mesh_from(ImportedScene{std::move(loaded.mesh), std::move(loaded.file_skeleton),
                                       loaded.file_up_axis, std::move(loaded.look)},
                         request.input / loaded.project.mesh_name);
    scene.up_axis = request.up.value_or(loaded.project.up_axis.value_or(scene.mesh.up_axis.axis));
    scene.skeleton = loaded.project.skeleton;
    scene.weights = loaded.project.weights;
    if (!loaded.project.clips.empty()) scene.clip = loaded.project.clips.front().clip;
    scene.render = loaded.project.render;
    scene.camera = loaded.project.camera;
    if (scene.clip && !scene.weights) {
      err << "warning: " << request.input.string()
          << ": the clip cannot move the mesh without weights; recording a turntable\n";
      scene.clip.reset();
    }
    return scene;
  }
  scene.mesh = load_mesh(request.input);
  scene.up_axis = request.up.value_or(scene.mesh.up_axis.axis);
  for (const auto& warning : scene.mesh.warnings) err << "warning: " << warning << '\n';
  if (request.skel) {
    scene.skeleton = read_skeleton(*request.skel);
    scene.weights = read_skin_weights(*request.weights, *scene.skeleton);
    if (const std::string problem =
            check_skin_weights(*scene.weights, *scene.skeleton, scene.mesh.raw.positions.size());
        !problem.empty())
      throw Error(ErrorKind::kBadInput, request.weights->string() + " does not fit " +
                                            request.input.string() + ": " + problem);
  }
  if (request.anim) {
    scene.clip = read_clip(*request.anim);
    std::vector<std::string> unknown;
    bind_clip(*scene.clip, *scene.skeleton, &unknown);
    for (const auto& name : unknown)
      err << "warning: " << request.skel->string() << " has no joint '" << name << "'\n";
  }
  if (scene.clip) {
    scene.render.first_frame = scene.clip->first_frame;
    scene.render.last_frame = scene.clip->last_frame;
    scene.render.video.frame_rate = scene.clip->frame_rate;
  } else {
    scene.render.first_frame = 1;
    scene.render.last_frame = kTurntableLastFrame;
  }
  return scene;
}

}  // namespace

int run_render(const RenderRequest& request, std::ostream& out, std::ostream& err) {
  // From the start, so a Ctrl-C at any point ends in the same clean way.
  const StopSignals stop;
  const Scene scene = load_scene(request, err);

  VideoExportJob job;
  job.mesh = &scene.mesh;
  if (scene.skeleton) job.skeleton = &*scene.skeleton;
  if (scene.weights) job.weights = &*scene.weights;
  if (scene.clip) job.clip = &*scene.clip;
  job.method = request.dual_quaternion || scene.render.dual_quaternion
                   ? SkinningMethod::kDualQuaternion
                   : SkinningMethod::kLinear;
  job.draw_skeleton = request.skeleton || scene.render.draw_skeleton;
  job.file = request.output;
  job.video = scene.render.video;
  if (request.width) job.video.width = *request.width;
  if (request.height) job.video.height = *request.height;
  if (request.frame_rate) job.video.frame_rate = *request.frame_rate;
  if (request.codec) job.video.codec = *request.codec;
  if (request.quality) job.video.quality = *request.quality;
  job.first_frame = request.first_frame.value_or(scene.render.first_frame);
  job.last_frame = request.last_frame.value_or(scene.render.last_frame);
  OrbitCamera camera;
  camera.set_up_axis(scene.up_axis);
  job.up_axis = scene.up_axis;
  if (scene.camera && !request.view && !request.up) {  // --up: the saved view may not fit
    camera.set_pose(*scene.camera);
  } else {
    if (request.view) camera.set_view(*request.view);
    camera.frame(compute_bounding_box(scene.mesh.raw.positions),
                 float(job.video.width) / float(job.video.height));
  }
  job.camera = camera.pose();
  // FFmpeg missing is not a usage error: nothing can be written (check_video_settings would
  // name it too, as a bad setting).
  try {
    list_avi_codecs();
  } catch (const SharedLibraryError& error) {
    throw Error(ErrorKind::kCannotWrite, "render: " + job.file.string() + ": " + error.what());
  }
  if (const std::string problem = job.Validate(); !problem.empty())
    throw Error(ErrorKind::kUsage, "render: " + problem);

  // Through EGL without a display, so a farm node or a container records with no X server.
  std::unique_ptr<RenderContext> context;
  try {
    context = RenderContext::open(render_platforms_for(std::getenv("DISPLAY")));
  } catch (const RenderContextError& error) {
    throw Error(error.kind(), std::string("render: ") + error.what());
  }
  err << "render: " << context->description() << std::endl;

  const Stopwatch watch;
  VideoExport video(job);
  // Progress on a terminal only: a log file gets the result line alone.
  const bool terminal = &err == &std::cerr && isatty(STDERR_FILENO);
  int reported = -1;
  while (video.step()) {
    if (const int stopped_by = stop_signal()) {
      video.cancel();
      if (terminal) err << "                \r";
      throw Error(ErrorKind::kCancelled, "render stopped by " + signal_text(stopped_by) +
                                             " after " + std::to_string(video.frames_done()) +
                                             " of " + std::to_string(video.frame_count()) +
                                             " frames; nothing was written to " +
                                             job.file.string());
    }
    const int percent = 100 * video.frames_done() / video.frame_count();
    if (terminal && percent != reported) {
      err << "recording " << percent << "%\r" << std::flush;
      reported = percent;
    }
  }
  if (terminal) err << "                \r";
  video.finish();
  const double seconds = watch.elapsed_seconds();
  const VideoExportTimings t = video.timings();
  const int frames = video.frame_count();
  out << job.file.string() << ": " << frames << " frames, " << job.video.width << "x"
      << job.video.height << " at " << job.video.frame_rate << " fps ("
      << frames / job.video.frame_rate << " s), " << job.video.codec << ", "
      << std::filesystem::file_size(job.file) << " bytes; recorded in " << seconds << " s ("
      << frames / seconds << " frames/s: pose " << t.pose_ms / frames << " ms, render "
      << t.render_ms / frames << " ms, read-back " << t.readback_ms / frames << " ms, conversion "
      << t.conversion_ms / frames << " ms, encoding " << t.encoding_ms / frames << " ms a frame)\n";
  return kExitOk;
}

}  // namespace a3d
