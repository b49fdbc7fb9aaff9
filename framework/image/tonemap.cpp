#include "image/tonemap.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace prt {

double srgb_oetf(double v) {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;  // [IEC61966]
}

double srgb_eotf(double e) {
  e = std::clamp(e, 0.0, 1.0);
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

unsigned char tonemap_channel(double radiance, double exposure) {
  const double v = std::clamp(radiance * std::exp2(exposure), 0.0, 1.0);
  return static_cast<unsigned char>(std::floor(255.0 * srgb_oetf(v) + 0.5));
}

Image8 tonemap_to_srgb8(const Image& img, double exposure) {
  Image8 out;
  out.width = img.width;
  out.height = img.height;
  out.rgb.resize(img.rgb.size());
  for (size_t i = 0; i < img.rgb.size(); ++i) {
    const float v = img.rgb[i];
    if (!std::isfinite(v)) {
      const size_t p = i / 3;
      throw NumericError("tonemap", "pixel (" + std::to_string(p % img.width) + ", " +
                                        std::to_string(p / img.width) + ") channel " +
                                        "RGB"[i % 3] + " is " + (std::isnan(v) ? "NaN" : "Inf"));
    }
    out.rgb[i] = tonemap_channel(v, exposure);
  }
  return out;
}

}  // namespace prt
