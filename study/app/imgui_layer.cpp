#include "study/app/imgui_layer.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

namespace heritage::study::app {

common::Result<std::unique_ptr<ImGuiLayer>> ImGuiLayer::create(GLFWwindow* window) {
  IMGUI_CHECKVERSION();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGuiContext* context = ImGui::CreateContext();
  std::unique_ptr<ImGuiLayer> layer(new ImGuiLayer(window, context));
  ImGui::SetCurrentContext(context);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini next to the study database
  io.ConfigFlags |= ImGuiConfigFlags_NavEnableKeyboard;
  ImGui::StyleColorsDark();
  layer->platform_ = ImGui_ImplGlfw_InitForOpenGL(window, false);
  layer->renderer_ = layer->platform_ && ImGui_ImplOpenGL3_Init("#version 410 core");
  if (previous) ImGui::SetCurrentContext(previous);
  if (!layer->renderer_) return common::failure("", "", "could not initialise Dear ImGui on the GLFW/OpenGL window");
  return layer;
}

ImGuiLayer::~ImGuiLayer() {
  glfwMakeContextCurrent(window_);
  ImGui::SetCurrentContext(context_);
  if (renderer_) ImGui_ImplOpenGL3_Shutdown();
  if (platform_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext(context_);
}

void ImGuiLayer::make_current() const { ImGui::SetCurrentContext(context_); }

void ImGuiLayer::begin_frame() {
  glfwMakeContextCurrent(window_);
  make_current();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void ImGuiLayer::end_frame() {
  make_current();
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

bool ImGuiLayer::wants_mouse() const {
  make_current();
  return ImGui::GetIO().WantCaptureMouse;
}
bool ImGuiLayer::wants_keyboard() const {
  make_current();
  return ImGui::GetIO().WantCaptureKeyboard;
}

void ImGuiLayer::on_mouse_button(int button, int action, int mods) {
  make_current();
  ImGui_ImplGlfw_MouseButtonCallback(window_, button, action, mods);
}
void ImGuiLayer::on_scroll(double dx, double dy) {
  make_current();
  ImGui_ImplGlfw_ScrollCallback(window_, dx, dy);
}
void ImGuiLayer::on_key(int key, int scancode, int action, int mods) {
  make_current();
  ImGui_ImplGlfw_KeyCallback(window_, key, scancode, action, mods);
}
void ImGuiLayer::on_char(unsigned int c) {
  make_current();
  ImGui_ImplGlfw_CharCallback(window_, c);
}
void ImGuiLayer::on_focus(int focused) {
  make_current();
  ImGui_ImplGlfw_WindowFocusCallback(window_, focused);
}
void ImGuiLayer::on_cursor_enter(int entered) {
  make_current();
  ImGui_ImplGlfw_CursorEnterCallback(window_, entered);
}

}  // namespace heritage::study::app
