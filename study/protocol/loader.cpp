#include "study/protocol/loader.hpp"

#include <algorithm>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>

#include "common/json_reader.hpp"

namespace heritage::study {

using common::bad_input;
using common::Error;
using common::JsonObject;
using common::Result;
using common::Status;

namespace {

constexpr double kMetresPerMillimetre = 1e-3;

std::vector<std::string> shading_model_names() {
  std::vector<std::string> out;
  for (engine::ShadingModel m : engine::all_shading_models) out.emplace_back(engine::to_string(m));
  return out;
}

// "line L, column C" of a byte offset, for JSON syntax errors.
std::string line_column(const std::string& text, size_t byte) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return std::to_string(line) + ":" + std::to_string(col);
}

class Parser {
 public:
  Parser(std::string file, std::filesystem::path base_dir) : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  Status parse(const nlohmann::json& doc, Protocol& p) {
    JsonObject root(doc, file_, "", &aliases_);
    HERITAGE_TRY(root.expect_object());
    auto version = root.integer("format_version", 1, 1);
    HERITAGE_TRY(version);
    p.format_version = static_cast<int>(*version);
    HERITAGE_TRY(assign(p.id, root.string("id")));
    if (p.id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-_") != std::string::npos)
      return root.error_at("id", "must use only a-z, 0-9, '-' and '_'");
    HERITAGE_TRY(assign(p.title, root.string("title")));
    HERITAGE_TRY(assign(p.description, root.string("description", std::string())));
    auto seed = root.integer("seed", 0, (1LL << 53));
    HERITAGE_TRY(seed);
    p.seed = static_cast<std::uint64_t>(*seed);

    auto tasks = root.array("tasks", 1);
    HERITAGE_TRY(tasks);
    for (size_t i = 0; i < (*tasks)->size(); ++i) {
      Task t;
      JsonObject o = root.element("tasks", i);
      HERITAGE_TRY(o.expect_object());
      HERITAGE_TRY(parse_task(o, t));
      for (const auto& other : p.tasks)
        if (other.id == t.id) return o.error_at("id", "task '" + t.id + "' is defined twice");
      p.tasks.push_back(std::move(t));
    }

    auto design = root.object("design");
    HERITAGE_TRY(design);
    HERITAGE_TRY(parse_design(*design, p));

    auto modality = root.object("modality");
    HERITAGE_TRY(modality);
    HERITAGE_TRY(parse_modality(*modality, p));

    auto physics = root.object("physics");
    HERITAGE_TRY(physics);
    HERITAGE_TRY(parse_physics(*physics, p));

    auto haptics = root.object("haptics");
    HERITAGE_TRY(haptics);
    HERITAGE_TRY(parse_haptics(*haptics, p));

    auto questionnaires = root.object("questionnaires");
    HERITAGE_TRY(questionnaires);
    HERITAGE_TRY(parse_questionnaires(*questionnaires, p));

    auto telemetry = root.object("telemetry");
    HERITAGE_TRY(telemetry);
    HERITAGE_TRY(assign(p.telemetry_rate_Hz, telemetry->number("rate_Hz", 1, 1000, 100.0)));
    HERITAGE_TRY(telemetry->no_unknown_keys());

    auto policy = root.enumeration("interrupted_trial_policy", {"rerun", "skip"}, std::string("rerun"));
    HERITAGE_TRY(policy);
    p.interrupted_trial_policy = *policy == "rerun" ? InterruptedTrialPolicy::rerun : InterruptedTrialPolicy::skip;

    if (root.has("simulation")) {
      auto sim = root.object("simulation");
      HERITAGE_TRY(sim);
      p.simulation = root.raw("simulation");
    }
    if (root.has("analysis_plan")) {
      root.ignore("analysis_plan");
      auto plan = parse_analysis_plan(root.raw("analysis_plan"), file_, p.plan_design());
      HERITAGE_TRY(plan);
      p.analysis_plan = std::move(*plan);
    }
    return root.no_unknown_keys();
  }

 private:
  template <typename T, typename R>
  static Status assign(T& out, R&& r) {
    if (!r.ok()) return r.error();
    out = static_cast<T>(*r);
    return {};
  }

  Status parse_task(JsonObject& o, Task& t) {
    HERITAGE_TRY(assign(t.id, o.string("id")));
    HERITAGE_TRY(assign(t.within_level, o.string("within_level")));
    HERITAGE_TRY(assign(t.scene_ref, o.string("scene")));
    t.scene_path = base_dir_ / t.scene_ref;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(t.scene_path, ec))
      return o.error_at("scene", "scene file '" + t.scene_path.string() + "' does not exist");
    HERITAGE_TRY(assign(t.trials, o.integer("trials", 1, 100, 1)));
    HERITAGE_TRY(assign(t.practice_trial, o.boolean("practice_trial", false)));
    HERITAGE_TRY(assign(t.time_limit_s, o.positive("time_limit_s", 3600)));
    HERITAGE_TRY(assign(t.instructions, o.string("instructions")));
    if (o.has("target_distance_mm")) {
      auto d = o.positive("target_distance_mm", 100);
      HERITAGE_TRY(d);
      t.target_distance_m = *d * kMetresPerMillimetre;
    }
    if (o.has("brush_radius_mm")) {
      auto r = o.positive("brush_radius_mm", 50);
      HERITAGE_TRY(r);
      t.brush_radius_m = *r * kMetresPerMillimetre;
    }
    if (o.has("completion_coverage_percent")) {
      auto c = o.positive("completion_coverage_percent", 100);
      HERITAGE_TRY(c);
      t.completion_coverage_fraction = *c / 100.0;
    }
    if (o.has("uniformity_tolerance_percent")) {
      auto u = o.positive("uniformity_tolerance_percent", 100);
      HERITAGE_TRY(u);
      t.uniformity_tolerance_fraction = *u / 100.0;
    }
    if (o.has("stitch_count")) {
      auto n = o.integer("stitch_count", 1, 1000);
      HERITAGE_TRY(n);
      t.stitch_count = static_cast<int>(*n);
    }
    auto mm = [&](const char* key, std::optional<double>& out) -> Status {
      if (!o.has(key)) return {};
      auto v = o.positive(key, 1000);
      HERITAGE_TRY(v);
      out = *v * kMetresPerMillimetre;
      return {};
    };
    HERITAGE_TRY(mm("stitch_spacing_mm", t.stitch_spacing_m));
    HERITAGE_TRY(mm("line_separation_mm", t.line_separation_m));
    HERITAGE_TRY(mm("error_tolerance_mm", t.error_tolerance_m));
    return o.no_unknown_keys();
  }

  Status parse_design(JsonObject& d, Protocol& p) {
    HERITAGE_TRY(assign(p.target_n, d.integer("target_n", 2, 100000)));

    auto between = d.array("between", 1);
    HERITAGE_TRY(between);
    for (size_t i = 0; i < (*between)->size(); ++i) {
      JsonObject o = d.element("between", i);
      HERITAGE_TRY(o.expect_object());
      BetweenFactor f;
      HERITAGE_TRY(assign(f.name, o.string("name")));
      auto levels = o.string_array("levels", 2);
      HERITAGE_TRY(levels);
      f.levels = *levels;
      if (o.has("ratio")) {
        auto ratio = o.array("ratio", 1);
        HERITAGE_TRY(ratio);
        if ((*ratio)->size() != f.levels.size())
          return o.error_at("ratio", "must have one entry per level (" + std::to_string(f.levels.size()) + ")");
        for (size_t k = 0; k < (*ratio)->size(); ++k) {
          const auto& r = (**ratio)[k];
          if (!r.is_number_integer() || r.get<long long>() < 1 || r.get<long long>() > 10)
            return bad_input(file_, o.pointer_to("ratio") + "/" + std::to_string(k), "must be an integer in [1, 10]");
          f.ratio.push_back(r.get<int>());
        }
      } else {
        f.ratio.assign(f.levels.size(), 1);
      }
      HERITAGE_TRY(o.no_unknown_keys());
      for (const auto& other : p.between)
        if (other.name == f.name) return o.error_at("name", "factor '" + f.name + "' is defined twice");
      p.between.push_back(std::move(f));
    }
    if (p.between.size() > 2) return d.error_at("between", "at most two between-subjects factors are supported");

    auto within = d.array("within", 0);
    HERITAGE_TRY(within);
    for (size_t i = 0; i < (*within)->size(); ++i) {
      JsonObject o = d.element("within", i);
      HERITAGE_TRY(o.expect_object());
      WithinFactor f;
      HERITAGE_TRY(assign(f.name, o.string("name")));
      auto levels = o.string_array("levels", 2);
      HERITAGE_TRY(levels);
      f.levels = *levels;
      auto order = o.enumeration("order", {"fixed", "counterbalanced", "latin_square"}, std::string("counterbalanced"));
      HERITAGE_TRY(order);
      f.order = *order == "fixed" ? OrderScheme::fixed
                : *order == "counterbalanced" ? OrderScheme::counterbalanced
                                              : OrderScheme::latin_square;
      HERITAGE_TRY(o.no_unknown_keys());
      for (const auto& b : p.between)
        if (b.name == f.name) return o.error_at("name", "'" + f.name + "' is already a between-subjects factor");
      p.within.push_back(std::move(f));
    }
    if (p.within.size() > 1) return d.error_at("within", "at most one within-subjects factor is supported");

    // Every task realises a within level, and every within level has exactly one task.
    if (!p.within.empty()) {
      const auto& levels = p.within[0].levels;
      for (size_t i = 0; i < p.tasks.size(); ++i) {
        if (std::find(levels.begin(), levels.end(), p.tasks[i].within_level) == levels.end())
          return bad_input(file_, "/tasks/" + std::to_string(i) + "/within_level",
                           "'" + p.tasks[i].within_level + "' is not a level of within factor '" + p.within[0].name + "'");
      }
      for (const auto& level : levels) {
        const auto n = std::count_if(p.tasks.begin(), p.tasks.end(), [&](const Task& t) { return t.within_level == level; });
        if (n != 1)
          return bad_input(file_, "/tasks", "within level '" + level + "' must have exactly one task, has " + std::to_string(n));
      }
    }

    auto strat = d.object("stratification");
    HERITAGE_TRY(strat);
    HERITAGE_TRY(parse_stratification(*strat, p));

    if (d.has("overrides")) {
      auto overrides = d.array("overrides", 0);
      HERITAGE_TRY(overrides);
      for (size_t i = 0; i < (*overrides)->size(); ++i) {
        JsonObject o = d.element("overrides", i);
        HERITAGE_TRY(o.expect_object());
        HERITAGE_TRY(parse_override(o, p));
      }
    }
    return d.no_unknown_keys();
  }

  Status parse_stratification(JsonObject& s, Protocol& p) {
    auto vars = s.string_array("variables", 0);
    HERITAGE_TRY(vars);
    p.stratification.by_gender = false;
    for (size_t i = 0; i < vars->size(); ++i) {
      const std::string& v = (*vars)[i];
      if (v == "gender") p.stratification.by_gender = true;
      else if (v != "age_band")
        return bad_input(file_, s.pointer_to("variables") + "/" + std::to_string(i),
                         "'" + v + "' is not a stratification variable (gender, age_band)");
    }
    const bool by_age = std::find(vars->begin(), vars->end(), "age_band") != vars->end();
    if (by_age) {
      auto bands = s.array("age_bands", 1);
      HERITAGE_TRY(bands);
      for (size_t i = 0; i < (*bands)->size(); ++i) {
        JsonObject b = s.element("age_bands", i);
        HERITAGE_TRY(b.expect_object());
        AgeBand band;
        HERITAGE_TRY(assign(band.name, b.string("name")));
        HERITAGE_TRY(assign(band.min_years, b.integer("min_years", 0, 130)));
        HERITAGE_TRY(assign(band.max_years, b.integer("max_years", 0, 130)));
        if (band.max_years < band.min_years) return b.error_at("max_years", "must be >= min_years");
        for (const auto& other : p.stratification.age_bands)
          if (band.min_years <= other.max_years && other.min_years <= band.max_years)
            return b.error_at("min_years", "age band '" + band.name + "' overlaps '" + other.name + "'");
        HERITAGE_TRY(b.no_unknown_keys());
        p.stratification.age_bands.push_back(std::move(band));
      }
    } else if (s.has("age_bands")) {
      return s.error_at("age_bands", "is given but 'age_band' is not among the stratification variables");
    }

    auto blocks = s.array("block_sizes", 1);
    HERITAGE_TRY(blocks);
    // One allocation cell per combination of between levels; a block must hold
    // a whole number of ratio cycles.
    int cycle = 1;
    for (const auto& f : p.between) cycle *= std::accumulate(f.ratio.begin(), f.ratio.end(), 0);
    for (size_t i = 0; i < (*blocks)->size(); ++i) {
      const auto& b = (**blocks)[i];
      const std::string where = s.pointer_to("block_sizes") + "/" + std::to_string(i);
      if (!b.is_number_integer() || b.get<long long>() < 1 || b.get<long long>() > 1000)
        return bad_input(file_, where, "must be an integer in [1, 1000]");
      const int size = b.get<int>();
      if (size % cycle != 0)
        return bad_input(file_, where, "block size " + std::to_string(size) + " is not a multiple of the allocation cycle " +
                                           std::to_string(cycle) + " (the sum of the ratios)");
      p.stratification.block_sizes.push_back(size);
    }
    HERITAGE_TRY(assign(p.stratification.table_factor, s.number("table_factor", 1.2, 10.0, 1.25)));
    return s.no_unknown_keys();
  }

  Status parse_override(JsonObject& o, Protocol& p) {
    ConditionOverride ov;
    HERITAGE_TRY(assign(ov.name, o.string("name")));
    auto where = o.object("where");
    HERITAGE_TRY(where);
    for (const auto& [factor, level] : o.raw("where").items()) {
      // (an init-capture: clang 14, the fuzz build's compiler, cannot capture a structured binding)
      const auto it = std::find_if(p.between.begin(), p.between.end(), [&name = factor](const BetweenFactor& f) { return f.name == name; });
      if (it == p.between.end()) return where->error_at(factor, "'" + factor + "' is not a between-subjects factor");
      if (!level.is_string() || std::find(it->levels.begin(), it->levels.end(), level.get<std::string>()) == it->levels.end())
        return where->error_at(factor, "must be a level of '" + factor + "'");
      ov.where.emplace_back(factor, level.get<std::string>());
    }
    if (ov.where.empty()) return o.error_at("where", "must name at least one between-subjects factor level");
    // Expected arm size under the ratios; the subset cannot exceed it.
    double share = 1.0;
    for (const auto& [factor, level] : ov.where) {
      const auto& f = *std::find_if(p.between.begin(), p.between.end(), [&name = factor](const BetweenFactor& b) { return b.name == name; });
      const auto k = static_cast<size_t>(std::find(f.levels.begin(), f.levels.end(), level) - f.levels.begin());
      share *= static_cast<double>(f.ratio[k]) / std::accumulate(f.ratio.begin(), f.ratio.end(), 0);
    }
    const int arm_n = static_cast<int>(share * p.target_n);
    HERITAGE_TRY(assign(ov.n, o.integer("n", 1, 100000)));
    if (ov.n > arm_n)
      return o.error_at("n", "subset of " + std::to_string(ov.n) + " exceeds the arm's planned size " + std::to_string(arm_n));
    auto tasks = o.string_array("tasks", 1);
    HERITAGE_TRY(tasks);
    for (size_t i = 0; i < tasks->size(); ++i)
      if (!p.find_task((*tasks)[i]))
        return bad_input(file_, o.pointer_to("tasks") + "/" + std::to_string(i), "'" + (*tasks)[i] + "' is not a task id");
    ov.tasks = *tasks;
    auto set = o.object("set");
    HERITAGE_TRY(set);
    if (set->has("shader")) {
      auto shader = set->enumeration("shader", shading_model_names());
      HERITAGE_TRY(shader);
      ov.shader = engine::shading_model_named(*shader);
    }
    HERITAGE_TRY(set->no_unknown_keys());
    if (!ov.shader) return o.error_at("set", "must set at least one parameter (shader)");
    for (const auto& other : p.overrides)
      if (other.name == ov.name) return o.error_at("name", "override '" + ov.name + "' is defined twice");
    HERITAGE_TRY(o.no_unknown_keys());
    p.overrides.push_back(std::move(ov));
    return {};
  }

  Status parse_modality(JsonObject& m, Protocol& p) {
    HERITAGE_TRY(assign(p.modality_factor, m.string("factor")));
    const auto it = std::find_if(p.between.begin(), p.between.end(), [&](const BetweenFactor& f) { return f.name == p.modality_factor; });
    if (it == p.between.end())
      return m.error_at("factor", "'" + p.modality_factor + "' is not a between-subjects factor");
    auto levels = m.object("levels");
    HERITAGE_TRY(levels);
    for (const auto& level : it->levels) {
      auto lv = levels->object(level);
      if (!lv.ok()) return lv.error();
      Modality mod;
      mod.level = level;
      HERITAGE_TRY(assign(mod.input, lv->enumeration("input", {"mouse", "haptic_stylus"})));
      HERITAGE_TRY(assign(mod.display, lv->enumeration("display", {"desktop_mono", "vr_stereo"})));
      HERITAGE_TRY(assign(mod.haptics, lv->boolean("haptics")));
      if (mod.haptics && mod.input != "haptic_stylus")
        return lv->error_at("haptics", "force feedback needs input 'haptic_stylus'");
      HERITAGE_TRY(lv->no_unknown_keys());
      p.modalities.push_back(std::move(mod));
    }
    HERITAGE_TRY(levels->no_unknown_keys());
    return m.no_unknown_keys();
  }

  // A quantity of Eqs. (3)-(6) the protocol must give, under any of its
  // spellings (its SI key, the seed's units, or the protocol's older name).
  static Status require(const JsonObject& o, const char* si_key, const char* older_key = nullptr) {
    const bool given = older_key ? o.has_quantity(si_key, {{older_key}}) : o.has_quantity(si_key);
    if (given) return {};
    if (older_key) return o.error_at(older_key, std::string("is required (or ") + si_key + ")");
    const auto seed = common::seed_unit_key(si_key);
    return o.error_at(si_key, seed ? "is required (or " + seed->key + ")" : std::string("is required"));
  }

  // The engine's own readers and validators (engine/scene/physics_params.hpp).
  Status parse_physics(JsonObject& ph, Protocol& p) {
    auto rc = ph.object("rigid_contact");
    HERITAGE_TRY(rc);
    HERITAGE_TRY(require(*rc, "stiffness_N_per_m"));
    HERITAGE_TRY(require(*rc, "damping_Ns_per_m"));
    HERITAGE_TRY(engine::read_contact(*rc, p.rigid_contact));
    HERITAGE_TRY(engine::validate_contact(p.rigid_contact, file_, rc->pointer(), &aliases_));

    auto pu = ph.object("puncture");
    HERITAGE_TRY(pu);
    HERITAGE_TRY(require(*pu, "alpha_N_per_m_pow_beta", "alpha_N_per_mm_pow_beta"));
    HERITAGE_TRY(require(*pu, "beta"));
    HERITAGE_TRY(require(*pu, "yield_force_N"));
    HERITAGE_TRY(require(*pu, "drop_force_N", "pop_drop_N"));
    HERITAGE_TRY(require(*pu, "drop_time_s", "pop_duration_s"));
    HERITAGE_TRY(require(*pu, "friction_coefficient"));
    HERITAGE_TRY(require(*pu, "grip_normal_force_N", "shaft_normal_force_N"));
    HERITAGE_TRY(engine::read_puncture(*pu, p.puncture));
    HERITAGE_TRY(engine::validate_puncture(p.puncture, file_, pu->pointer(), &aliases_));
    return ph.no_unknown_keys();
  }

  Status parse_haptics(JsonObject& h, Protocol& p) {
    HERITAGE_TRY(assign(p.haptics.device, h.enumeration("device", {"touch"}, std::string("touch"))));
    HERITAGE_TRY(assign(p.haptics.passivity_control, h.boolean("passivity_control")));
    HERITAGE_TRY(assign(p.haptics.stiffness_override, h.boolean("stiffness_override", false)));
    HERITAGE_TRY(assign(p.haptics.allow_simulated_device, h.boolean("allow_simulated_device", false)));
    HERITAGE_TRY(h.no_unknown_keys());
    p.haptics.wall_check = engine::haptics::check_wall(engine::haptics::touch_limits(), p.rigid_contact.stiffness_N_per_m,
                                                       p.rigid_contact.damping_Ns_per_m);
    if (!p.haptics.wall_check.ok() && !p.haptics.passivity_control && !p.haptics.stiffness_override)
      return bad_input(file_, alias_of("/physics/rigid_contact/stiffness_N_per_m"),
                       p.haptics.wall_check.explanation +
                           "; enable /haptics/passivity_control or set /haptics/stiffness_override to run it anyway");
    return {};
  }

  Status parse_questionnaires(JsonObject& q, Protocol& p) {
    if (q.has("nasa_tlx")) {
      auto tlx = q.object("nasa_tlx");
      HERITAGE_TRY(tlx);
      HERITAGE_TRY(assign(p.nasa_tlx_weighted, tlx->boolean("weighted", true)));
      HERITAGE_TRY(tlx->no_unknown_keys());
      p.questionnaires.push_back(Questionnaire::nasa_tlx);
    }
    if (q.has("realism_likert7")) {
      auto r = q.object("realism_likert7");
      HERITAGE_TRY(r);
      HERITAGE_TRY(r->no_unknown_keys());
      p.questionnaires.push_back(Questionnaire::realism_likert7);
    }
    return q.no_unknown_keys();
  }

  std::string alias_of(const std::string& si_pointer) const {
    const auto it = aliases_.find(si_pointer);
    return it == aliases_.end() ? si_pointer : it->second;
  }

  std::string file_;
  std::filesystem::path base_dir_;
  common::KeyAliases aliases_;  // SI pointer -> the key the file used
};

}  // namespace

const Task* Protocol::find_task(const std::string& task_id) const {
  for (const auto& t : tasks)
    if (t.id == task_id) return &t;
  return nullptr;
}

const Modality* Protocol::find_modality(const std::string& level) const {
  for (const auto& m : modalities)
    if (m.level == level) return &m;
  return nullptr;
}

PlanDesign Protocol::plan_design() const {
  PlanDesign d;
  for (const auto& f : between) d.factors.emplace_back(f.name, f.levels);
  for (const auto& f : within) d.factors.emplace_back(f.name, f.levels);
  return d;
}

Result<Protocol> parse_protocol(const std::string& text, const std::string& file, const std::filesystem::path& base_dir) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    return bad_input(file, line_column(text, byte), "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const nlohmann::json::out_of_range& e) {  // 406: a number beyond a double's range (found by fuzz_protocol)
    const std::string what = e.what();
    return bad_input(file, "", "invalid JSON: " + what.substr(what.find("] ") + 2));
  }
  Protocol p;
  Parser parser(file, base_dir);
  if (auto s = parser.parse(doc, p); !s.ok()) return s.error();
  p.source_text = text;
  return p;
}

Result<Protocol> load_protocol(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return bad_input(path.string(), "", "cannot read the protocol file");
  std::ostringstream ss;
  ss << in.rdbuf();
  auto p = parse_protocol(ss.str(), path.string(), path.parent_path());
  if (p.ok()) p->source_path = path;
  return p;
}

}  // namespace heritage::study
