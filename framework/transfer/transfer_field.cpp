// TransferField's failure path (the interpolation itself is inline, in lesson.h).
#include <string>

#include "core/error.h"
#include "transfer/lesson.h"

namespace prt {

void TransferField::bad_hit(const SampleHit& hit) const {
  const std::string what =
      hit.triangle == UINT32_MAX
          ? "interpolate() needs a hit: this sample's ray escaped (triangle == UINT32_MAX; "
            "check vis.occluded[i] first)"
          : "interpolate(): triangle " + std::to_string(hit.triangle) + " out of range (" +
                std::to_string(triangles_) + " triangles)";
  assert_fail("hit.triangle < triangles", __FILE__, __LINE__, what.c_str());
}

}  // namespace prt
