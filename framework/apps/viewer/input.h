// prtlab/apps/viewer/input.h — the mouse and keys of one viewer frame, outside the panel.
//
// Read after ImGui::NewFrame from ImGui's IO, which its GLFW backend feeds through the window's
// callbacks (mouse position and buttons, the wheel), and keys from GLFW; so the viewer installs
// no callback of its own and keeps no global state. Input the panel wants (io.WantCapture*) is
// ignored. Keys act once per press, not while held.
//   left drag   orbit (orbit_camera.h)        wheel  zoom
//   right drag  turn the light (X by vertical, Y by horizontal motion)
//   P screenshot   R reload shaders and data   H hide/show the panel   L shading   Esc quit
#pragma once

struct GLFWwindow;

namespace prt::viewer {

struct FrameInput {
  float orbit_dx = 0, orbit_dy = 0;  ///< left-drag pixels this frame
  float light_dx = 0, light_dy = 0;  ///< right-drag pixels this frame
  float wheel = 0;                   ///< wheel steps (positive: away from the user)
  bool screenshot = false;           ///< P pressed
  bool reload = false;               ///< R pressed
  bool toggle_panel = false;         ///< H pressed
  bool cycle_shading = false;        ///< L pressed: PRT only → hybrid → lights only
  bool quit = false;                 ///< Esc
};

class InputReader {
 public:
  /// This frame's input (call once per frame, between ImGui::NewFrame and ImGui::Render).
  FrameInput read(GLFWwindow* window);

 private:
  bool p_down_ = false, r_down_ = false, h_down_ = false, l_down_ = false;  ///< held last frame
};

}  // namespace prt::viewer
