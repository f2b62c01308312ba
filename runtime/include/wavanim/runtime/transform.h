// A joint's local (or model-space) transform as separate rotation, translation
// and scale, and its conversion to a matrix. Templated on the scalar so that
// the runtime works in float and the offline metrics in double with one code path.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace wavanim {

template <typename T>
struct TransformT {
  glm::qua<T> rotation{T(1), T(0), T(0), T(0)};  // glm order: (w, x, y, z)
  glm::vec<3, T> translation{T(0)};
  glm::vec<3, T> scale{T(1)};
};
using Transform = TransformT<float>;

// M = Translate(t) * Rotate(q) * Scale(s), the glTF / ozz convention.
template <typename T>
glm::mat<4, 4, T> ToMatrix(const TransformT<T>& x) {
  const glm::mat<3, 3, T> r = glm::mat3_cast(x.rotation);
  glm::mat<4, 4, T> m(T(1));
  for (int c = 0; c < 3; ++c) {
    for (int row = 0; row < 3; ++row) m[c][row] = r[c][row] * x.scale[c];
  }
  m[3] = glm::vec<4, T>(x.translation, T(1));
  return m;
}

// parent * local as transforms, for rigid chains (scales multiply, no shear):
// the model-space transform of a child from its parent's.
template <typename T>
TransformT<T> Compose(const TransformT<T>& parent, const TransformT<T>& local) {
  return {parent.rotation * local.rotation, parent.translation + parent.rotation * (parent.scale * local.translation),
          parent.scale * local.scale};
}

}  // namespace wavanim
