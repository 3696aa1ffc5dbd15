#pragma once
// Disjoint sets over dense indices 0..Size()-1 (union by size, path halving). Each set is
// named by its smallest element, so the names never depend on the order of the unions.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace exomap::core {

class UnionFind {
 public:
  // `count` singleton sets {0}, {1}, ..., {count-1}.
  explicit UnionFind(size_t count = 0);

  // How many elements there are (not how many sets).
  size_t Size() const { return parent_.size(); }

  // Adds the singleton {Size()} and returns that new element.
  int32_t Add();

  // The smallest element of the set holding `element` (0 <= element < Size()).
  int32_t Find(int32_t element);

  // Joins the sets of a and b. Returns true when they were two sets, false when one already.
  bool Unite(int32_t a, int32_t b);

  // Whether a and b are in the same set.
  bool Connected(int32_t a, int32_t b) { return Root(a) == Root(b); }

  // Per element, its set's number: dense 0..SetCount()-1, numbered in the order of the
  // sets' smallest elements (so set 0 holds element 0).
  std::vector<int32_t> SetIds();

  // How many sets there are.
  int32_t SetCount() const { return set_count_; }

 private:
  int32_t Root(int32_t element);

  std::vector<int32_t> parent_;
  std::vector<int32_t> size_;      // per root: elements in its set
  std::vector<int32_t> smallest_;  // per root: smallest element in its set
  int32_t set_count_ = 0;
};

}  // namespace exomap::core
