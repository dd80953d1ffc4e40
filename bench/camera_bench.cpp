// hilsim-bench-camera: frames/s of one camera rendering worlds/landing.xml
// offscreen (EGL; Mesa llvmpipe on a CPU-only machine), per resolution, with
// and without shadows and depth — render + readback, as a frame costs the
// render thread. Prints a Markdown table (docs/performance.md).
//   hilsim-bench-camera [--seconds S]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "math/rotation.h"
#include "render/renderer.h"
#include "world/world.h"

int main(int argc, char** argv) {
  using namespace hilsim;
  double seconds = 2.0;
  if (argc == 3 && std::string(argv[1]) == "--seconds") seconds = std::atof(argv[2]);
  world::WorldConfig wc;
  wc.file = world::find_world_file("landing.xml", "");
  world::VehicleEntry e;
  e.name = "cam";
  e.shape = sim::load_collision_shape("x500");
  e.initial.p_ned_m = Vec3(-2, -6, -12);
  const world::World w(wc, {e});
  render::GlContext gl;
  render::SceneRenderer renderer(w, 1280, 720);
  std::printf("renderer: %s\n\n", gl.renderer_name().c_str());
  std::printf("| resolution | depth | frames/s | ms/frame |\n|---|---|---|---|\n");
  const int sizes[][2] = {{320, 240}, {400, 300}, {640, 480}, {1280, 720}};
  for (const auto& sz : sizes) {
    for (bool depth : {false, true}) {
      render::CameraConfig c;
      c.width = sz[0];
      c.height = sz[1];
      c = render::with_fov(c, 60.0);
      c.stabilized = true;
      c.depth = depth ? render::DepthFormat::kFloat32 : render::DepthFormat::kNone;
      render::Frame f;
      sim::RigidBodyState x;
      x.p_ned_m = e.initial.p_ned_m;
      int n = 0;
      const auto t0 = std::chrono::steady_clock::now();
      double el = 0;
      while (el < seconds) {
        x.q_ned_body = quat_from_euler({0.02 * std::sin(n * 0.1), 0.02 * std::cos(n * 0.1), 0.01 * n});
        renderer.render(c, 0, 0, static_cast<TimeNs>(n) * 66666667, x, f);
        ++n;
        el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
      std::printf("| %dx%d | %s | %.1f | %.2f |\n", sz[0], sz[1], depth ? "float32" : "—", n / el, 1e3 * el / n);
      std::fflush(stdout);
    }
  }
  return 0;
}
