#include "engine/state.hpp"

#include "engine/model.hpp"

namespace heritage::engine {

State make_state(const Model& model) {
  State s;
  s.events = EventBuffer(static_cast<std::size_t>(model.scene().event_capacity));
  const EffectSet e = model.effects();
  if (e.has(Effect::rigid_contact)) s.contact = EffectSlot<physics::ContactState>(physics::ContactState{});
  if (e.has(Effect::puncture))
    s.puncture = EffectSlot<physics::PunctureState>(physics::make_puncture_state(*model.scene().hoop));
  if (e.has(Effect::fabric_deformation))
    s.fabric = EffectSlot<physics::FabricState>(physics::make_fabric_state(*model.fabric()));
  if (e.has(Effect::glaze_deposition)) {
    s.glaze = EffectSlot<physics::GlazeState>(physics::make_glaze_state(*model.glaze_map()));
    s.glazing = EffectSlot<tasks::GlazingState>(tasks::GlazingState{});
  }
  if (model.stencil())
    s.embroidery = EffectSlot<tasks::EmbroideryState>(tasks::make_embroidery_state(*model.stencil()));
  return s;
}

std::vector<MemoryItem> memory_breakdown(const State& s) {
  std::vector<MemoryItem> items;
  items.push_back({"core", sizeof(State)});
  items.push_back({"events", s.events.memory_bytes()});
  if (s.contact) items.push_back({"rigid_contact", sizeof(physics::ContactState)});
  if (s.puncture)
    items.push_back({"puncture", sizeof(physics::PunctureState) + s.puncture->holes.capacity() * sizeof(glm::dvec2)});
  if (s.fabric)
    items.push_back({"fabric_deformation", sizeof(physics::FabricState) + (s.fabric->displacement_m.capacity() +
                                                                           s.fabric->previous_m.capacity()) *
                                                                              sizeof(double)});
  if (s.glaze)
    items.push_back({"glaze_deposition", sizeof(physics::GlazeState) + s.glaze->thickness_m.capacity() * sizeof(double)});
  if (s.glazing) items.push_back({"glazing_task", sizeof(tasks::GlazingState)});
  if (s.embroidery)
    items.push_back({"embroidery_task", sizeof(tasks::EmbroideryState) + s.embroidery->errors_m.capacity() * sizeof(double)});
  return items;
}

std::size_t memory_bytes(const State& s) {
  std::size_t n = 0;
  for (const MemoryItem& i : memory_breakdown(s)) n += i.bytes;
  return n;
}

tasks::GlazingMetrics glazing_metrics(const Model& model, const State& state) {
  CHECK(model.glaze_map() != nullptr);
  CHECK(state.glaze && state.glazing);
  return tasks::glazing_metrics(*model.glaze_map(), *state.glaze, *state.glazing, state.time_s);
}

tasks::EmbroideryMetrics embroidery_metrics(const Model& model, const State& state) {
  CHECK(model.stencil() != nullptr);
  CHECK(state.embroidery);
  return tasks::embroidery_metrics(*model.scene().embroidery, *model.stencil(), *state.embroidery, state.time_s);
}

}  // namespace heritage::engine
