// The only translation unit that includes Embree.
#include "cairn/services/embree_scene.h"

#include <embree3/rtcore.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>

namespace cairn::services {

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<unsigned> seeds;  // texture seed per geometry id
  bool committed = false;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

EmbreeScene::EmbreeScene() : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("threads=1");
  impl_->scene = rtcNewScene(impl_->device);
}
EmbreeScene::~EmbreeScene() = default;
EmbreeScene::EmbreeScene(EmbreeScene&&) noexcept = default;
EmbreeScene& EmbreeScene::operator=(EmbreeScene&&) noexcept = default;

unsigned EmbreeScene::AddMesh(const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& t,
                              unsigned seed) {
  RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), v.size()));
  for (size_t i = 0; i < v.size(); ++i)
    vb[3 * i] = float(v[i].x()), vb[3 * i + 1] = float(v[i].y()), vb[3 * i + 2] = float(v[i].z());
  auto* ib = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), t.size()));
  for (size_t i = 0; i < t.size(); ++i)
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = static_cast<unsigned>(t[i][k]);
  rtcCommitGeometry(g);
  const unsigned id = rtcAttachGeometry(impl_->scene, g);
  rtcReleaseGeometry(g);
  if (impl_->seeds.size() <= id) impl_->seeds.resize(id + 1);
  impl_->seeds[id] = seed;
  impl_->committed = false;
  return id;
}

unsigned EmbreeScene::AddBox(const Eigen::Vector3d& c, const Eigen::Vector3d& s, unsigned seed) {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i)
    v.push_back(c + 0.5 * Eigen::Vector3d(i & 1 ? s.x() : -s.x(), i & 2 ? s.y() : -s.y(), i & 4 ? s.z() : -s.z()));
  const std::vector<std::array<int, 3>> t = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return AddMesh(v, t, seed);
}

unsigned EmbreeScene::AddRunway(double x0, double y0, double x1, double y1, double cell,
                                const std::vector<geometry::Ring>& craters, double depth, unsigned seed) {
  const int nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell)));
  const int ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell)));
  std::vector<Eigen::Vector3d> v;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = x0 + i * cell, y = y0 + j * cell;
      bool in = false;
      for (const auto& r : craters) in |= geometry::RingContains(r, {x, y});
      v.emplace_back(x, y, in ? -depth : 0.0);
    }
  std::vector<std::array<int, 3>> t;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      t.push_back({a, b, d});
      t.push_back({a, d, c});
    }
  return AddMesh(v, t, seed);
}

void EmbreeScene::Commit() {
  rtcCommitScene(impl_->scene);
  impl_->committed = true;
}

std::optional<RayHit> EmbreeScene::Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& dir, double max_range) const {
  if (!impl_->committed) return std::nullopt;
  const Eigen::Vector3d d = dir.normalized();
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = float(o.x()), rh.ray.org_y = float(o.y()), rh.ray.org_z = float(o.z());
  rh.ray.dir_x = float(d.x()), rh.ray.dir_y = float(d.y()), rh.ray.dir_z = float(d.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = float(max_range);
  rh.ray.mask = 0xffffffffu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  RayHit h;
  h.distance = rh.ray.tfar;
  h.point = o + h.distance * d;
  h.geometry = rh.hit.geomID;
  return h;
}

float EmbreeScene::Texture(const RayHit& h) const {
  // Hash-based value noise on a lattice in world coordinates.
  const unsigned seed = h.geometry < impl_->seeds.size() ? impl_->seeds[h.geometry] : 0;
  auto cell = [&](int x, int y, int z) {
    uint64_t k = (uint64_t(uint32_t(x)) * 73856093u) ^ (uint64_t(uint32_t(y)) * 19349663u) ^
                 (uint64_t(uint32_t(z)) * 83492791u) ^ (uint64_t(seed) * 2654435761u);
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return float(k % 1000) / 1000.0f;
  };
  const double s = 0.2;  // texture lattice [m]: coarse enough for a 160 px camera at a few metres
  const Eigen::Vector3d p = h.point / s;
  const float v = cell(int(std::floor(p.x())), int(std::floor(p.y())), int(std::floor(p.z())));
  return 20.0f + 215.0f * v;
}

std::pair<perception::GrayImage, perception::GrayImage> EmbreeScene::RenderStereo(
    const Eigen::Vector3d& p_W, const Eigen::Matrix3d& R_WC, const perception::StereoCamera& cam, int W, int H) const {
  auto render = [&](const Eigen::Vector3d& centre) {
    perception::GrayImage img{W, H, std::vector<float>(size_t(W) * H, 0.0f)};
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        float acc = 0;
        for (int sy = 0; sy < 2; ++sy)
          for (int sx = 0; sx < 2; ++sx) {
            const double u = x + 0.25 + 0.5 * sx, v = y + 0.25 + 0.5 * sy;
            const Eigen::Vector3d d_C((u - cam.cx) / cam.focal_px, (v - cam.cy) / cam.focal_px, 1.0);
            if (auto h = Cast(centre, R_WC * d_C, 1e4)) acc += Texture(*h);
          }
        img.data[size_t(y) * W + x] = acc / 4;
      }
    return img;
  };
  const Eigen::Vector3d right = p_W + R_WC * Eigen::Vector3d(cam.baseline_m, 0, 0);
  return {render(p_W), render(right)};
}

double EmbreeScene::SonarRange(const Eigen::Vector3d& o, const Eigen::Vector3d& axis, double half, double max_range) const {
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d u = a.unitOrthogonal(), w = a.cross(u);
  double best = max_range;
  // Rays over the cone: the axis and three rings of 12.
  for (int ring = 0; ring <= 3; ++ring) {
    const double th = half * ring / 3.0;
    const int n = ring == 0 ? 1 : 12;
    for (int k = 0; k < n; ++k) {
      const double phi = 2 * M_PI * k / n;
      const Eigen::Vector3d d = std::cos(th) * a + std::sin(th) * (std::cos(phi) * u + std::sin(phi) * w);
      if (auto h = Cast(o, d, max_range)) best = std::min(best, h->distance);
    }
  }
  return best;
}

std::optional<std::vector<perception::SkinReadingSample>> EmbreeScene::ReadSkin(
    const perception::SensorSkin& skin, const geometry::SerialChain& chain, const Eigen::VectorXd& q,
    const Eigen::Isometry3d& X_WB, std::string* error) const {
  auto rays = skin.ElementRays(chain, q, X_WB, error);
  if (!rays) return std::nullopt;
  std::vector<perception::SkinReadingSample> out;
  out.reserve(rays->size());
  for (const auto& r : *rays) {
    const auto hit = Cast(r.p_W, r.n_W, skin.max_range());
    out.push_back({r.address, r.element, hit ? skin.Amplitude(hit->distance) : 0.0});
  }
  return out;
}

}  // namespace cairn::services
