// The text form of `prtlab info`'s JSON summaries (info_text.h).
#include "cli/info_text.h"

#include <cstdio>
#include <string>

namespace prt::cli {
namespace {

using json = nlohmann::json;

std::string num(const json& v) {
  if (v.is_null()) return "-";
  if (v.is_number_float()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
    return buf;
  }
  return v.dump(-1, ' ', false, json::error_handler_t::replace);  // a Latin-1 file name
}

std::string vec_text(const json& v) {
  std::string s = "(";  // appended: GCC 12's -Wrestrict misfires on "literal" + std::string
  return s.append(num(v[0])).append(", ").append(num(v[1])).append(", ").append(num(v[2])).append(
      ")");
}

void print_mesh_text(const json& m, const char* indent) {
  std::printf("%svertices %s, triangles %s, zero-area triangles %s, unreferenced vertices %s\n",
              indent, num(m["vertices"]).c_str(), num(m["triangles"]).c_str(),
              num(m["zero_area_triangles"]).c_str(), num(m["unreferenced_vertices"]).c_str());
  std::printf("%sbounds %s .. %s (diagonal %s), surface area %s\n", indent,
              vec_text(m["bounds"]["min"]).c_str(), vec_text(m["bounds"]["max"]).c_str(),
              num(m["bounds"]["diagonal"]).c_str(), num(m["surface_area"]).c_str());
}

void print_envmap_text(const json& e, const char* indent) {
  const bool cube = e["layout"] == "cubemap";
  std::printf("%ssource %s, %s %sx%s%s (%s texels)\n", indent,
              e["source"].get<std::string>().c_str(), cube ? "cubemap" : "lat-long",
              num(e["width"]).c_str(), num(e["height"]).c_str(), cube ? " per face" : "",
              num(e["texels"]).c_str());
  for (const char* k : {"min", "max", "mean"})
    std::printf("%s%-5s radiance RGB %s\n", indent, k, vec_text(e[k]).c_str());
  std::printf("%spower (radiance x sr) RGB %s\n", indent, vec_text(e["power"]).c_str());
  std::printf(
      "%sinvalid texels zeroed by clamp_invalid: %s; compression-noise texels set to 0: %s%s\n",
      indent, num(e["invalid_clamped"]).c_str(), num(e["noise_clamped"]).c_str(),
      e["noise_clamped"] == 0 ? "" : (" (min " + num(e["noise_min"]) + ")").c_str());
}

void print_warnings(const json& j) {
  for (const auto& w : j.value("warnings", json::array()))
    std::printf("warning: %s\n", w.get<std::string>().c_str());
}

}  // namespace

void print_info_text(const std::string& path, const json& j) {
  const std::string type = j["type"];
  std::printf("%s: valid %s\n", path.c_str(), type.c_str());
  if (type == "mesh") {
    print_mesh_text(j, "  ");
    std::printf("  normals: %s\n", j["normals"]["note"].get<std::string>().c_str());
  } else if (type == "envmap") {
    print_envmap_text(j, "  ");
  } else if (type == "precompute directory") {
    for (const auto& f : j["files"]) {
      std::string shape;
      for (const auto& d : f["shape"]) shape += (shape.empty() ? "" : ", ") + d.dump();
      std::printf("  %s: %s [%s], sha256 %s\n", f["name"].get<std::string>().c_str(),
                  f["dtype"].get<std::string>().c_str(), shape.c_str(),
                  f["sha256"].get<std::string>().substr(0, 16).c_str());
    }
    std::printf("  %s\n", j["scene_checked"].get<bool>()
                              ? "computed for the given scene"
                              : "(give --scene SCENE to check what it was computed for)");
  } else if (type == "array") {
    std::string shape;
    for (const auto& d : j["shape"]) shape += (shape.empty() ? "" : ", ") + d.dump();
    std::printf("  dtype %s, shape [%s], min %s, max %s, NaN %s, Inf %s\n",
                j["dtype"].get<std::string>().c_str(), shape.c_str(), num(j["min"]).c_str(),
                num(j["max"]).c_str(), num(j["nan"]).c_str(), num(j["inf"]).c_str());
    if (j.contains("looks_like"))
      std::printf("  looks like: %s\n", j["looks_like"].get<std::string>().c_str());
  } else if (type == "scene") {
    std::printf("  name: %s\n", j["name"].get<std::string>().c_str());
    std::printf("  materials:\n");
    for (const auto& m : j["materials"])
      std::printf("    %s: %s, albedo %s\n", m["name"].get<std::string>().c_str(),
                  m["type"].get<std::string>().c_str(), num(m["albedo"]).c_str());
    std::printf("  objects:\n");
    for (const auto& o : j["objects"]) {
      std::printf("    %s: %s, material %s\n", o["name"].get<std::string>().c_str(),
                  o["source"].get<std::string>().c_str(), o["material"].get<std::string>().c_str());
      print_mesh_text(o, "      ");
    }
    std::printf("  scene mesh:\n");
    print_mesh_text(j["mesh"], "    ");
    std::printf("  envmap:\n");
    print_envmap_text(j["envmap"], "    ");
    const json& p = j["prt"];
    std::string modes;
    for (const auto& m : p["modes"]) modes += (modes.empty() ? "" : ", ") + m.get<std::string>();
    std::printf("  prt: order %s (%s coefficients), samples %s, bounces %s, seed %s\n",
                num(p["order"]).c_str(), num(p["coeffs"]).c_str(), num(p["samples"]).c_str(),
                num(p["bounces"]).c_str(), num(p["seed"]).c_str());
    std::printf("  modes: %s\n", modes.c_str());
    std::printf("  precompute stages (what `prtlab precompute` would do now):\n");
    for (const auto& s : j["stages"]) {
      const std::string status = s["status"], reason = s["reason"];
      std::printf("    %s: %s%s%s\n", s["name"].get<std::string>().c_str(),
                  status == "computed" ? "compute" : status.c_str(), reason.empty() ? "" : ", ",
                  reason.c_str());
    }
    const json& c = j["camera"];
    std::printf("  camera: eye %s, target %s, up %s, fov %s deg, %sx%s\n",
                vec_text(c["eye"]).c_str(), vec_text(c["target"]).c_str(),
                vec_text(c["up"]).c_str(), num(c["fov_deg"]).c_str(), num(c["width"]).c_str(),
                num(c["height"]).c_str());
    std::printf("  render: exposure %s, light rotation %s deg\n",
                num(j["render"]["exposure"]).c_str(),
                vec_text(j["render"]["light_rotation_deg"]).c_str());
  }
  print_warnings(j);
}

}  // namespace prt::cli
