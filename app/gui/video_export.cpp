#include "app/gui/video_export.h"

#include "engine/error.h"

#include "animation/pose.h"
#include "app/gui/viewport_uploads.h"
#include "engine/render/framebuffer.h"
#include "engine/render/gl.h"
#include "engine/render/skeleton_renderer.h"
#include "engine/stopwatch.h"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace a3d {
namespace {

constexpr std::size_t kQueuedFrames = 3;  // enough to overlap drawing with encoding

}  // namespace

std::string VideoExportJob::Validate() const {
  if (!mesh) return "no model to record";
  if (const std::string problem = check_video_settings(video); !problem.empty()) return problem;
  if (last_frame < first_frame) return "the frame range ends before it starts";
  if (last_frame - first_frame + 1 > 100000) return "more than 100000 frames";
  if (clip && (!skeleton || !weights)) return "an animation needs its skeleton and weights";
  if (weights && weights->vertices.size() != mesh->raw.positions.size())
    return "the weights are for a mesh of " + std::to_string(weights->vertices.size()) +
           " vertices, this one has " + std::to_string(mesh->raw.positions.size());
  if (file.empty()) return "no file to write";
  return {};
}

struct VideoExport::State {
  VideoExportJob job;
  BoundClip bound;
  Pose pose;
  OrbitCamera camera;
  Framebuffer framebuffer{4};
  SceneRenderer scene;
  SkeletonRenderer skeleton_renderer;
  std::unique_ptr<VideoEncoder> encoder;
  int next = 0;
  VideoExportTimings timings;

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::vector<std::uint8_t>> queue;
  bool closing = false;   // no more frames will come
  bool stopping = false;  // drop what is queued
  std::string error;
  std::thread worker;

  void encode_queued() {
    for (;;) {
      std::vector<std::uint8_t> frame;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return stopping || closing || !queue.empty(); });
        if (stopping || (queue.empty() && closing)) return;
        frame = std::move(queue.front());
        queue.pop_front();
      }
      changed.notify_all();
      try {
        encoder->add_frame(frame.data());
      } catch (const std::exception& e) {
        std::lock_guard lock(mutex);
        error = e.what();
        stopping = true;
        changed.notify_all();
        return;
      }
    }
  }

  void stop_worker(bool drop) {
    {
      std::lock_guard lock(mutex);
      closing = true;
      stopping = stopping || drop;
    }
    changed.notify_all();
    if (worker.joinable()) worker.join();
  }
};

VideoExport::VideoExport(const VideoExportJob& job) : state_(std::make_unique<State>()) {
  if (const std::string problem = job.Validate(); !problem.empty())
    throw Error(ErrorKind::kUsage, problem);
  State& s = *state_;
  s.job = job;
  s.camera.set_up_axis(job.up_axis);
  s.camera.set_pose(job.camera);
  if (job.clip) s.bound = bind_clip(*job.clip, *job.skeleton);
  s.scene.set_mesh(job.mesh->mesh, !job.mesh->raw.colors.empty());
  s.scene.set_look(surface_look(*job.mesh));  // for a style in material shading
  s.scene.set_up_axis(job.up_axis);
  s.encoder = std::make_unique<VideoEncoder>(job.file, job.video);
  s.worker = std::thread([&s] { s.encode_queued(); });
}

VideoExport::~VideoExport() {
  if (state_ && state_->encoder) cancel();
}

int VideoExport::frame_count() const {
  return state_->job.last_frame - state_->job.first_frame + 1;
}

int VideoExport::frames_done() const {
  return state_->next;
}

bool VideoExport::step() {
  State& s = *state_;
  const VideoExportJob& job = s.job;
  if (s.next >= frame_count()) return false;
  {
    std::lock_guard lock(s.mutex);
    if (!s.error.empty()) throw VideoError(s.error);
  }
  const int frame = job.first_frame + s.next;
  const int width = job.video.width, height = job.video.height;

  Stopwatch watch;  // each stage in turn
  std::vector<glm::dvec3> joints;
  if (job.skeleton) {
    joints.resize(job.skeleton->joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j) joints[j] = job.skeleton->joints[j].position;
  }
  if (job.clip) {
    evaluate_pose(s.bound, frame, s.pose);
    const auto transforms = compute_skinning_transforms(*job.skeleton, s.pose);
    joints = posed_joint_positions(*job.skeleton, s.pose);
    const auto raw = skin_positions(job.mesh->raw.positions, *job.weights, transforms, job.method);
    std::vector<glm::vec3> positions;
    positions.reserve(job.mesh->raw_vertex_of.size());
    for (const int v : job.mesh->raw_vertex_of) positions.push_back(raw[std::size_t(v)]);
    s.scene.update_positions(positions);
  } else {
    // A turntable: one turn over the range, starting where the camera was.
    CameraPose pose = job.camera;
    pose.yaw += 6.283185307179586f * float(s.next) / float(frame_count());
    s.camera.set_pose(pose);
  }
  s.timings.pose_ms += watch.lap_ms();

  s.framebuffer.begin(width, height);
  s.scene.draw(s.camera, width, height, job.style);
  if (job.draw_skeleton && job.skeleton) {
    SkeletonDrawing drawing;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      drawing.joints.emplace_back(joints[j]);
      drawing.parents.push_back(job.skeleton->joints[j].parent);
    }
    drawing.joint_radius = 0.006f * compute_bounding_box(job.mesh->raw.positions).diagonal();
    s.skeleton_renderer.set_skeleton(drawing);
    s.skeleton_renderer.draw(s.camera, width, height, SkeletonOverlayStyle{});
  }
  s.framebuffer.end();
  glFinish();  // so the drawing's cost is counted here, not in the read-back
  s.timings.render_ms += watch.lap_ms();

  Image image = s.framebuffer.read_image();
  s.timings.readback_ms += watch.lap_ms();

  {
    std::unique_lock lock(s.mutex);
    s.changed.wait(lock, [&] { return s.queue.size() < kQueuedFrames || s.stopping; });
    if (!s.error.empty()) throw VideoError(s.error);
    s.queue.push_back(std::move(image.rgba));
  }
  s.changed.notify_all();
  ++s.next;
  return s.next < frame_count();
}

void VideoExport::finish() {
  State& s = *state_;
  while (step()) {
  }
  s.stop_worker(false);
  if (!s.error.empty()) {
    s.encoder->abort();
    s.encoder.reset();
    throw VideoError(s.error);
  }
  s.encoder->finish();
  s.timings.conversion_ms = s.encoder->timings().conversion_ms;
  s.timings.encoding_ms = s.encoder->timings().encoding_ms;
  s.encoder.reset();
}

void VideoExport::cancel() {
  State& s = *state_;
  s.stop_worker(true);
  if (s.encoder) s.encoder->abort();
  s.encoder.reset();
}

VideoExportTimings VideoExport::timings() const {
  return state_->timings;
}

}  // namespace a3d
