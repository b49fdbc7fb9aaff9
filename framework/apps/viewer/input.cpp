#include "apps/viewer/input.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

namespace prt::viewer {

FrameInput InputReader::read(GLFWwindow* window) {
  const ImGuiIO& io = ImGui::GetIO();
  FrameInput in;
  if (!io.WantCaptureMouse) {
    // A drag moves from the second frame a button is held (MouseDownDuration 0 on the press
    // frame), so the motion before a press does not count.
    if (io.MouseDown[ImGuiMouseButton_Left] && io.MouseDownDuration[ImGuiMouseButton_Left] > 0) {
      in.orbit_dx = io.MouseDelta.x;
      in.orbit_dy = io.MouseDelta.y;
    }
    if (io.MouseDown[ImGuiMouseButton_Right] && io.MouseDownDuration[ImGuiMouseButton_Right] > 0) {
      in.light_dx = io.MouseDelta.x;
      in.light_dy = io.MouseDelta.y;
    }
    in.wheel = io.MouseWheel;
  }
  const bool p = glfwGetKey(window, GLFW_KEY_P) == GLFW_PRESS;
  const bool r = glfwGetKey(window, GLFW_KEY_R) == GLFW_PRESS;
  const bool h = glfwGetKey(window, GLFW_KEY_H) == GLFW_PRESS;
  const bool l = glfwGetKey(window, GLFW_KEY_L) == GLFW_PRESS;
  if (!io.WantCaptureKeyboard) {
    in.quit = glfwGetKey(window, GLFW_KEY_ESCAPE) == GLFW_PRESS;
    in.screenshot = p && !p_down_;
    in.reload = r && !r_down_;
    in.toggle_panel = h && !h_down_;
    in.cycle_shading = l && !l_down_;
  }
  p_down_ = p;
  r_down_ = r;
  h_down_ = h;
  l_down_ = l;
  return in;
}

}  // namespace prt::viewer
