#pragma once
// The cell states of an occupancy grid, row-major: a vector of its own (a grid being built
// or edited) or a read-only view into a mapped .pmmap version 3 (docs/pmmap-format.md), so
// that a large site's grid (385 MB for 1 km² at 0.05 m) is not copied out of the file and
// its pages can go back to the page cache once read (docs/performance.md, "Scaling").
// Reading never copies; the first write through a view copies it into a vector of its
// own. It reads and writes as the std::vector it replaces.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "pm/field/cell_buffer.hpp"

namespace pm::field {

class CellStates {
 public:
  using value_type = std::uint8_t;

  CellStates() = default;
  CellStates(std::size_t n, std::uint8_t fill) : owned_(n, fill) {}
  // NOLINTNEXTLINE(google-explicit-constructor): takes a vector where a vector was taken
  CellStates(std::vector<std::uint8_t> cells) : owned_(std::move(cells)) {}
  explicit CellStates(CellBuffer<std::uint8_t> view) : view_(std::move(view)), viewed_(true) {}

  std::size_t size() const { return viewed_ ? view_.size() : owned_.size(); }
  bool empty() const { return size() == 0; }
  const std::uint8_t* data() const { return viewed_ ? view_.data() : owned_.data(); }
  std::uint8_t* data() { return own().data(); }
  std::uint8_t operator[](std::size_t i) const { return data()[i]; }
  std::uint8_t& operator[](std::size_t i) { return own()[i]; }
  const std::uint8_t* begin() const { return data(); }
  const std::uint8_t* end() const { return data() + size(); }
  std::uint8_t* begin() { return data(); }
  std::uint8_t* end() { return data() + size(); }

  template <class It>
  void assign(It first, It last) {
    drop();
    owned_.assign(first, last);
  }
  void assign(std::size_t n, std::uint8_t fill) {
    drop();
    owned_.assign(n, fill);
  }
  void resize(std::size_t n, std::uint8_t fill = 0) { own().resize(n, fill); }

  // True while the states are a mapped file's (nothing copied).
  bool isView() const { return viewed_; }
  // A view's pages leave the resident set (CellBuffer::releaseResident); a hint after a
  // walk over the whole grid. Owned states stay as they are.
  void releaseResident() const { view_.releaseResident(); }

  friend bool operator==(const CellStates& a, const CellStates& b) {
    return a.size() == b.size() && (a.size() == 0 || std::memcmp(a.data(), b.data(), a.size()) == 0);
  }
  friend bool operator!=(const CellStates& a, const CellStates& b) { return !(a == b); }

 private:
  std::vector<std::uint8_t>& own() {
    if (viewed_) {
      owned_.assign(view_.begin(), view_.end());
      view_ = {};
      viewed_ = false;
    }
    return owned_;
  }
  void drop() {
    view_ = {};
    viewed_ = false;
  }

  std::vector<std::uint8_t> owned_;
  CellBuffer<std::uint8_t> view_;
  bool viewed_ = false;
};

}  // namespace pm::field
