#pragma once
// A read-only array of field cells that either owns a vector (a field just built) or
// points into a buffer someone else owns (a .pmmap read in one go straight into memory,
// so the cells are never copied a second time).

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

namespace pm::field {

// Hands `bytes` bytes from `first` back to the page cache (a mapped file's pages read
// once: docs/performance.md, "Scaling"); the map loader makes one, CellBuffer calls it.
using ReleasePages = std::function<void(const void* first, std::size_t bytes)>;

template <class T>
class CellBuffer {
 public:
  CellBuffer() = default;
  explicit CellBuffer(std::vector<T> cells) {
    auto owned = std::make_shared<const std::vector<T>>(std::move(cells));
    data_ = owned->data();
    size_ = owned->size();
    owner_ = std::move(owned);
  }
  // `data` must stay valid as long as `owner` lives.
  CellBuffer(std::shared_ptr<const void> owner, const T* data, std::size_t size)
      : owner_(std::move(owner)), data_(data), size_(size) {}
  // Cells in a mapped file, whose pages `release` hands back.
  CellBuffer(std::shared_ptr<const void> owner, const T* data, std::size_t size,
             ReleasePages release)
      : owner_(std::move(owner)), data_(data), size_(size), release_(std::move(release)) {}

  // After a walk that read the whole buffer once (the global grid's clearance lookups on a
  // 1 km² site touch every stored block), its pages leave this process's resident set; a
  // later lookup maps a page back (a minor fault). Owned cells stay as they are.
  void releaseResident() const {
    if (release_ && size_ > 0) release_(data_, size_ * sizeof(T));
  }

  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

 private:
  std::shared_ptr<const void> owner_;
  const T* data_ = nullptr;
  std::size_t size_ = 0;
  ReleasePages release_;
};

}  // namespace pm::field
