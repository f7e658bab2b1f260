#pragma once
// Client side of the query topics, used by `cairn query --server`, tests and benchmarks.
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cairn/perception/walsh_stereo.h"
#include "cairn/services/dds_config.h"
#include "cairn/services/query_registry.h"
#include "cairn/services/sensor_samples.h"
#include "cairn/services/status.h"
#include "cairn/services/tracker.h"

namespace cairn::services {

class DdsClient {
 public:
  static Result<std::unique_ptr<DdsClient>> Create(const DdsConfig& config);
  ~DdsClient();

  /// Waits until a server's request reader and reply writer have matched ours (the path
  /// query's). A query's endpoints are created on its first call or wait, and a call waits for
  /// their match itself, so this is only needed to know that cairnd is there. The error says
  /// which happened: the endpoints could not be made (access control names the topic), or no
  /// cairnd matched them in time ("... timed out").
  Status WaitForServer(std::chrono::milliseconds timeout);
  /// The same for query Q's endpoints (creating them): a client that never asks for paths
  /// need not receive cairnd's path replies.
  template <typename Q>
  Status WaitForQuery(std::chrono::milliseconds timeout);

  /// Sends query Q's request (one of CAIRN_QUERIES, cairn/services/query_registry.h) and waits
  /// for its reply: `client.Call<PathQuery>(request, 5s)`. An empty id gets a fresh unique one.
  /// Resends with the same id if discovery was still settling. The reply is matched to this
  /// client's request (sample identity), never to another client's request with the same id.
  /// An Error when no reply came in time.
  template <typename Q>
  Result<typename Q::Reply> Call(typename Q::Request request, std::chrono::milliseconds timeout);
  /// Replies this client received that no call was waiting for: a second reply to one request,
  /// or a reply that came after its call had given up (load tests count them as duplicates).
  uint64_t UnexpectedReplies();

  // ---- World map (docs/world_model.md)
  /// Publishes a sensor sample on cairn/sensors/{pointcloud,ultrasonic,skin}; `sample_id` comes
  /// back in its acknowledgement.
  Status PublishCloud(const std::string& sample_id, double stamp, const CloudSample& cloud);
  Status PublishSonar(const std::string& sample_id, double stamp, const SonarSample& sonar);
  Status PublishSkin(const std::string& sample_id, double stamp, const SkinRaySample& skin);
  /// Subscribes to cairn/sensors/{pointcloud,ultrasonic,skin,stereo} and cairn/world/craters and
  /// appends every valid sample and crater set to a Cairn sensor log at `path` (numbered in
  /// arrival order; stereo pairs matched and logged as their clouds) for `duration` or until
  /// `max_samples` sensor samples (then also until a crater set is logged, at most 5 s more: the
  /// served set arrives after the match, sometimes after the last sample). Its readers keep every sample
  /// (reliable, keep-all) and the log is synced once at the end, so a fast player is not outrun;
  /// whatever DDS still could not deliver is counted, never dropped silently.
  struct RecordStats {
    int written = 0;   // samples appended to the log
    int invalid = 0;   // received but refused by ValidateSample (or a stereo pair that would not match)
    int lost = 0;      // DDS SampleLostStatus: samples a writer sent that never reached us
    int rejected = 0;  // DDS SampleRejectedStatus: refused by our readers' resource limits
    int crater_sets = 0;  // cairn/world/craters sets logged as crater records (with their versions)
  };
  Result<RecordStats> Record(const std::string& path, std::chrono::milliseconds duration, int max_samples);
  struct StereoPairMsg {
    perception::GrayImage left, right;  // gray levels 0..255 (sent as mono8)
    perception::StereoCamera camera;
    Eigen::Vector3d position = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();  // world <- camera
    int max_disparity = 64, window = 8;
    double sigma = 1.0, max_range = -1;
  };
  Status PublishStereo(const std::string& sample_id, double stamp, const StereoPairMsg& pair);
  /// Creates the writer of cairn/sensors/<kind> ("pointcloud", "ultrasonic", "skin", "stereo") and
  /// waits until `readers` subscribers (cairnd, recorders) are matched. The error says which
  /// happened: an unknown kind, a writer DDS would not make, or too few readers in time.
  Status WaitForSensorReaders(const std::string& kind, int readers, std::chrono::milliseconds timeout);
  struct Ack {
    bool accepted = false;
    uint64_t seq = 0;
    std::string message;
  };
  /// Waits for cairnd's acknowledgement of `sample_id` (accepted = in the log and applied).
  std::optional<Ack> WaitAck(const std::string& sample_id, std::chrono::milliseconds timeout);
  struct MapSnapshotMsg {
    std::string bytes;  // binary OctoMap stream (.bt)
    double resolution = 0;
    uint64_t seq = 0;
  };
  Result<MapSnapshotMsg> Map(std::chrono::milliseconds timeout);

  /// Publishes one triangulated point of a moving object on cairn/sensors/track_points.
  Status PublishTrackPoint(const std::string& object_id, double t, const Eigen::Vector3d& p);
  /// Waits for a track of `object_id` on cairn/tracks built from at least `min_samples` points.
  std::optional<TrackMsg> WaitTrack(const std::string& object_id, int min_samples,
                                    std::chrono::milliseconds timeout);

  /// Publishes a crater set on cairn/world/craters. The acknowledgement reader is created (and
  /// matched, if a cairnd answers within `match_wait`) before the set goes out, so WaitCraterAck
  /// cannot miss cairnd's answer.
  Status PublishCraters(const std::string& world_id, uint64_t version,
                      const std::vector<geometry::Ring>& craters,
                      std::chrono::milliseconds match_wait = std::chrono::seconds(2));
  /// cairnd's answer to a crater set (cairn/world/craters_ack): installed, or refused and why.
  struct CraterAck {
    bool accepted = false;
    std::string message;
  };
  std::optional<CraterAck> WaitCraterAck(const std::string& world_id, uint64_t version,
                                         std::chrono::milliseconds timeout);
  /// True once a cairnd's crater acknowledgement writer is matched (someone will answer).
  bool CraterServerPresent();

  /// Waits for a crater set with version >= min_version on cairn/world/craters (late joiners
  /// receive the last one thanks to transient-local durability).
  std::optional<std::vector<geometry::Ring>> WaitCraters(uint64_t min_version,
                                                         std::chrono::milliseconds timeout);
  /// The version of the crater set cairnd serves on cairn/world/craters (the next set must be
  /// newer, by at most kMaxCraterVersionStep); nullopt when none arrives within `timeout`.
  std::optional<uint64_t> ServedCraterVersion(std::chrono::milliseconds timeout);

 private:
  struct Impl;
  explicit DdsClient(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::services
