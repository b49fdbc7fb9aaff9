// prtlab/sampling/sample_set.h — the sample directions every vertex's transfer integrates over.
//
// make_sample_set builds transfer/lesson.h's SampleSet: n stratified uniform directions on the
// sphere (sample_sphere_stratified, so the same (n, seed) gives the same set on every
// machine), the real SH basis at each (sh.h: z-up, CS phase, k = l(l+1)+m), and the Monte
// Carlo weight 4π/n — the solid angle per sample, i.e. 1/(pdf·n) with pdf = 1/(4π). Then
//     ∫ f(ω) dω ≈ weight · Σ_i f(ω_i).
// Half the samples are below any given surface's horizon; the transfer code skips them.
#pragma once

#include <cstddef>
#include <cstdint>

#include "transfer/lesson.h"

namespace prt {

/// order ≥ 0 (InputError "order"), n ≥ 1 (InputError "samples"). Prefer square n
/// (sphere_sampling.h: the strata grid).
SampleSet make_sample_set(int order, size_t n, uint64_t seed);

}  // namespace prt
