#include "render/renderer.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "io_free_clock.h"
#include "math/random.h"
#include "math/rotation.h"
#include "render/lens.h"
#include "render/lighting.h"

namespace hilsim::render {
namespace {

Quat mj_quat(const Mat3& R_enu) {
  Quat q(R_enu);
  q.normalize();
  return q;
}

}  // namespace

GlContext::GlContext() {
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  EGLDisplay dpy = EGL_NO_DISPLAY;
  // a GPU's EGL device first when the driver has one, else Mesa's surfaceless platform
  if (get_display) dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  EGLint major = 0, minor = 0;
  if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor))
    throw RenderError("render: no EGL display (install libegl-mesa0 and libgl1-mesa-dri for software rendering)");
  if (!eglBindAPI(EGL_OPENGL_API)) throw RenderError("render: this EGL has no desktop OpenGL");
  const EGLint attrs[] = {
      EGL_SURFACE_TYPE,    EGL_PBUFFER_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_DEPTH_SIZE, 24,
      EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,  EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n = 0;
  eglChooseConfig(dpy, attrs, &config, 1, &n);
  EGLContext ctx = eglCreateContext(dpy, n > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, nullptr);
  if (ctx == EGL_NO_CONTEXT)
    throw RenderError("render: cannot create an OpenGL context (EGL error " + std::to_string(eglGetError()) + ")");
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    eglDestroyContext(dpy, ctx);
    throw RenderError("render: cannot make the OpenGL context current (surfaceless EGL missing?)");
  }
  display_ = dpy;
  context_ = ctx;
  if (const GLubyte* r = glGetString(GL_RENDERER)) renderer_ = reinterpret_cast<const char*>(r);
}

GlContext::~GlContext() {
  if (display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(display_, context_);
  }
}

struct SceneRenderer::Impl {
  const world::World& world;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext context;
  std::vector<float> raw_depth;
  std::vector<std::uint8_t> rgb_up;  // bottom-up as MuJoCo reads it
  std::uint64_t frames = 0;
  // distorted cameras: the pinhole image and its remap, per (vehicle, camera)
  struct Lens {
    std::size_t vehicle = 0;
    std::uint16_t camera = 0;
    CameraConfig made_for;
    LensRemap remap;
  };
  std::vector<Lens> lenses;
  std::vector<std::uint8_t> pinhole_rgb;
  std::vector<float> pinhole_depth;

  const LensRemap& lens(const CameraConfig& c, std::size_t vehicle, std::uint16_t camera_index) {
    const auto same = [&](const CameraConfig& a) {
      return a.width == c.width && a.height == c.height && a.fx == c.fx && a.fy == c.fy && a.cx == c.cx &&
             a.cy == c.cy && a.distortion == c.distortion;
    };
    for (Lens& l : lenses)
      if (l.vehicle == vehicle && l.camera == camera_index) {
        if (!same(l.made_for)) l.made_for = c, l.remap = make_lens_remap(c);
        return l.remap;
      }
    lenses.push_back(Lens{vehicle, camera_index, c, make_lens_remap(c)});
    return lenses.back().remap;
  }

  explicit Impl(const world::World& w) : world(w) {}
  // the scene as posed, from a pinhole camera at pos looking along fwd (ENU):
  // rgb top row first, depth (when given) in metres along the optical axis
  void draw(const CameraConfig& c, const Vec3& pos, const Vec3& fwd, const Vec3& up, std::vector<std::uint8_t>& rgb,
            std::vector<float>* depth_m);
};

void SceneRenderer::Impl::draw(const CameraConfig& c, const Vec3& pos, const Vec3& fwd, const Vec3& up,
                               std::vector<std::uint8_t>& rgb, std::vector<float>* depth_m) {
  const double n = c.near_m, f = c.far_m;
  for (int e = 0; e < 2; ++e) {
    mjvGLCamera& g = scene.camera[e];
    for (int k = 0; k < 3; ++k) {
      g.pos[k] = static_cast<float>(pos[k]);
      g.forward[k] = static_cast<float>(fwd[k]);
      g.up[k] = static_cast<float>(up[k]);
    }
    g.frustum_near = static_cast<float>(n);
    g.frustum_far = static_cast<float>(f);
    g.frustum_top = static_cast<float>(n * c.cy / c.fy);
    g.frustum_bottom = static_cast<float>(-n * (c.height - c.cy) / c.fy);
    g.frustum_center = static_cast<float>(n * (0.5 * c.width - c.cx) / c.fx);
  }
  const mjrRect viewport = {0, 0, c.width, c.height};
  mjr_render(viewport, &scene, &context);
  const std::size_t px = static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height);
  rgb_up.resize(px * 3);
  raw_depth.resize(depth_m ? px : 0);
  mjr_readPixels(rgb_up.data(), depth_m ? raw_depth.data() : nullptr, viewport, &context);
  const std::size_t row = static_cast<std::size_t>(c.width) * 3;
  for (int y = 0; y < c.height; ++y)
    std::memcpy(rgb.data() + static_cast<std::size_t>(y) * row,
                rgb_up.data() + static_cast<std::size_t>(c.height - 1 - y) * row, row);
  if (!depth_m) return;
  // window depth z -> metres along the optical axis: n / (1 - z (1 - n / f))
  const std::size_t w = static_cast<std::size_t>(c.width);
  for (int y = 0; y < c.height; ++y)
    for (std::size_t xx = 0; xx < w; ++xx) {
      const float z = raw_depth[static_cast<std::size_t>(c.height - 1 - y) * w + xx];
      (*depth_m)[static_cast<std::size_t>(y) * w + xx] =
          z >= 1.0f ? std::numeric_limits<float>::infinity() : static_cast<float>(n / (1.0 - z * (1.0 - n / f)));
    }
}

namespace {

// a lighting preset on the renderer's own copy of the model: the first
// directional light is the sun (a world without one keeps only the sky's
// light), the headlight the sky's ambient light
void apply_lighting(mjModel* m, const Lighting& l) {
  int sun = -1;
  for (int i = 0; i < m->nlight && sun < 0; ++i)
    if (m->light_directional[i]) sun = i;
  for (int i = 0; i < m->nlight; ++i) {
    const char* name = mj_id2name(m, mjOBJ_LIGHT, i);
    if (name && std::strncmp(name, "vehicle_light:", 14) == 0) m->light_active[i] = l.vehicle_lights ? 1 : 0;
  }
  if (sun >= 0) {
    const Vec3 d = l.sun_dir_enu.normalized();
    for (int k = 0; k < 3; ++k) {
      m->light_dir[3 * sun + k] = d[k];
      m->light_diffuse[3 * sun + k] = static_cast<float>(l.sun_diffuse[k]);
    }
    m->light_castshadow[sun] = l.shadows ? 1 : 0;
  }
  for (int k = 0; k < 3; ++k) {
    m->vis.headlight.ambient[k] = static_cast<float>(l.ambient[k]);
    m->vis.headlight.diffuse[k] = static_cast<float>(l.headlight_diffuse[k]);
    m->vis.rgba.fog[k] = static_cast<float>(l.fog_rgb[k]);
  }
  m->vis.rgba.fog[3] = 1.0f;
  if (l.fog_end_m > 0 && m->stat.extent > 0) {
    m->vis.map.fogstart = static_cast<float>(l.fog_start_m / m->stat.extent);
    m->vis.map.fogend = static_cast<float>(l.fog_end_m / m->stat.extent);
  }
}

// the scenario's per-run looks (world/world_config.h RandomizeSpec) on the
// renderer's own copy of the model: the physics never sees them
void apply_randomization(mjModel* m, const world::RandomizeSpec& r) {
  if (!r.any()) return;
  Rng rng(r.seed * 0x9E3779B97F4A7C15ull + 0x1234567);
  const auto listed = [&](const char* name) {
    if (!name) return false;
    for (const std::string& g : r.geoms) {
      if (!g.empty() && g.back() == '*' ? std::strncmp(name, g.data(), g.size() - 1) == 0 : g == name) return true;
    }
    return false;
  };
  for (int g = 0; g < m->ngeom; ++g) {
    if (!listed(mj_id2name(m, mjOBJ_GEOM, g))) continue;
    // draws in geom order whatever is asked, so one option does not reshuffle the other's
    const double pick = rng.uniform();
    double factor[3];
    for (double& f : factor) f = rng.uniform(1.0 - r.colour, 1.0 + r.colour);
    if (r.materials && m->nmat > 0) m->geom_matid[g] = std::min(m->nmat - 1, static_cast<int>(pick * m->nmat));
    if (r.colour > 0) {
      // a geom's own rgba wins over its material's when it is not MuJoCo's default (0.5 0.5 0.5 1)
      float* rgba = m->geom_rgba + 4 * g;
      const bool is_default = rgba[0] == 0.5f && rgba[1] == 0.5f && rgba[2] == 0.5f && rgba[3] == 1.0f;
      const int mat = m->geom_matid[g];
      const float* base = is_default && mat >= 0 ? m->mat_rgba + 4 * mat : rgba;
      float out[4] = {base[0], base[1], base[2], base[3]};
      for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(std::clamp(out[k] * factor[k], 0.0, 1.0));
      std::copy(out, out + 4, rgba);
    }
  }
}

}  // namespace

SceneRenderer::SceneRenderer(const world::World& world, int max_width, int max_height)
    : impl_(std::make_unique<Impl>(world)) {
  Impl& s = *impl_;
  s.model = mj_copyModel(nullptr, world.model());
  if (!s.model) throw RenderError("render: cannot copy the world's model");
  // the offscreen buffer holds the largest camera; no multisampling on llvmpipe
  s.model->vis.global.offwidth = std::max(s.model->vis.global.offwidth, max_width);
  s.model->vis.global.offheight = std::max(s.model->vis.global.offheight, max_height);
  s.model->vis.quality.offsamples = 0;
  const world::WorldConfig& wc = world.config();
  const std::optional<Lighting> light = wc.solar_hours
                                            ? daylight(sun_position(wc.latitude_deg, wc.day_of_year, *wc.solar_hours))
                                            : lighting_preset(wc.lighting);
  if (light) apply_lighting(s.model, *light);
  apply_randomization(s.model, world.config().randomize);
  s.data = mj_makeData(s.model);
  mj_forward(s.model, s.data);
  mjv_defaultScene(&s.scene);
  mjv_defaultOption(&s.option);
  mjv_defaultCamera(&s.camera);
  mjr_defaultContext(&s.context);
  for (int g = 0; g < mjNGROUP; ++g) s.option.geomgroup[g] = 1;  // vehicles (group 5) too
  mjv_makeScene(s.model, &s.scene, 4000);
  if (light && light->fog_end_m > 0) s.scene.flags[mjRND_FOG] = 1;
  mjr_makeContext(s.model, &s.context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &s.context);
  if (s.context.currentBuffer != mjFB_OFFSCREEN) throw RenderError("render: no offscreen framebuffer");
}

SceneRenderer::~SceneRenderer() {
  Impl& s = *impl_;
  mjr_freeContext(&s.context);
  mjv_freeScene(&s.scene);
  if (s.data) mj_deleteData(s.data);
  if (s.model) mj_deleteModel(s.model);
}

void SceneRenderer::render(const CameraConfig& c, std::uint16_t camera_index, std::size_t vehicle, TimeNs t_ns,
                           const sim::RigidBodyState& x, Frame& out) {
  const TimeNs t0 = render_clock_ns();
  Impl& s = *impl_;
  const world::World& w = s.world;
  const mjModel* m = s.model;
  // pose every vehicle (this one exactly) and every object at t
  for (std::size_t i = 0; i < w.vehicle_count(); ++i) {
    const int mocap = m->body_mocapid[w.vehicle_body(i)];
    if (mocap < 0) continue;
    Vec3 p;
    Quat q;
    if (i == vehicle) {
      p = x.p_ned_m;
      q = x.q_ned_body;
    } else {
      const world::PoseStamp ps = w.vehicle_pose(i);
      p = ps.p_ned_m;
      q = ps.q_ned_body;
    }
    const Vec3 pe = world::enu_from_ned(p);
    const Quat qe = mj_quat(world::enu_rotation_from_ned(q.normalized().toRotationMatrix()));
    for (int k = 0; k < 3; ++k) s.data->mocap_pos[3 * mocap + k] = pe[k];
    s.data->mocap_quat[4 * mocap] = qe.w();
    s.data->mocap_quat[4 * mocap + 1] = qe.x();
    s.data->mocap_quat[4 * mocap + 2] = qe.y();
    s.data->mocap_quat[4 * mocap + 3] = qe.z();
  }
  static const Mat3 flu_to_frd = Vec3(1, -1, -1).asDiagonal();
  for (std::size_t i = 0; i < w.object_count(); ++i) {
    const int mocap = m->body_mocapid[w.body_of_object(i)];
    if (mocap < 0) continue;
    const world::PoseStamp ps = w.object_pose(i, t_ns);
    const Vec3 pe = world::enu_from_ned(ps.p_ned_m);
    const Quat qe = mj_quat(world::enu_rotation_from_ned(ps.q_ned_body.normalized().toRotationMatrix()) * flu_to_frd);
    for (int k = 0; k < 3; ++k) s.data->mocap_pos[3 * mocap + k] = pe[k];
    s.data->mocap_quat[4 * mocap] = qe.w();
    s.data->mocap_quat[4 * mocap + 1] = qe.x();
    s.data->mocap_quat[4 * mocap + 2] = qe.y();
    s.data->mocap_quat[4 * mocap + 3] = qe.z();
  }
  mj_kinematics(m, s.data);
  mjv_updateScene(m, s.data, &s.option, nullptr, &s.camera, mjCAT_ALL, &s.scene);
  // this renderer's own offscreen buffer: another renderer in the same GL
  // context may have bound (or freed) its own since the last frame
  mjr_setBuffer(mjFB_OFFSCREEN, &s.context);

  // the camera: pose from the vehicle and mount/gimbal, frustum from the intrinsics
  const Vec3 cam_p = camera_position_ned(c, x.p_ned_m, x.q_ned_body);
  const Mat3 R = camera_rotation_ned(c, x.q_ned_body);
  const Vec3 pos = world::enu_from_ned(cam_p);
  const Vec3 fwd = world::enu_from_ned(R * Vec3::UnitX());
  const Vec3 up = world::enu_from_ned(R * Vec3(0, 0, -1));
  // a distorted lens: draw the pinhole camera that sees all its rays, then remap
  const LensRemap* lens = c.distorted() ? &s.lens(c, vehicle, camera_index) : nullptr;
  const CameraConfig& drawn = lens ? lens->pinhole : c;
  const bool depth = c.depth != DepthFormat::kNone;
  const std::size_t px = static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height);
  out.rgb.resize(px * 3);
  out.depth_m.resize(depth ? px : 0);
  std::vector<std::uint8_t>& rgb = lens ? s.pinhole_rgb : out.rgb;
  std::vector<float>& depth_m = lens ? s.pinhole_depth : out.depth_m;
  rgb.resize(px * 3);
  depth_m.resize(depth ? px : 0);
  s.draw(drawn, pos, fwd, up, rgb, depth ? &depth_m : nullptr);
  if (lens) {
    const cv::Mat map_x(c.height, c.width, CV_32F, const_cast<float*>(lens->map_x.data()));
    const cv::Mat map_y(c.height, c.width, CV_32F, const_cast<float*>(lens->map_y.data()));
    cv::Mat dst(c.height, c.width, CV_8UC3, out.rgb.data());
    cv::remap(cv::Mat(c.height, c.width, CV_8UC3, rgb.data()), dst, map_x, map_y, cv::INTER_LINEAR,
              cv::BORDER_REPLICATE);
    if (depth) {
      // along the optical axis either way (the same rotation): no blending across edges
      cv::Mat dst_depth(c.height, c.width, CV_32F, out.depth_m.data());
      cv::remap(cv::Mat(c.height, c.width, CV_32F, depth_m.data()), dst_depth, map_x, map_y, cv::INTER_NEAREST,
                cv::BORDER_REPLICATE);
    }
  }
  // sensor noise, seeded by the camera and the frame's sim time: the same state gives the same frame
  add_pixel_noise(out.rgb.data(), out.rgb.size(), c.noise_std,
                  static_cast<std::uint64_t>(t_ns) * 1000003u + camera_index * 7919u + vehicle);
  out.frame_id = ++s.frames;
  out.sim_time_ns = t_ns;
  out.camera = camera_index;
  out.vehicle = static_cast<std::uint16_t>(vehicle);
  out.vehicle_p_ned_m = x.p_ned_m;
  out.vehicle_q_ned_body = x.q_ned_body;
  out.camera_p_ned_m = cam_p;
  out.camera_q_ned_cam = Quat(R);
  out.width = c.width;
  out.height = c.height;
  out.fx = c.fx;
  out.fy = c.fy;
  out.cx = c.cx;
  out.cy = c.cy;
  out.distortion = c.distortion;
  out.render_ns = render_clock_ns() - t0;
}

}  // namespace hilsim::render
