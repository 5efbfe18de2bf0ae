// Registers the scene subcommands: `heritage scene check FILE [--json]`
// validates a scene file, builds its Model and State, and prints the effect set
// the Model instantiated and the State's memory footprint (issue 5).
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "engine/model.hpp"
#include "engine/scene/scene.hpp"
#include "engine/state.hpp"
#include "study/cli/commands.hpp"

namespace heritage::cli {

namespace {

int scene_check(Context& ctx, const std::string& file, bool as_json) {
  auto scene = engine::load_scene(file);
  if (!scene.ok()) return ctx.fail(scene.error());
  auto model = engine::Model::build(*scene);
  if (!model.ok()) return ctx.fail(model.error());
  const engine::State state = engine::make_state(*model);
  const engine::EffectSet effects = model->effects();
  nlohmann::json present = nlohmann::json::array(), absent = nlohmann::json::array();
  for (engine::Effect e : engine::all_effects)
    (effects.has(e) ? present : absent).push_back(std::string(engine::effect_name(e)));
  const auto breakdown = engine::memory_breakdown(state);
  const std::size_t state_bytes = engine::memory_bytes(state);
  if (as_json) {
    nlohmann::json j;
    j["file"] = file;
    j["scene"] = scene->name;
    j["valid"] = true;
    j["effects"] = present;
    j["absent_effects"] = absent;
    j["state_bytes"] = state_bytes;
    nlohmann::json items = nlohmann::json::object();
    for (const auto& i : breakdown) items[std::string(i.name)] = i.bytes;
    j["state_breakdown"] = items;
    j["model_bytes"] = model->memory_bytes();
    nlohmann::json tasks = nlohmann::json::object();
    if (scene->glazing)
      tasks["glazing"] = {{"map_width", scene->glazing->map_width},
                          {"map_height", scene->glazing->map_height},
                          {"target_area_m2", model->glaze_map()->target_area_m2()}};
    if (scene->embroidery) tasks["embroidery"] = {{"targets", model->stencil()->size()}};
    j["tasks"] = tasks;
    ctx.out << j.dump(2) << '\n';
    return 0;
  }
  ctx.out << "scene " << scene->name << " (" << file << "): valid\n";
  ctx.out << "effects: " << effects.to_string() << '\n';
  std::string absent_text;
  for (const auto& a : absent) absent_text += (absent_text.empty() ? "" : ", ") + a.get<std::string>();
  ctx.out << "absent (no state, no per-tick work, no shader variant): " << (absent_text.empty() ? "none" : absent_text)
          << '\n';
  ctx.out << "state memory: " << state_bytes << " bytes\n";
  for (const auto& i : breakdown) ctx.out << "  " << i.name << ": " << i.bytes << " bytes\n";
  ctx.out << "model memory: " << model->memory_bytes() << " bytes\n";
  if (scene->glazing)
    ctx.out << "task glazing: " << scene->glazing->map_width << " x " << scene->glazing->map_height
            << " glaze map, target area " << model->glaze_map()->target_area_m2() * 1e4 << " cm^2\n";
  if (scene->embroidery) ctx.out << "task embroidery: " << model->stencil()->size() << " stencil targets\n";
  return 0;
}

}  // namespace

void add_scene_commands(CLI::App& app, Context& ctx) {
  CLI::App* scene = app.add_subcommand("scene", "Scene files: validate and inspect");
  scene->require_subcommand(1);
  CLI::App* check = scene->add_subcommand("check", "Validate a scene; print its effect set and State memory");
  auto file = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  check->add_option("FILE", *file, "scene JSON file")->required();
  check->add_flag("--json", *as_json, "machine-readable output");
  check->callback([&ctx, file, as_json] { scene_check(ctx, *file, *as_json); });
}

}  // namespace heritage::cli
