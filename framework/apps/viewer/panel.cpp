#include "apps/viewer/panel.h"

#include <algorithm>
#include <cstdio>

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include "render/vk_check.h"

namespace prt::viewer {
namespace {

// The panel's width is about kItemWidth + the longest label (~60 px) + padding: under 200 px
// at ImGui's default 13 px font, left of a centred object in a 640×480 window.
constexpr float kItemWidth = 110.0f;
constexpr float kWrapWidth = 190.0f;  // error messages wrap here instead of widening the panel
const ImVec4 kErrorColour(1, 0.4f, 0.4f, 1);

const char* view_name(View v) {
  switch (v) {
    case View::Student:
      return "student";
    case View::Reference:
      return "reference";
    case View::Difference:
      return "difference";
  }
  return "student";
}

/// A short form of an error for the panel: its first line, the directory of a leading file
/// path dropped, at most kErrorChars characters (about three wrapped lines). The whole text is
/// the tooltip, and the viewer prints each error once on stderr.
std::string short_error(const std::string& text) {
  std::string s = text.substr(0, text.find('\n'));
  if (!s.empty() && s[0] == '/') {
    const size_t colon = s.find(':');
    const size_t slash = s.rfind('/', colon);
    if (slash != std::string::npos) s = s.substr(slash + 1);
  }
  constexpr size_t kErrorChars = 80;
  if (s.size() > kErrorChars) {
    size_t n = kErrorChars - 3;
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;  // a UTF-8 boundary
    s = s.substr(0, n) + "...";
  }
  return s;
}

void wrapped_error(const std::string& text) {
  if (text.empty()) return;
  ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + kWrapWidth);
  ImGui::TextColored(kErrorColour, "%s", short_error(text).c_str());
  ImGui::PopTextWrapPos();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text.c_str());
}

}  // namespace

bool draw_panel(ViewSettings& s, const PanelStatus& st) {
  if (!s.show_panel) return false;
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::Begin("prtlab", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::PushItemWidth(kItemWidth);
  if (st.frame_samples > 0)
    ImGui::Text("frame %.1f ms (%.0f fps)", 1e3 * st.frame_s,
                st.frame_s > 0 ? 1.0 / st.frame_s : 0.0);
  else
    ImGui::TextUnformatted("frame -- ms");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("median interval of the last %zu frames (wall clock, not GPU time)",
                      st.frame_samples);
  const bool have_prt = st.modes && !st.modes->empty();
  if (have_prt) {
    if (ImGui::BeginCombo("mode", to_string(s.mode))) {
      for (TransferMode m : *st.modes)
        if (ImGui::Selectable(to_string(m), m == s.mode)) s.mode = m;
      ImGui::EndCombo();
    }
    ImGui::SliderInt("SH order", &s.order, 0, s.max_order);
    if (st.have_lights && ImGui::BeginCombo("shading", to_string(s.hybrid))) {
      for (HybridMode m : {HybridMode::PrtOnly, HybridMode::Hybrid, HybridMode::LightsOnly})
        if (ImGui::Selectable(to_string(m), m == s.hybrid)) s.hybrid = m;
      ImGui::EndCombo();
    }
    if (st.have_reference && ImGui::BeginCombo("view", view_name(s.view))) {
      for (View v : {View::Student, View::Reference, View::Difference})
        if (ImGui::Selectable(view_name(v), v == s.view)) s.view = v;
      ImGui::EndCombo();
    }
  } else {
    ImGui::TextUnformatted("no --prt: Lambert");
  }
  ImGui::SliderFloat("exposure", &s.exposure, -8.0f, 8.0f, "%.2f");
  ImGui::SliderFloat3("light", s.light_deg, -180.0f, 180.0f, "%.0f");
  ImGui::Checkbox("auto-spin", &s.auto_spin);
  const bool shot = ImGui::Button("screenshot (P)");
  ImGui::SameLine();
  ImGui::TextDisabled("H: hide");
  wrapped_error(st.shader_error);
  wrapped_error(st.data_error);
  if (ImGui::CollapsingHeader("info")) {
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + kWrapWidth);
    ImGui::TextWrapped("%s", st.device.c_str());
    ImGui::TextWrapped("%s: %zu vertices", st.scene.c_str(), st.vertices);
    ImGui::TextWrapped("shader: %s", st.lesson_shader.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::PopItemWidth();
  ImGui::End();
  return shot;
}

ImGuiLayer::ImGuiLayer(GLFWwindow* window, const vk::Instance& instance, const vk::Device& device,
                       const vk::CommandPool& pool, VkRenderPass render_pass,
                       uint32_t image_count) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the user's directory
  // install_callbacks: ImGui's backend owns the window's input callbacks; input.h reads its IO.
  ImGui_ImplGlfw_InitForVulkan(window, true);
  VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16};
  VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dpi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  dpi.maxSets = 16;
  dpi.poolSizeCount = 1;
  dpi.pPoolSizes = &pool_size;
  VkDescriptorPool raw = VK_NULL_HANDLE;
  PRT_VK(vkCreateDescriptorPool(device.handle(), &dpi, nullptr, &raw));
  pool_ = vk::DescriptorPool(device.handle(), raw);
  ImGui_ImplVulkan_InitInfo ii{};
  ii.Instance = instance.handle();
  ii.PhysicalDevice = device.physical();
  ii.Device = device.handle();
  ii.QueueFamily = device.queue_family();
  ii.Queue = device.queue();
  ii.DescriptorPool = pool_.get();
  ii.MinImageCount = 2;
  ii.ImageCount = image_count;
  ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  ImGui_ImplVulkan_Init(&ii, render_pass);
  pool.submit_and_wait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
  ImGui_ImplVulkan_DestroyFontUploadObjects();
}

ImGuiLayer::~ImGuiLayer() {
  ImGui_ImplVulkan_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void ImGuiLayer::new_frame() {
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void ImGuiLayer::end_frame() { ImGui::Render(); }

void ImGuiLayer::record(VkCommandBuffer cmd) const {
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
}

}  // namespace prt::viewer
