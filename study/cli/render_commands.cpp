// Registers the render subcommands: render (issue 6).
//   heritage render --scene FILE --out FILE.png [--shader cook_torrance|kajiya_kay|blinn_phong]
//                   [--camera-azimuth-deg A] [--camera-elevation-deg E] [--light-azimuth-deg L]
//                   [--width W --height H] [--stereo] [--glaze-fraction F]
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/render/gl_context.hpp"
#include "engine/render/offscreen_render.hpp"
#include "engine/render/png_writer.hpp"
#include "engine/scene/scene.hpp"
#include "study/cli/commands.hpp"

namespace heritage::cli {
namespace {

struct RenderOptions {
  std::string scene;
  std::string out;
  std::string shader;
  std::optional<double> camera_azimuth_deg;
  std::optional<double> camera_elevation_deg;
  std::optional<double> light_azimuth_deg;
  int width = 960;
  int height = 720;
  bool stereo = false;
  std::optional<double> glaze_fraction;
};

// A preview of the glaze layer for a still picture: the glazing task's target
// band carries `fraction` of the target thickness on one half of the vase's
// turn, split where the vase faces a camera at `camera_azimuth_rad` (the
// engine's map layout: u = body angle / 2 pi, v along the side).
std::vector<float> glaze_preview(const engine::GlazingTaskSpec& task, double fraction, double camera_azimuth_rad) {
  const int w = task.map_width, h = task.map_height;
  std::vector<float> t(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0.0f);
  // The orbit camera sits at (sin a, ., cos a): body angle atan2(z, x) = pi/2 - a at turntable angle 0.
  double facing = (0.5 * 3.14159265358979323846 - camera_azimuth_rad) / (2.0 * 3.14159265358979323846);
  facing -= std::floor(facing);
  const int j0 = static_cast<int>(std::lround(task.target_band_begin * h));
  const int j1 = static_cast<int>(std::lround(task.target_band_end * h));
  for (int j = std::max(0, j0); j < std::min(h, j1); ++j)
    for (int i = 0; i < w; ++i) {
      double u = (i + 0.5) / w - facing;
      u -= std::floor(u);
      if (u < 0.5) t[static_cast<std::size_t>(j * w + i)] = static_cast<float>(fraction * task.target_thickness_m);
    }
  return t;
}

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

common::Status check_angle(const std::optional<double>& value, const char* flag, double limit_deg) {
  if (value && (!std::isfinite(*value) || std::abs(*value) > limit_deg))
    return common::bad_input(flag, "", "must be a finite angle within +-" + std::to_string(static_cast<int>(limit_deg)) +
                                           " degrees");
  return {};
}

int run_render(const RenderOptions& o, Context& ctx) {
  // Validate everything before touching the output path.
  render::RenderRequest request;
  if (!o.shader.empty()) {
    render::ShadingModel model{};
    if (!render::parse_shading_model(o.shader, model))
      return ctx.fail(common::bad_input("--shader", "", "must be cook_torrance, kajiya_kay or blinn_phong, not '" +
                                                            o.shader + "'"));
    request.shader = model;
  }
  if (auto s = check_angle(o.camera_azimuth_deg, "--camera-azimuth-deg", 360.0); !s.ok()) return ctx.fail(s.error());
  if (auto s = check_angle(o.camera_elevation_deg, "--camera-elevation-deg", 89.9); !s.ok()) return ctx.fail(s.error());
  if (auto s = check_angle(o.light_azimuth_deg, "--light-azimuth-deg", 360.0); !s.ok()) return ctx.fail(s.error());
  if (o.width < 16 || o.width > 8192) return ctx.fail(common::bad_input("--width", "", "must be in [16, 8192] pixels"));
  if (o.height < 16 || o.height > 8192)
    return ctx.fail(common::bad_input("--height", "", "must be in [16, 8192] pixels"));
  if (o.glaze_fraction && (!std::isfinite(*o.glaze_fraction) || *o.glaze_fraction < 0.0 || *o.glaze_fraction > 10.0))
    return ctx.fail(common::bad_input("--glaze-fraction", "", "must be in [0, 10] (times the target thickness)"));
  if (o.stereo && o.width % 2 != 0)
    return ctx.fail(common::bad_input("--width", "", "must be even with --stereo (two eyes side by side)"));
  const std::filesystem::path out_path(o.out);
  if (out_path.extension() != ".png") return ctx.fail(common::bad_input(o.out, "", "the output must be a .png file"));
  if (out_path.has_parent_path() && !std::filesystem::is_directory(out_path.parent_path()))
    return ctx.fail(common::bad_input(o.out, "", "the output directory does not exist"));

  auto scene = engine::load_scene(o.scene);
  if (!scene.ok()) return ctx.fail(scene.error());
  if (o.glaze_fraction && !scene->glazing)
    return ctx.fail(common::bad_input("--glaze-fraction", "", "the scene " + o.scene + " has no glazing task"));

  if (o.camera_azimuth_deg) request.camera_azimuth_rad = static_cast<float>(*o.camera_azimuth_deg * kRadPerDeg);
  if (o.camera_elevation_deg) request.camera_elevation_rad = static_cast<float>(*o.camera_elevation_deg * kRadPerDeg);
  if (o.light_azimuth_deg) request.light_azimuth_rad = static_cast<float>(*o.light_azimuth_deg * kRadPerDeg);
  request.width_px = o.width;
  request.height_px = o.height;
  request.stereo = o.stereo;

  auto context = render::GlContext::create_offscreen(ctx.log);
  if (!context.ok()) return ctx.fail(context.error());
  render::SceneDynamics dynamics;
  std::vector<float> glaze;
  if (o.glaze_fraction) {
    glaze = glaze_preview(*scene->glazing, *o.glaze_fraction, o.camera_azimuth_deg.value_or(20.0) * kRadPerDeg);
    dynamics.glaze_width = scene->glazing->map_width;
    dynamics.glaze_height = scene->glazing->map_height;
    dynamics.glaze_thickness_m = glaze;
  }
  auto image = render::render_image(*context, *scene, dynamics, request);
  if (!image.ok()) return ctx.fail(image.error());
  if (auto s = render::write_png_rgba8(o.out, image->width_px, image->height_px, image->rgba); !s.ok())
    return ctx.fail(s.error());
  std::string variants;
  for (const auto& v : image->variants) variants += (variants.empty() ? "" : ", ") + render::variant_name(v);
  ctx.out << "wrote " << o.out << " (" << image->width_px << "x" << image->height_px << ", "
          << render::to_string(context->backend()) << " on " << context->renderer() << "; variants: " << variants;
  if (image->gpu_surface_ms) ctx.out << "; surface pass " << *image->gpu_surface_ms << " ms";
  ctx.out << ")\n";
  return 0;
}

}  // namespace

void add_render_commands(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene offscreen to a PNG (no display needed)");
  cmd->add_option("--scene", opts->scene, "Scene file (JSON)")->required();
  cmd->add_option("--out", opts->out, "Output PNG file")->required();
  cmd->add_option("--shader", opts->shader, "Override every material: cook_torrance, kajiya_kay or blinn_phong");
  cmd->add_option("--camera-azimuth-deg", opts->camera_azimuth_deg, "Camera azimuth about +y [deg]");
  cmd->add_option("--camera-elevation-deg", opts->camera_elevation_deg, "Camera elevation [deg]");
  cmd->add_option("--light-azimuth-deg", opts->light_azimuth_deg, "Light azimuth about +y [deg]");
  cmd->add_option("--width", opts->width, "Image width [px] (both eyes with --stereo)");
  cmd->add_option("--height", opts->height, "Image height [px]");
  cmd->add_flag("--stereo", opts->stereo, "Side-by-side stereo preview (left eye on the left)");
  cmd->add_option("--glaze-fraction", opts->glaze_fraction,
                  "Glazing scenes: show the glaze layer at this fraction of the target thickness on the target "
                  "band, over half the vase (split facing the camera)");
  cmd->callback([opts, &ctx] { run_render(*opts, ctx); });
}

}  // namespace heritage::cli
