#include "apps/viewer/prt_source.h"

#include "core/error.h"
#include "core/file_io.h"

namespace prt::viewer {

PrtSource::PrtSource(std::string prt_dir, std::string ref_dir, const Scene& scene, const Mesh& mesh,
                     const EnvMap& env)
    : prt_dir_(std::move(prt_dir)),
      ref_dir_(std::move(ref_dir)),
      scene_(scene),
      mesh_(mesh),
      keys_(scene_keys(scene, mesh, env)) {
  if (prt_dir_.empty()) return;
  const Generation g = open_generation(prt_dir_, {}, keys_);
  for (TransferMode m :
       {TransferMode::Unshadowed, TransferMode::Shadowed, TransferMode::Interreflected})
    if (g.lists(std::string("transfer_") + to_string(m) + ".npy")) modes_.push_back(m);
  if (modes_.empty())
    throw InputError(prt_dir_, "",
                     "no transfer_<mode>.npy in its meta.json (run `prtlab precompute`)");
}

void PrtSource::watch(TransferMode mode) {
  const std::string m = to_string(mode);
  watched_.clear();
  for (const std::string& p :
       {prt_dir_ + "/meta.json", prt_dir_ + "/light.npy", prt_dir_ + "/transfer_" + m + ".npy",
        glossy_transfer_file(prt_dir_, m)})
    watched_.emplace_back(p, file_mtime_ns(p));
  if (!ref_dir_.empty())
    for (const std::string& p : {ref_dir_ + "/meta.json", ref_dir_ + "/transfer_" + m + ".npy"})
      watched_.emplace_back(p, file_mtime_ns(p));
}

bool PrtSource::changed_on_disk() const {
  for (const auto& [path, mtime] : watched_)
    if (file_mtime_ns(path) != mtime) return true;
  return false;
}

void PrtSource::load(TransferMode mode) {
  watch(mode);  // first: a bad file is then reported once, not every frame
  const std::string m = to_string(mode);
  // One generation of DIR for the diffuse and glossy arrays (load_render_arrays): read apart,
  // a publish in between paired one precompute's light with another's glossy matrices.
  RenderArrays st = load_render_arrays(prt_dir_, m, scene_, mesh_, keys_, /*hybrid=*/false);
  PrtArrays rf =
      ref_dir_.empty() ? PrtArrays{} : load_prt_arrays(ref_dir_, m, mesh_.vertex_count(), keys_);
  student_ = std::move(st.prt);
  glossy_ = std::move(st.glossy);
  reference_ = std::move(rf);
}

void PrtSource::bind(vk::MeshPass& pass, View view) const {
  const bool ref_first = view == View::Reference;
  const bool ref = has_reference();
  pass.set_transfer(ref_first ? reference_.transfer : student_.transfer, student_.coeffs,
                    ref_first ? reference_.transfer_file : student_.transfer_file,
                    ref ? (ref_first ? &student_.transfer : &reference_.transfer) : nullptr);
  if (glossy_.precision == GlossyPrecision::F16)  // bound as binary16 (docs/glossy.md#float16)
    pass.set_glossy_f16(glossy_.half_matrices, glossy_.row_of_vertex, glossy_.factors,
                        glossy_.bands, glossy_.source);
  else if (!glossy_.empty())
    pass.set_glossy(glossy_.matrices, glossy_.row_of_vertex, glossy_.factors, glossy_.bands,
                    glossy_.source);
}

}  // namespace prt::viewer
