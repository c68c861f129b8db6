#include <carbody/core/rigid_offset.hpp>

namespace carbody {

Mat6 rigid_offset_transform(const Vec3& offset) {
  // u_p = u + θ × r = u − r × θ  ⇒  the translation block couples θ through −[r]ₓ.
  Mat6 T = Mat6::Identity();
  Mat3 skew;
  skew << 0.0, -offset.z(), offset.y(),  //
      offset.z(), 0.0, -offset.x(),      //
      -offset.y(), offset.x(), 0.0;
  T.block<3, 3>(0, 3) = -skew;
  return T;
}

}  // namespace carbody
