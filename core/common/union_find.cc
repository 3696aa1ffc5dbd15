#include "core/common/union_find.h"

#include <algorithm>
#include <numeric>
#include <utility>

namespace exomap::core {

UnionFind::UnionFind(size_t count)
    : parent_(count), size_(count, 1), smallest_(count), set_count_(static_cast<int32_t>(count)) {
  std::iota(parent_.begin(), parent_.end(), 0);
  std::iota(smallest_.begin(), smallest_.end(), 0);
}

int32_t UnionFind::Add() {
  const auto element = static_cast<int32_t>(parent_.size());
  parent_.push_back(element);
  size_.push_back(1);
  smallest_.push_back(element);
  ++set_count_;
  return element;
}

int32_t UnionFind::Root(int32_t element) {
  while (parent_[element] != element) {
    parent_[element] = parent_[parent_[element]];
    element = parent_[element];
  }
  return element;
}

int32_t UnionFind::Find(int32_t element) { return smallest_[Root(element)]; }

bool UnionFind::Unite(int32_t a, int32_t b) {
  int32_t ra = Root(a);
  int32_t rb = Root(b);
  if (ra == rb) return false;
  if (size_[ra] < size_[rb]) std::swap(ra, rb);
  parent_[rb] = ra;
  size_[ra] += size_[rb];
  smallest_[ra] = std::min(smallest_[ra], smallest_[rb]);
  --set_count_;
  return true;
}

std::vector<int32_t> UnionFind::SetIds() {
  std::vector<int32_t> id_of_root(parent_.size(), -1);
  std::vector<int32_t> ids(parent_.size());
  int32_t next = 0;
  for (size_t i = 0; i < parent_.size(); ++i) {
    const int32_t root = Root(static_cast<int32_t>(i));
    if (id_of_root[root] < 0) id_of_root[root] = next++;
    ids[i] = id_of_root[root];
  }
  return ids;
}

}  // namespace exomap::core
