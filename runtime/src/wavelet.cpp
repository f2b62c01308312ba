#include "wavanim/runtime/wavelet.h"

#include <algorithm>

namespace wavanim::wavelet {

int LevelCount(int n) {
  int levels = 0;
  for (int m = n; m > 1; m = (m + 1) / 2) ++levels;
  return levels;
}

int ApproximationLength(int n, int levels) {
  int m = n;
  for (int l = 0; l < levels && m > 1; ++l) m = (m + 1) / 2;
  return m;
}

// Lagrange weights at position 2i + 1 (fine-sample units) of the evens at
// positions 2k, k in [first, first + count): the polynomial of degree
// count - 1 through them, evaluated at the odd sample.
int PredictStencil(int i, int evens, int* index, double* weight) {
  const int count = std::min(4, evens);
  // Centred window {i-1, i, i+1, i+2}, shifted inside [0, evens).
  int first = i - (count - 1) / 2;
  first = std::clamp(first, 0, evens - count);
  const double x = 2.0 * i + 1.0;
  for (int a = 0; a < count; ++a) {
    const double xa = 2.0 * (first + a);
    double w = 1.0;
    for (int b = 0; b < count; ++b) {
      if (b == a) continue;
      const double xb = 2.0 * (first + b);
      w *= (x - xb) / (xa - xb);
    }
    index[a] = first + a;
    weight[a] = w;
  }
  return count;
}

int UpdateStencil(int i, int odds, int* index, double* weight) {
  const bool has_left = i - 1 >= 0 && i - 1 < odds, has_right = i < odds;
  int count = 0;
  const double w = has_left && has_right ? 0.25 : 0.5;
  if (has_left) index[count] = i - 1, weight[count++] = w;
  if (has_right) index[count] = i, weight[count++] = w;
  return count;
}

namespace {

template <typename T>
T Predict(const T* s, int i, int evens) {
  if (i >= 1 && i + 2 < evens) return (T(9) * (s[i] + s[i + 1]) - (s[i - 1] + s[i + 2])) * T(1.0 / 16.0);
  int index[4];
  double weight[4];
  const int count = PredictStencil(i, evens, index, weight);
  double sum = 0.0;
  for (int k = 0; k < count; ++k) sum += weight[k] * static_cast<double>(s[index[k]]);
  return static_cast<T>(sum);
}

template <typename T>
T Update(const T* d, int i, int odds) {
  int index[2];
  double weight[2];
  const int count = UpdateStencil(i, odds, index, weight);
  T sum = T(0);
  for (int k = 0; k < count; ++k) sum += static_cast<T>(weight[k]) * d[index[k]];
  return sum;
}

int ClampLevels(int n, int levels) {
  const int all = LevelCount(n);
  return levels < 0 || levels > all ? all : levels;
}

}  // namespace


template <typename T>
void Forward(std::span<T> x, std::span<T> scratch, int levels) {
  levels = ClampLevels(static_cast<int>(x.size()), levels);
  int m = static_cast<int>(x.size());
  for (int level = 0; level < levels; ++level, m = (m + 1) / 2) {
    const int evens = (m + 1) / 2, odds = m / 2;
    T* s = scratch.data();
    T* d = scratch.data() + evens;
    for (int i = 0; i < evens; ++i) s[i] = x[2 * i];
    for (int i = 0; i < odds; ++i) d[i] = x[2 * i + 1];
    for (int i = 0; i < odds; ++i) d[i] -= Predict(s, i, evens);
    for (int i = 0; i < evens; ++i) s[i] += Update(d, i, odds);
    std::copy(scratch.begin(), scratch.begin() + m, x.begin());
  }
}

template <typename T>
void Inverse(std::span<T> x, std::span<T> scratch, int levels) {
  const int n = static_cast<int>(x.size());
  levels = ClampLevels(n, levels);
  for (int level = levels - 1; level >= 0; --level) {
    int m = n;
    for (int l = 0; l < level; ++l) m = (m + 1) / 2;  // the length this level split
    const int evens = (m + 1) / 2, odds = m / 2;
    T* s = x.data();
    T* d = x.data() + evens;
    for (int i = 0; i < evens; ++i) s[i] -= Update(d, i, odds);
    for (int i = 0; i < odds; ++i) d[i] += Predict(s, i, evens);
    for (int i = 0; i < evens; ++i) scratch[2 * i] = s[i];
    for (int i = 0; i < odds; ++i) scratch[2 * i + 1] = d[i];
    std::copy(scratch.begin(), scratch.begin() + m, x.begin());
  }
}

template void Forward<float>(std::span<float>, std::span<float>, int);
template void Forward<double>(std::span<double>, std::span<double>, int);
template void Inverse<float>(std::span<float>, std::span<float>, int);
template void Inverse<double>(std::span<double>, std::span<double>, int);

}  // namespace wavanim::wavelet
