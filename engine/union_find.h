// Disjoint sets over 0..n-1 (union-find with path halving): connected components of meshes,
// voxels and graphs. The smaller index becomes the representative, so the result of a sequence
// of unions does not depend on the order of the two arguments.
#pragma once

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace a3d {

class UnionFind {
 public:
  explicit UnionFind(std::size_t size) : parent_(size) {
    std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];  // path halving keeps the trees flat
      x = parent_[x];
    }
    return x;
  }
  // Returns whether the two were in different sets.
  bool unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent_[std::max(a, b)] = std::min(a, b);
    return true;
  }
  bool is_root(std::uint32_t x) const { return parent_[x] == x; }
  std::size_t size() const { return parent_.size(); }

 private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace a3d
