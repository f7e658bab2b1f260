#pragma once
// Internal stages of PredictTrack, shared by the batch function and the streaming filter.
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/perception/arc_length_filter.h"

namespace cairn::perception::detail {

/// Per-chord signals over `stride` samples; chord j ends at sample j + stride. phi[j] is the
/// bending between chords j and j + stride.
struct ChordSignals {
  std::vector<double> s, s_sq, dz, heading, phi;
};

size_t ChooseStride(const TrackSample* samples, size_t n);
void AppendChord(const TrackSample* samples, size_t k, size_t stride, ChordSignals* chords);
void BuildChords(const TrackSample* samples, size_t n, size_t stride, ChordSignals* chords);
Result<Prediction> PredictFromChords(const TrackSample* samples, size_t n, size_t stride,
                                            const ChordSignals& chords, double horizon,
                                            const KaiserWindow& window);

}  // namespace cairn::perception::detail
