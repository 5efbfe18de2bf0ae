#include "study/app/mouse_control.hpp"

#include <algorithm>
#include <cmath>

#include "engine/haptics/mouse_mapping.hpp"

namespace heritage::study::app {

MouseControl::MouseControl(const engine::Scene& scene, const render::OrbitCamera& camera, int viewport_width_px,
                           int viewport_height_px)
    : camera_(camera) {
  glazing_ = scene.glazing.has_value() && scene.vase.has_value();
  if (glazing_) {
    plane_origin_m_ = scene.vase->base_center_m;
    offset_m_ = 0.0;
  } else if (scene.hoop) {
    plane_origin_m_ = scene.hoop->center_m;
    offset_m_ = kHoverHeight_m;
  }
  plane_point_m_ = plane_origin_m_;
  set_viewport(viewport_width_px, viewport_height_px);
  update_hand();
}

void MouseControl::set_viewport(int width_px, int height_px) {
  width_px_ = std::max(1, width_px);
  height_px_ = std::max(1, height_px);
}

glm::dvec3 MouseControl::plane_normal() const {
  if (!glazing_) return {0.0, 1.0, 0.0};
  glm::dvec3 to_eye = glm::dvec3(camera_.eye_position_m()) - plane_origin_m_;
  to_eye.y = 0.0;
  const double len = glm::length(to_eye);
  return len > 1e-9 ? to_eye / len : glm::dvec3(0.0, 0.0, 1.0);
}

glm::dvec3 MouseControl::plane_right() const {
  const glm::mat4 view = camera_.view();
  // The view matrix's first row is the camera's right axis in the scene frame.
  glm::dvec3 right{view[0][0], view[1][0], view[2][0]};
  const glm::dvec3 n = plane_normal();
  right -= n * glm::dot(right, n);
  const double len = glm::length(right);
  return len > 1e-9 ? right / len : glm::dvec3(1.0, 0.0, 0.0);
}

std::optional<glm::dvec3> MouseControl::plane_hit(double x_px, double y_px) const {
  const glm::mat4 inv = glm::inverse(camera_.projection(aspect()) * camera_.view());
  const double nx = 2.0 * x_px / width_px_ - 1.0;
  const double ny = 1.0 - 2.0 * y_px / height_px_;
  glm::vec4 a = inv * glm::vec4(static_cast<float>(nx), static_cast<float>(ny), -1.0f, 1.0f);
  glm::vec4 b = inv * glm::vec4(static_cast<float>(nx), static_cast<float>(ny), 1.0f, 1.0f);
  const glm::dvec3 p0 = glm::dvec3(a) / static_cast<double>(a.w);
  const glm::dvec3 p1 = glm::dvec3(b) / static_cast<double>(b.w);
  const glm::dvec3 dir = p1 - p0;
  const glm::dvec3 n = plane_normal();
  const double denom = glm::dot(dir, n);
  if (std::fabs(denom) < 1e-12) return std::nullopt;
  const double t = glm::dot(plane_origin_m_ - p0, n) / denom;
  if (t < 0.0) return std::nullopt;
  return p0 + t * dir;
}

void MouseControl::cursor(double x_px, double y_px) {
  cursor_x_px_ = x_px;
  cursor_y_px_ = y_px;
  have_cursor_ = true;
  if (auto hit = plane_hit(x_px, y_px)) plane_point_m_ = *hit;
  update_hand();
}

void MouseControl::set_offset_m(double offset_m) {
  offset_m_ = std::clamp(offset_m, kMinOffset_m, kMaxOffset_m);
  update_hand();
}

void MouseControl::wheel(double notches) { set_offset_m(offset_m_ + notches * engine::haptics::MouseMapping::kWheelStep_m); }

void MouseControl::left_drag(double dy_px) { set_offset_m(offset_m_ - dy_px * kDragStep_m); }

void MouseControl::right_drag(double dx_px, double dy_px) {
  camera_.azimuth_rad -= static_cast<float>(dx_px) * kOrbit_rad_per_px;
  camera_.elevation_rad = std::clamp(camera_.elevation_rad + static_cast<float>(dy_px) * kOrbit_rad_per_px, -1.2f, 1.45f);
  // The working plane turns with the camera; the cursor now points elsewhere on it.
  if (have_cursor_) cursor(cursor_x_px_, cursor_y_px_);
}

void MouseControl::update_hand() { hand_m_ = plane_point_m_ + plane_normal() * offset_m_; }

glm::dvec2 MouseControl::viewport_px_of(const glm::dvec3& point_m) const {
  const glm::vec4 clip = camera_.projection(aspect()) * camera_.view() * glm::vec4(glm::vec3(point_m), 1.0f);
  const double nx = clip.x / clip.w, ny = clip.y / clip.w;
  return {(nx + 1.0) * 0.5 * width_px_, (1.0 - ny) * 0.5 * height_px_};
}

}  // namespace heritage::study::app
