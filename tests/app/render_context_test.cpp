// The off-screen OpenGL context of `animate3d render`: which platforms a machine with and
// without a display tries, that each EGL platform gives a 3.3 core context libGL draws
// through, that both draw the same picture of a real mesh, and that a dead display is named in
// the error. Needs no X server: EGL's platforms work with DISPLAY unset.
#include "app/gui/render_context.h"

#include "engine/camera.h"
#include "engine/loaded_mesh.h"
#include "engine/render/framebuffer.h"
#include "engine/render/gl.h"
#include "engine/render/scene_renderer.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <optional>
#include <string>

namespace a3d {
namespace {

// The elephant drawn as `render` draws a frame: its own framebuffer, the framed camera.
Image draw_elephant(int width, int height) {
  const LoadedMesh mesh = load_mesh(test::test_mesh("elephant.off"));
  SceneRenderer scene;
  scene.set_mesh(mesh.mesh, !mesh.raw.colors.empty());
  scene.set_up_axis(mesh.up_axis.axis);
  OrbitCamera camera;
  camera.set_up_axis(mesh.up_axis.axis);
  camera.frame(compute_bounding_box(mesh.raw.positions), float(width) / float(height));
  Framebuffer framebuffer{4};
  framebuffer.begin(width, height);
  scene.draw(camera, width, height, ViewportStyle{});
  framebuffer.end();
  return framebuffer.read_image();
}

// Pixels whose colour differs from the top-left corner's (the background there).
int pixels_unlike_the_corner(const Image& image) {
  int count = 0;
  for (std::size_t i = 0; i < image.rgba.size(); i += 4)
    for (std::size_t c = 0; c < 3; ++c)
      if (std::abs(int(image.rgba[i + c]) - int(image.rgba[c])) > 8) {
        ++count;
        break;
      }
  return count;
}

double mean_absolute_difference(const Image& a, const Image& b) {
  REQUIRE(a.rgba.size() == b.rgba.size());
  double sum = 0.0;
  std::size_t values = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) {
    if (i % 4 == 3) continue;  // alpha: opaque on both
    sum += std::abs(int(a.rgba[i]) - int(b.rgba[i]));
    ++values;
  }
  return sum / double(values);
}

// Sets an environment variable for one scope, restoring what was there.
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnvironment() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST_CASE("render tries GLX first under X and EGL alone without a display") {
  using P = RenderPlatform;
  const std::vector<P> egl = {P::kEglSurfaceless, P::kEglDevice};
  CHECK(render_platforms_for(nullptr) == egl);
  CHECK(render_platforms_for("") == egl);
  const std::vector<P> x = {P::kGlx, P::kEglSurfaceless, P::kEglDevice};
  CHECK(render_platforms_for(":0") == x);
  CHECK(render_platforms_for("localhost:10.0") == x);
}

TEST_CASE("each EGL platform gives a current OpenGL 3.3 core context, and they draw alike") {
  // Software on both, as a machine with no GPU has it, so the pictures can be compared.
  const ScopedEnvironment software("LIBGL_ALWAYS_SOFTWARE", "1");
  std::optional<Image> surfaceless_picture;
  for (const RenderPlatform platform :
       {RenderPlatform::kEglSurfaceless, RenderPlatform::kEglDevice}) {
    CAPTURE(render_platform_name(platform));
    const auto context = RenderContext::open({platform});
    REQUIRE(context);
    CHECK(context->platform() == platform);
    const std::string& description = context->description();
    CAPTURE(description);
    CHECK(description.rfind("OpenGL through EGL (", 0) == 0);
    CHECK(description.find(platform == RenderPlatform::kEglSurfaceless
                               ? "(surfaceless)"
                               : "(device 1 of ") != std::string::npos);
    GLint major = 0, minor = 0, profile = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    CHECK(major * 10 + minor >= 33);
    CHECK((profile & GL_CONTEXT_CORE_PROFILE_BIT) != 0);

    const Image picture = draw_elephant(160, 120);
    CHECK(glGetError() == GL_NO_ERROR);
    REQUIRE(picture.width == 160);
    REQUIRE(picture.height == 120);
    // The elephant covers a good part of the framed picture; a context libGL did not reach
    // would leave it all one colour.
    CHECK(pixels_unlike_the_corner(picture) > 160 * 120 / 10);
    if (!surfaceless_picture)
      surfaceless_picture = picture;
    else
      CHECK(mean_absolute_difference(*surfaceless_picture, picture) <= 2.0);
  }
}

TEST_CASE("a display that cannot be opened is named in the error, and EGL takes over") {
  // No X server answers on display 65000 (its socket would be /tmp/.X11-unix/X65000).
  const ScopedEnvironment dead("DISPLAY", ":65000");
  try {
    RenderContext::open({RenderPlatform::kGlx});
    FAIL("a context on a display that is not there");
  } catch (const RenderContextError& error) {
    CHECK(error.kind() == ErrorKind::kCannotWrite);
    CHECK(std::string(error.what()).find("cannot start OpenGL off screen: GLX: ") == 0);
  }
  // With the fallbacks a stale DISPLAY still records, and the log line says why GLX was not used.
  const auto context = RenderContext::open(render_platforms_for(":65000"));
  CHECK(context->platform() == RenderPlatform::kEglSurfaceless);
  CHECK(context->description().find("(GLX: ") != std::string::npos);
}

TEST_CASE("an empty list of platforms is an error, not a crash") {
  CHECK_THROWS_AS(RenderContext::open({}), RenderContextError);
}

}  // namespace
}  // namespace a3d
