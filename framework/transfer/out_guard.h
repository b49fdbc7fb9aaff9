// prtlab/transfer/out_guard.h — a lesson's output array with a guard after it.
//
// A part writes out[0 … n) (Part 1: n = (order+1)²·3; Parts 2–4: n = coeffs per vertex). A loop
// one k or one band too far (k <= coeffs, a wrong sh_count) used to write past it unseen: into
// the heap after Part 1's vector (full marks, undefined behaviour) or into the next vertex's row
// of the transfer (a wrong coefficient 0 there, and a data race between threads). GuardedOut
// hands the part n zeroed entries followed by n guard entries and names the first one written.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace prt {

class GuardedOut {
 public:
  /// n entries for the part, then n guard entries.
  explicit GuardedOut(size_t n);
  /// Zeroes the n entries and refills the guard; returns the n entries (the part's `out`).
  double* reset();
  /// Throws LessonError ("PART (the LESSON lesson's code) wrote past the end of out WHERE:
  /// out[i] changed, and out has n entries (LAYOUT)") when a guard entry changed.
  void check(const std::string& part, const std::string& lesson, const std::string& where,
             const std::string& layout) const;
  double* data() { return buf_.data(); }
  const double* cdata() const { return buf_.data(); }
  size_t size() const { return n_; }

 private:
  size_t n_;
  std::vector<double> buf_;
};

/// Parts 2–4: the checked row of vertex v (layout "out[k] with k < samples.coeffs = n") copied
/// to dst, its row of the transfer array.
void keep_vertex_row(const GuardedOut& row, const char* part, const std::string& lesson, size_t v,
                     double* dst);

}  // namespace prt
