// prtlab/glossy/glossy_memory.cpp — the size estimate and the storage-buffer check.
#include "glossy/glossy_memory.h"

#include <cstdio>

#include "core/error.h"
#include "sh/sh.h"

namespace prt {
namespace {

std::string mib(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MiB", double(bytes) / (1024.0 * 1024.0));
  return buf;
}

std::string grouped(uint64_t n) {  // 20480 → "20,480"
  std::string s = std::to_string(n), out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

uint64_t coeffs_sq(int order) {
  const uint64_t k = uint64_t(order + 1) * uint64_t(order + 1);
  return k * k;
}

}  // namespace

uint64_t glossy_matrix_bytes(size_t vertices, int order, GlossyPrecision precision) {
  return uint64_t(vertices) * coeffs_sq(order) * uint64_t(bytes_per_value(precision));
}

std::string format_glossy_memory(size_t vertices, int order, GlossyPrecision precision,
                                 uint64_t limit) {
  const int k = sh_count(order);
  return "glossy transfer: " + grouped(vertices) + " vertices × " + std::to_string(k) + " × " +
         std::to_string(k) + " × " + std::to_string(bytes_per_value(precision)) + " B (" +
         (precision == GlossyPrecision::F16 ? "float16" : "float32") +
         ") = " + mib(glossy_matrix_bytes(vertices, order, precision)) + " (limit " + mib(limit) +
         ")";
}

void check_glossy_memory(size_t vertices, int order, GlossyPrecision precision,
                         const std::string& file, const std::string& field, uint64_t limit) {
  const uint64_t bytes = glossy_matrix_bytes(vertices, order, precision);
  if (bytes <= limit) return;
  std::string msg = "the glossy transfer matrices need " + mib(bytes) + " (" + grouped(vertices) +
                    " glossy vertices at order " + std::to_string(order) + "), more than the " +
                    mib(limit) +
                    " storage-buffer range of lavapipe (maxStorageBufferRange). Options:";
  int fit = order - 1;
  while (fit >= 0 && glossy_matrix_bytes(vertices, fit, precision) > limit) --fit;
  if (fit >= 0)
    msg += " a lower order (order " + std::to_string(fit) + ": " +
           mib(glossy_matrix_bytes(vertices, fit, precision)) + ");";
  if (precision == GlossyPrecision::F32) {
    const uint64_t half = glossy_matrix_bytes(vertices, order, GlossyPrecision::F16);
    msg += " float16 storage (" + mib(half) + (half <= limit ? "" : ", not enough alone") +
           ": \"prt\": {\"glossy_precision\": \"float16\"} in the scene, docs/glossy.md#float16);";
  }
  const uint64_t per_vertex = coeffs_sq(order) * uint64_t(bytes_per_value(precision));
  msg += " fewer glossy vertices (at most " + grouped(limit / per_vertex) + " at order " +
         std::to_string(order) + ": a coarser mesh, or fewer objects with glossy materials)";
  throw InputError(file, field, msg);
}

}  // namespace prt
