#include "cairn/perception/streaming_track_filter.h"

#include <cmath>
#include <vector>

#include "detail/track_chords.h"

namespace cairn::perception {

struct StreamingTrackFilter::Impl {
  KaiserWindow window;
  size_t history, restride_every;
  std::vector<TrackSample> samples;
  detail::ChordSignals chords;
  size_t stride = 1;
  size_t since_restride = 0;

  // The oldest sample leaves: drop the chords that start at it and the bend that uses them.
  void DropOldest() {
    samples.erase(samples.begin());
    auto pop = [](std::vector<double>& v) {
      if (!v.empty()) v.erase(v.begin());
    };
    pop(chords.s), pop(chords.s_sq), pop(chords.dz), pop(chords.heading), pop(chords.phi);
  }
};

StreamingTrackFilter::StreamingTrackFilter(KaiserWindow window, int history, int restride_every)
    : impl_(std::make_unique<Impl>()) {
  impl_->window = std::move(window);
  impl_->history = static_cast<size_t>(std::max(3, history));
  impl_->restride_every = static_cast<size_t>(std::max(1, restride_every));
  impl_->samples.reserve(impl_->history + 1);
}
StreamingTrackFilter::~StreamingTrackFilter() = default;
StreamingTrackFilter::StreamingTrackFilter(StreamingTrackFilter&&) noexcept = default;
StreamingTrackFilter& StreamingTrackFilter::operator=(StreamingTrackFilter&&) noexcept = default;

int StreamingTrackFilter::size() const { return static_cast<int>(impl_->samples.size()); }
int StreamingTrackFilter::stride() const { return static_cast<int>(impl_->stride); }

Result<Prediction> StreamingTrackFilter::Add(const TrackSample& sample, double horizon) {
  Impl& m = *impl_;
  if (!std::isfinite(sample.t) || !sample.p_W.allFinite()) {
    return Error{"sample is not finite"};
  }
  if (!m.samples.empty() && !(sample.t > m.samples.back().t)) {
    return Error{"sample times must increase strictly"};
  }
  if (!std::isfinite(horizon) || horizon < 0) {
    return Error{"horizon must be finite and >= 0"};
  }
  m.samples.push_back(sample);
  if (m.samples.size() > m.history) m.DropOldest();
  const size_t n = m.samples.size();
  if (n < 3) {
    return Error{"need at least 3 samples, got " + std::to_string(n)};
  }
  // Re-choose the stride while the window fills and then every restride_every samples; a new
  // stride rebuilds the chords, otherwise one chord is appended.
  const bool filling = n < m.history;
  if (filling || ++m.since_restride >= m.restride_every || m.chords.s.empty()) {
    m.since_restride = 0;
    const size_t stride = detail::ChooseStride(m.samples.data(), n);
    if (stride != m.stride || m.chords.s.empty()) {
      m.stride = stride;
      detail::BuildChords(m.samples.data(), n, stride, &m.chords);
    }
  }
  // Invariant: one chord per sample after the first `stride` ones.
  if (m.chords.s.size() + m.stride < n) detail::AppendChord(m.samples.data(), n - 1, m.stride, &m.chords);
  return detail::PredictFromChords(m.samples.data(), n, m.stride, m.chords, horizon, m.window);
}

}  // namespace cairn::perception
