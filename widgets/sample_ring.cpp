#include "widgets/sample_ring.h"

#include <algorithm>
#include <limits>

namespace ebba::widgets {

SampleRing::SampleRing(std::size_t capacity, std::size_t series) {
  reset(capacity, series);
}

void SampleRing::reset(std::size_t capacity, std::size_t series) {
  capacity_ = std::max<std::size_t>(capacity, 1);
  series_ = series;
  times_.assign(capacity_, 0.0);
  values_.assign(capacity_ * series_, 0.0);
  clear();
}

void SampleRing::clear() {
  head_ = 0;
  size_ = 0;
}

void SampleRing::push(double t, const std::vector<double>& values) {
  std::size_t slot;
  if (size_ < capacity_) {
    slot = index(size_);
    ++size_;
  } else {
    slot = head_;
    head_ = (head_ + 1) % capacity_;
  }
  times_[slot] = t;
  double* row = values_.data() + slot * series_;
  const std::size_t n = std::min(values.size(), series_);
  std::copy(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n), row);
  std::fill(row + n, row + series_, std::numeric_limits<double>::quiet_NaN());
}

}  // namespace ebba::widgets
