// prtlab/render/mesh_pass.h — the mesh pass: per-vertex PRT diffuse (or Lambert) shading.
//
// Buffers: positions and normals (vertex attributes, vec3 float each), indices (uint32),
// transfer T [V, K] float32 as a storage buffer (set 0, binding 0; binding 2 = the reference
// transfer for the difference view), light L [K, 3] as a uniform buffer of K vec4 (binding 1;
// the pipeline is rebuilt when K changes, as the array size is a define). Shaders: one entry
// point per variant (framework/render/shaders/prt_mesh_{prt,lambert,difference,glossy}.vert,
// sharing prt_mesh_inputs.glsl) and prt_mesh.frag; defines give only the data's shape (K, the
// transfer attributes, the glossy order and precision). Loaded through a ShaderLibrary
// (render/shader_library.h): the framework's files are embedded, the lesson's read at run time.
// Transfer attributes: the Prt and PrtGlossy variants also get T as ⌈K/4⌉ vec4 vertex
// attributes (locations 2…, vertex binding 2: T [V, 4⌈K/4⌉] zero-padded) when they fit in
// maxVertexInputAttributes beside position and normal (K ≤ 120 on lavapipe's 32), and
// prt_transfer() reads those for the shaded vertex: lavapipe fetches attributes in SIMD, but
// gathers storage-buffer reads lane by lane (~4% of a 100k-vertex frame per coefficient,
// measured with `prtlab bench render`). The storage buffer stays bound for any other vertex
// and for the difference view, and is what a K too large for attributes uses.
// What each variant reads per vertex: Lambert position + normal; Prt position + (normal,
// declared, unused) + T as attributes (or K storage-buffer floats) + K light vec4 (uniform).
// A storage buffer larger than the device's maxStorageBufferRange (128 MiB on lavapipe:
// 1M vertices at order 5 is 144 MiB) is refused with an InputError giving the size, the
// limit and what to change, instead of a silently truncated binding.
// Glossy materials (docs/glossy.md; only when set_glossy was called): bindings 3–5 hold the
// glossy transfer matrices [Vg, K, K], the row of each vertex [V] int32 (−1: diffuse) and the
// lobe factors Ĝ_l [Vg, N+1]; the PrtGlossy variant (prt_mesh_glossy.vert) shades glossy
// vertices with framework/glossy/shaders/prt_glossy_shade.glsl and the rest as Prt.
// set_glossy_f16 binds the matrices as binary16 instead (docs/glossy.md#float16): binding 3 is
// then read as uint pairs with unpackHalf2x16 (define PRT_GLOSSY_F16).
// The hybrid (docs/hybrid.md; after attach_lights): the Hybrid variant (prt_mesh_hybrid.vert)
// shades PRT as Prt does and passes each light's ρ max(0, n·ω_j) and shadow lookup on; the
// Lights variant (prt_mesh_lights.vert) passes only those; both end in prt_mesh_hybrid.frag,
// which adds the shadow-mapped lights of set 1 (render/shadow_pass.h) per fragment. Each also
// has a "lit" pipeline (PRT_SHADOW_LIT: the lights added per vertex, prt_mesh.frag) for the
// triangles ShadowPass found need no taps (MeshDrawParams::split_indices: two indirect draws).
// The other variants' pipelines, layout and shaders are untouched by it: a frame without
// lights is the same bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "mesh/mesh.h"
#include "render/gpu_wait.h"
#include "render/shader_compiler.h"
#include "render/shader_library.h"
#include "render/vk_pipeline.h"

namespace prt::vk {

/// Hybrid: PRT (the light bound is the residual's) + the shadow-mapped lights of set 1
/// (render/shadow_pass.h, prt_mesh_hybrid.vert/.frag); Lights: those lights alone.
enum class MeshShading { Prt, Lambert, PrtDifference, PrtGlossy, Hybrid, Lights };
inline constexpr int kMeshShadings = 6;

struct MeshDrawParams {
  glm::mat4 view_proj{1.0f};
  int coeffs = 1;                  ///< K' ≤ K coefficients used
  float scale = 1.0f;              ///< 2^exposure for display; 1 for radiance output
  glm::vec3 lambert_dir{0, 1, 0};  ///< Lambert variant: unit direction to the light
  float lambert_radiance = 1.0f;   ///< Lambert variant: B = max(0, n·l) · this
  glm::vec3 eye{0.0f};             ///< PrtGlossy: camera position (view direction per vertex)
  VkDescriptorSet lights = VK_NULL_HANDLE;  ///< Hybrid, Lights: set 1 (ShadowPass::draw_params)
  VkBuffer shadow_coords = VK_NULL_HANDLE;  ///< Hybrid, Lights: the same, vertex attributes
  /// Hybrid, Lights: the split from ShadowPass::draw_params — when set, the triangles of list 0
  /// are drawn with the taps and those of list 1 with the variant's lit pipeline
  /// (PRT_SHADOW_LIT: the lights per vertex, prt_mesh.frag), or also with the taps when
  /// split_lit is false (the same triangles in the same order: the control); when null, the
  /// mesh's own index list, all with the taps.
  VkBuffer split_indices = VK_NULL_HANDLE;
  VkBuffer split_draws = VK_NULL_HANDLE;
  VkDeviceSize split_draws_offset = 0;  ///< of the two commands in split_draws
  bool split_lit = true;
};

class MeshPass {
 public:
  MeshPass(const Device& device, const CommandPool& pool, VkRenderPass render_pass,
           ShaderLibrary shaders);

  /// Upload the geometry (device-local). Resets the transfer (must be set again).
  void set_mesh(const Mesh& mesh);
  /// Transfer [V, K] row-major; V must equal the mesh's vertex count. reference: optional
  /// second transfer of the same shape for the difference view. source: the file, for errors.
  void set_transfer(const std::vector<float>& transfer, int coeffs, const std::string& source,
                    const std::vector<float>* reference = nullptr);
  /// Light [K, 3] row-major (already rotated), K = the transfer's K.
  void set_light(const std::vector<float>& light);
  /// Glossy arrays (glossy/glossy_arrays.h), after set_transfer, with the transfer's K:
  /// matrices [Vg·K·K], rows [V] (−1 for diffuse vertices), factors [Vg·bands].
  void set_glossy(const std::vector<float>& matrices, const std::vector<int32_t>& rows,
                  const std::vector<float>& factors, int bands, const std::string& source);
  /// The same with the matrices as binary16 bits [Vg·K·K], padded with one 0 half at the end
  /// when Vg·K·K is odd (glossy_arrays.h half_matrices): half the buffer, same shading.
  void set_glossy_f16(const std::vector<uint16_t>& half_matrices, const std::vector<int32_t>& rows,
                      const std::vector<float>& factors, int bands, const std::string& source);
  bool has_glossy() const { return glossy_bands_ > 0; }
  /// Enables the Hybrid and Lights variants: their pipeline layout is set 0 (this pass's) +
  /// set 1 = lights_layout (ShadowPass::set_layout()). Call once.
  void attach_lights(VkDescriptorSetLayout lights_layout);
  /// How many shadow-mapped lights the Hybrid and Lights variants shade (0..4: the define
  /// PRT_SHADOW_LIGHTS; their pipelines are rebuilt when it changes).
  void set_shadow_lights(int count) { shadow_lights_ = count; }
  /// Bind the positions (vertex binding 0) and indices and draw the mesh: a depth-only pass's
  /// draw with the caller's pipeline (render/shadow_pass.h).
  void draw_positions(VkCommandBuffer cmd) const;

  int coeffs() const { return coeffs_; }
  /// The vertex buffers, also usable as storage buffers (float x, y, z per vertex).
  VkBuffer positions_buffer() const { return positions_.handle(); }
  VkBuffer normals_buffer() const { return normals_.handle(); }
  /// The indices (uint32, 3 per triangle), also usable as a storage buffer.
  VkBuffer indices_buffer() const { return indices_.handle(); }
  uint32_t index_count() const { return index_count_; }
  size_t vertex_count() const { return vertices_; }
  bool has_reference() const { return has_reference_; }

  /// Compile the variant's pipeline now if it is missing or stale (InputError on a shader
  /// error): call before recording so that a failed compile never leaves a half-recorded
  /// command buffer.
  void prepare(MeshShading shading);
  /// Compile (on first use) the variant's pipeline and record the draw.
  void draw(VkCommandBuffer cmd, MeshShading shading, const MeshDrawParams& params);
  /// Whether a lesson shader file read from disk changed since the pipelines were built (the
  /// framework's are embedded and never change; the viewer then calls
  /// invalidate_pipelines(); the next prepare()/draw() recompiles). A compile error on reload
  /// is an InputError from prepare(): the viewer shows it and draws no mesh until a later
  /// save compiles — the old pipeline is gone by then (viewer/viewer.h).
  bool shaders_changed() const;
  void invalidate_pipelines();
  /// What a frame that never ends names (render/gpu_wait.h): the lesson's shader files the
  /// compiled pipelines read from disk, and what to look for in them.
  std::string hang_note() const {
    std::vector<std::string> files;
    for (const auto& v : variants_) files.insert(files.end(), v.files.begin(), v.files.end());
    return lesson_shader_hang_note(files);
  }

 private:
  struct Variant {
    Pipeline pipeline;
    int coeffs = 0;                  ///< K the pipeline was compiled for
    int shadow_lights = 0;           ///< PRT_SHADOW_LIGHTS it was compiled with (Hybrid, Lights)
    int shadow_binding = -1;         ///< vertex binding of the shadow coordinates (-1: none)
    int transfer_attributes = 0;     ///< vec4 transfer attributes it reads (0: storage buffer)
    std::vector<std::string> files;  ///< the files read from disk (ShaderSource::disk_files)
    std::vector<long long> mtimes;
  };
  /// lit: the Hybrid or Lights variant's pipeline for the triangles without taps.
  Variant build(MeshShading shading, bool lit = false) const;
  bool stale(const Variant& v) const;  ///< missing or built for another K
  Buffer make_storage(const void* data, size_t bytes, const char* what,
                      const std::string& source) const;
  Buffer make_uniform(const void* data, size_t bytes, const std::string& source) const;
  /// set_glossy / set_glossy_f16: `count` matrices in `bytes` bytes, float32 or binary16 (f16).
  void bind_glossy(const void* matrices, size_t bytes, size_t count, bool f16,
                   const std::vector<int32_t>& rows, const std::vector<float>& factors, int bands,
                   const std::string& source);

  const Device& device_;
  const CommandPool& pool_;
  VkRenderPass render_pass_;
  ShaderLibrary shaders_;
  DescriptorSetLayout set_layout_;
  PipelineLayout layout_;
  PipelineLayout lights_layout_;  ///< sets 0 + 1: the Hybrid and Lights variants (attach_lights)
  DescriptorSet set_;
  Buffer positions_, normals_, indices_, transfer_, transfer_ref_, light_;
  Buffer transfer_attr_;         ///< T [V, 4·transfer_attributes_] as a vertex buffer
  int transfer_attributes_ = 0;  ///< ⌈K/4⌉ if they fit the device's attribute limit, else 0
  Buffer glossy_matrices_, glossy_rows_, glossy_factors_;
  int glossy_bands_ = 0;
  bool glossy_f16_ = false;  ///< binding 3 holds binary16 pairs (set_glossy_f16)
  size_t vertices_ = 0;
  uint32_t index_count_ = 0;
  int coeffs_ = 0;
  int shadow_lights_ = 0;
  bool has_reference_ = false;
  /// One per MeshShading; Hybrid and Lights one per shadow-light count 0..4 (after the others),
  /// then their lit pipelines likewise.
  Variant variants_[kMeshShadings + 4 * 5];
  Variant& variant(MeshShading shading, bool lit = false);
};

/// InputError(source, "shape", …) if bytes > limit: the size, the limit, the device and the
/// remedies (lower --order, fewer vertices).
void check_storage_buffer_size(size_t bytes, size_t limit, const std::string& device_name,
                               const char* what, const std::string& source);

}  // namespace prt::vk
