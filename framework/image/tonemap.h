// prtlab/image/tonemap.h — linear radiance → 8-bit sRGB, the one display transform.
//
// References
//   [IEC61966]  IEC 61966-2-1:1999, sRGB; the piecewise OETF below (the "sRGB transfer
//               function": linear segment 12.92·v up to 0.0031308, then 1.055·v^(1/2.4) − 0.055).
//
// The tone map, fixed for every PNG prtlab writes (renders, the viewer's screenshots, the
// grader's references), in this order:
//   1. exposure:  v = radiance · 2^exposure          (exposure in stops, RenderSettings)
//   2. clamp:     v = min(max(v, 0), 1)              per channel
//   3. encode:    e = srgb_oetf(v)                   [IEC61966]
//   4. quantise:  byte = floor(255·e + 0.5)
// Why a plain clamp and not Reinhard v/(1+v): the lesson compares renders with references and
// reads values off them. A clamp keeps every value below 1 exactly linear-then-sRGB, so a
// diffuse white patch under unit irradiance has a predictable byte; Reinhard bends all mid-tones
// (0.5 would become 0.33) and makes "1/π missing" and "exposure +1" look alike. HDR detail
// above 1 is what the EXR output is for.
// Applying the OETF twice (a classic mistake) maps 0.5 to 224 instead of 188: tests check 188.
#pragma once

#include <glm/vec3.hpp>

#include "image/image.h"

namespace prt {

/// The sRGB OETF on [0, 1] (linear → encoded); values outside are clamped first.
double srgb_oetf(double linear);
/// Its inverse (encoded → linear), for reading PNGs back.
double srgb_eotf(double encoded);

/// Steps 1–4 for one channel value: the byte a PNG pixel gets.
unsigned char tonemap_channel(double radiance, double exposure);

/// The whole image through steps 1–4. NaN or Inf pixels throw NumericError("tonemap", …):
/// a NaN must never become a silent black pixel.
Image8 tonemap_to_srgb8(const Image& linear, double exposure);

}  // namespace prt
