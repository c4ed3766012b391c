// SampleRing: a fixed-capacity ring buffer of time-stamped samples of several series (the
// telemetry plots' history); pushing is O(number of series) and never allocates.
#pragma once

#include <cstddef>
#include <vector>

namespace ebba::widgets {

class SampleRing {
 public:
  explicit SampleRing(std::size_t capacity = 6000, std::size_t series = 0);

  // Drops all samples and sets the shape.
  void reset(std::size_t capacity, std::size_t series);
  // Appends a sample; missing values are NaN, extra values are ignored. When full, the oldest
  // sample is overwritten.
  void push(double t, const std::vector<double>& values);
  void clear();

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t seriesCount() const { return series_; }
  // i = 0 is the oldest sample still held.
  double time(std::size_t i) const { return times_[index(i)]; }
  double value(std::size_t i, std::size_t series) const {
    return values_[index(i) * series_ + series];
  }

 private:
  std::size_t index(std::size_t i) const { return (head_ + i) % capacity_; }

  std::size_t capacity_ = 0, series_ = 0;
  std::size_t head_ = 0, size_ = 0;  // head_: the oldest sample
  std::vector<double> times_, values_;
};

}  // namespace ebba::widgets
