// The eigenvalues and eigenvectors of a small symmetric matrix, by cyclic Jacobi rotations.
//
// Slow for big matrices, exact to rounding for the 3x3 and 4x4 ones it serves (a shape's
// covariance in shape_frame, Horn's quaternion matrix in the retargeting's rotation fit), and
// deterministic: the same matrix gives the same bits on every run, which the rig's
// determinism rests on.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace a3d {

template <int N>
struct SymmetricEigen {
  std::array<double, N> values{};  // descending
  // vectors[i] belongs to values[i]; together orthonormal to rounding.
  std::array<std::array<double, N>, N> vectors{};
};

// `matrix[row][column]`, symmetric (only what is above the diagonal and on it is read).
template <int N>
SymmetricEigen<N> symmetric_eigen(const std::array<std::array<double, N>, N>& matrix) {
  double a[N][N];
  double v[N][N];
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      a[i][j] =
          i <= j ? matrix[std::size_t(i)][std::size_t(j)] : matrix[std::size_t(j)][std::size_t(i)];
      v[i][j] = i == j ? 1.0 : 0.0;
    }
  for (int sweep = 0; sweep < 64; ++sweep) {
    double off = 0.0, diagonal = 0.0;
    for (int p = 0; p < N; ++p) {
      diagonal += a[p][p] * a[p][p];
      for (int q = p + 1; q < N; ++q) off += a[p][q] * a[p][q];
    }
    if (off <= 1e-32 * diagonal || off == 0.0) break;
    for (int p = 0; p + 1 < N; ++p)
      for (int q = p + 1; q < N; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0);
        const double s = t * c;
        for (int k = 0; k < N; ++k) {  // a <- a J (columns p, q)
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < N; ++k) {  // a <- J^T a (rows p, q)
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < N; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  std::array<int, N> order{};
  for (int i = 0; i < N; ++i) order[std::size_t(i)] = i;
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return a[x][x] > a[y][y]; });
  SymmetricEigen<N> result;
  for (int i = 0; i < N; ++i) {
    const int c = order[std::size_t(i)];
    result.values[std::size_t(i)] = a[c][c];
    for (int k = 0; k < N; ++k) result.vectors[std::size_t(i)][std::size_t(k)] = v[k][c];
  }
  return result;
}

}  // namespace a3d
