// mesh_bvh.cpp: Embree scene with one triangle geometry; ray and point queries.
#include "hapto/engine/geometry/mesh_bvh.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include <embree3/rtcore.h>
#include <Eigen/Geometry>

namespace hapto::engine {

namespace {

// the memory Embree reports through its monitor callback
bool count_memory(void* user, ssize_t bytes, bool /*post*/) {
  static_cast<std::atomic<long long>*>(user)->fetch_add(static_cast<long long>(bytes));
  return true;
}

// the one Embree device every BVH of the process shares (its threads, its allocator),
// created with the first BVH and released with the last; builds take its lock (queries
// do not), so the memory a build adds is that BVH's
struct SharedDevice {
  RTCDevice device = nullptr;
  std::atomic<long long> bytes{0};
  std::mutex build;
  SharedDevice() {
    device = rtcNewDevice("threads=2");
    if (!device) {
      throw std::runtime_error("Embree: cannot create a device (error " +
                               std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
    }
    rtcSetDeviceMemoryMonitorFunction(device, count_memory, &bytes);
  }
  ~SharedDevice() { rtcReleaseDevice(device); }
  SharedDevice(const SharedDevice&) = delete;
  SharedDevice& operator=(const SharedDevice&) = delete;
};

std::shared_ptr<SharedDevice> shared_device() {
  static std::mutex m;
  static std::weak_ptr<SharedDevice> cached;
  const std::lock_guard<std::mutex> lock(m);
  std::shared_ptr<SharedDevice> d = cached.lock();
  if (!d) {
    d = std::make_shared<SharedDevice>();
    cached = d;
  }
  return d;
}

struct PointQueryData {
  const TriangleMesh* mesh;
  ClosestPoint* best;
  Eigen::Vector3d p;
};

bool closest_callback(RTCPointQueryFunctionArguments* args) {
  auto* d = static_cast<PointQueryData*>(args->userPtr);
  const auto& tri = d->mesh->triangles[args->primID];
  const Eigen::Vector3d q = closest_on_triangle(d->p, d->mesh->vertices[tri[0]].cast<double>(),
                                                d->mesh->vertices[tri[1]].cast<double>(),
                                                d->mesh->vertices[tri[2]].cast<double>());
  const double dist = (q - d->p).norm();
  if (dist < static_cast<double>(args->query->radius)) {
    // shrink the search to the best so far
    args->query->radius = static_cast<float>(dist);
    d->best->found = true;
    d->best->distance = dist;
    d->best->point = q;
    d->best->triangle = args->primID;
    return true;
  }
  return false;
}

}  // namespace

struct MeshBvh::Impl {
  std::shared_ptr<SharedDevice> shared = shared_device();
  RTCScene scene = nullptr;
  RTCGeometry geometry = nullptr;  // the scene's one, kept by the scene
  ~Impl() {
    if (scene) rtcReleaseScene(scene);  // (before the device it was made on)
  }
};

MeshBvh::MeshBvh(const TriangleMesh& mesh, MeshBvhDef def)
    : impl_(std::make_unique<Impl>()), mesh_(mesh), def_(def) {
  if (mesh_.triangles.empty() || mesh_.vertices.empty()) {
    throw std::runtime_error("MeshBvh: the mesh is empty");
  }
  const auto t0 = std::chrono::steady_clock::now();
  // the scene on the shared device: robust traversal (no missed hits on edges), high build
  // quality; one build at a time, so the device's memory growth is this BVH's
  SharedDevice& shared = *impl_->shared;
  const std::lock_guard<std::mutex> building(shared.build);
  const long long bytes_before = shared.bytes.load();
  RTCDevice device = shared.device;
  impl_->scene = rtcNewScene(device);
  rtcSetSceneFlags(impl_->scene, def_.deformable ? RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_DYNAMIC
                                                 : RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (def_.deformable) rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_REFIT);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                        RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                        mesh_.vertices.size()));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             mesh_.triangles.size()));
  if (v == nullptr || idx == nullptr) {
    rtcReleaseGeometry(geom);
    throw std::runtime_error("Embree: cannot allocate the mesh buffers");
  }
  for (std::size_t i = 0; i < mesh_.vertices.size(); ++i) {
    v[3 * i] = mesh_.vertices[i].x();
    v[3 * i + 1] = mesh_.vertices[i].y();
    v[3 * i + 2] = mesh_.vertices[i].z();
  }
  for (std::size_t i = 0; i < mesh_.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      idx[3 * i + static_cast<std::size_t>(k)] = mesh_.triangles[i][static_cast<std::size_t>(k)];
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  impl_->geometry = geom;
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) {
    throw std::runtime_error("Embree: building the BVH failed (error " +
                             std::to_string(static_cast<int>(err)) + ")");
  }
  diagonal_m_ = mesh_.scale();
  build_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  memory_bytes_ =
      static_cast<std::size_t>(std::max<long long>(0, shared.bytes.load() - bytes_before));
}

MeshBvh::~MeshBvh() = default;

bool MeshBvh::refit(const std::vector<Eigen::Vector3d>& vertices) {
  if (!def_.deformable || vertices.size() != mesh_.vertices.size()) return false;
  for (const Eigen::Vector3d& p : vertices)
    if (!p.allFinite()) return false;
  auto* v =
      static_cast<float*>(rtcGetGeometryBufferData(impl_->geometry, RTC_BUFFER_TYPE_VERTEX, 0));
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    mesh_.vertices[i] = vertices[i].cast<float>();
    v[3 * i] = mesh_.vertices[i].x();
    v[3 * i + 1] = mesh_.vertices[i].y();
    v[3 * i + 2] = mesh_.vertices[i].z();
  }
  if (!mesh_.vertex_normals.empty()) compute_vertex_normals(mesh_);
  diagonal_m_ = mesh_.scale();
  rtcUpdateGeometryBuffer(impl_->geometry, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(impl_->geometry);
  rtcCommitScene(impl_->scene);
  return rtcGetDeviceError(impl_->shared->device) == RTC_ERROR_NONE;
}

const void* MeshBvh::device() const noexcept { return impl_->shared->device; }

RayHit MeshBvh::cast(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const noexcept {
  RayHit out;
  const Eigen::Vector3d d = b - a;
  if (!(d.squaredNorm() > 0.0)) return out;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(a.x());
  rh.ray.org_y = static_cast<float>(a.y());
  rh.ray.org_z = static_cast<float>(a.z());
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = 1.0f;  // the direction is the whole segment
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.t = static_cast<double>(rh.ray.tfar);
  out.triangle = rh.hit.primID;
  out.normal = mesh_.face_normal(rh.hit.primID);
  out.u = static_cast<double>(rh.hit.u);
  out.v = static_cast<double>(rh.hit.v);
  return out;
}

ClosestPoint MeshBvh::closest(const Eigen::Vector3d& p, double max_distance) const noexcept {
  ClosestPoint best;
  RTCPointQuery q{};
  q.x = static_cast<float>(p.x());
  q.y = static_cast<float>(p.y());
  q.z = static_cast<float>(p.z());
  q.time = 0.0f;
  q.radius = static_cast<float>(max_distance);
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  PointQueryData data{&mesh_, &best, p};
  rtcPointQuery(impl_->scene, &q, &ctx, closest_callback, &data);
  return best;
}

Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) noexcept {
  // the Voronoi regions of the vertices, edges and face in turn
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

bool closest_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         Eigen::Vector3d& w) noexcept {
  const Eigen::Vector3d q = closest_on_triangle(p, a, b, c);
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double area = n.squaredNorm();
  if (!(area > 0.0)) return false;
  const double wb = (q - a).cross(c - a).dot(n) / area;
  const double wc = (b - a).cross(q - a).dot(n) / area;
  w = Eigen::Vector3d(1.0 - wb - wc, wb, wc);
  return true;
}

}  // namespace hapto::engine
