#pragma once
// The filter chain of PredictTrack run incrementally, one sample at a time (Allen et al. 1991
// section 4): the window of recent samples and the chord signals (arc length, its square, dz,
// heading, bending) are kept and updated with one new chord per sample instead of being rebuilt;
// the chord stride is re-chosen every `restride_every` samples. With restride_every = 1 the
// predictions equal PredictTrack's on the same window exactly.
#include <memory>
#include <optional>
#include <string>

#include "cairn/common/result.h"
#include "cairn/perception/arc_length_filter.h"

namespace cairn::perception {

class StreamingTrackFilter {
 public:
  /// `history`: samples in the window (PredictTrack's input length); >= 3.
  StreamingTrackFilter(KaiserWindow window, int history = 90, int restride_every = 30);
  ~StreamingTrackFilter();
  StreamingTrackFilter(StreamingTrackFilter&&) noexcept;
  StreamingTrackFilter& operator=(StreamingTrackFilter&&) noexcept;

  /// Adds a sample; a non-finite sample or one not later than the previous is rejected (error
  /// set, state unchanged). Returns the prediction `horizon` s after it once 3 samples are in.
  Result<Prediction> Add(const TrackSample& sample, double horizon);

  int size() const;
  int stride() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::perception
