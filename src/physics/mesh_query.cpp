#include "physics/mesh_query.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <stdexcept>

namespace binsynth {

struct MeshQuery::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Embree() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

// Ray parity: every hit is recorded and rejected, so traversal goes on to the end of the ray.
struct ParityContext {
  RTCIntersectContext base;
  std::vector<std::pair<unsigned, float>>* hits;  // (triangle, t)
};

void recordAndReject(const RTCFilterFunctionNArguments* args) {
  auto* ctx = reinterpret_cast<const ParityContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i)
    if (args->valid[i] == -1) {
      ctx->hits->emplace_back(RTCHitN_primID(args->hit, args->N, i), RTCRayN_tfar(args->ray, args->N, i));
      args->valid[i] = 0;
    }
}

// All hits along a ray, each triangle once (sorted by triangle).
std::vector<std::pair<unsigned, float>> allHits(RTCScene scene, RTCRay ray) {
  std::vector<std::pair<unsigned, float>> hits;
  ParityContext ctx;
  rtcInitIntersectContext(&ctx.base);
  ctx.base.filter = recordAndReject;
  ctx.hits = &hits;
  RTCRayHit rh{};
  rh.ray = ray;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &ctx.base, &rh);
  std::sort(hits.begin(), hits.end());
  hits.erase(std::unique(hits.begin(), hits.end(), [](const auto& a, const auto& b) { return a.first == b.first; }), hits.end());
  return hits;
}

struct ClosestQuery {
  const TriangleMesh* mesh;
  Vec3d p;
  double best2;
  int prim = -1;
};

bool closestCallback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<ClosestQuery*>(args->userPtr);
  const auto& t = q->mesh->triangles[args->primID];
  const Vec3d c = closestPointOnTriangle(q->p, q->mesh->positions[t[0]].cast<double>(), q->mesh->positions[t[1]].cast<double>(),
                                         q->mesh->positions[t[2]].cast<double>());
  const double d2 = (c - q->p).squaredNorm();
  if (d2 < q->best2) {
    q->best2 = d2;
    q->prim = static_cast<int>(args->primID);
    args->query->radius = static_cast<float>(std::sqrt(d2)) * 1.0001f + 1e-6f;  // float: never below the true distance
    return true;
  }
  return false;
}

RTCRayHit makeRay(const Vec3d& o, const Vec3d& d, double tMin, double tMax) {
  RTCRayHit rh{};
  rh.ray.org_x = float(o.x());
  rh.ray.org_y = float(o.y());
  rh.ray.org_z = float(o.z());
  rh.ray.dir_x = float(d.x());
  rh.ray.dir_y = float(d.y());
  rh.ray.dir_z = float(d.z());
  rh.ray.tnear = float(tMin);
  rh.ray.tfar = float(tMax);
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

}  // namespace

MeshQuery::MeshQuery(const TriangleMesh& mesh) : embree_(std::make_unique<Embree>()) {
  mesh_.positions = mesh.positions;
  mesh_.triangles = mesh.triangles;
  for (const auto& v : mesh_.positions) bounds_.extend(v.cast<double>());
  embree_->device = rtcNewDevice(nullptr);
  if (!embree_->device) throw std::runtime_error("Embree: cannot create a device");
  embree_->scene = rtcNewScene(embree_->device);
  // Watertight (parity stays right at shared edges) and with the context filter that counts hits.
  rtcSetSceneFlags(embree_->scene, RTCSceneFlags(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION));
  rtcSetSceneBuildQuality(embree_->scene, RTC_BUILD_QUALITY_MEDIUM);  // no spatial splits: one filter call per triangle
  RTCGeometry g = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh_.positions.size()));
  for (size_t i = 0; i < mesh_.positions.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh_.positions[i][k];
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh_.triangles.size()));
  for (size_t i = 0; i < mesh_.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = mesh_.triangles[i][k];
  rtcCommitGeometry(g);
  rtcAttachGeometry(embree_->scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(embree_->scene);
}

MeshQuery::~MeshQuery() = default;

int MeshQuery::crossings(const Vec3d& p, const Vec3d& dir) const {
  return static_cast<int>(allHits(embree_->scene, makeRay(p, dir, 0.0, std::numeric_limits<float>::infinity()).ray).size());
}

void MeshQuery::segmentCrossings(const Vec3d& a, const Vec3d& b, std::vector<Vec3d>& out) const {
  const Vec3d d = b - a;
  const double len = d.norm();
  if (!(len > 0)) return;
  for (const auto& [prim, t] : allHits(embree_->scene, makeRay(a, d / len, 0.0, len).ray)) out.push_back(a + d * (double(t) / len));
}

bool MeshQuery::inside(const Vec3d& p) const {
  if ((p.array() < bounds_.lo.array()).any() || (p.array() > bounds_.hi.array()).any()) return false;
  // Three fixed directions away from the axes and from each other (no axis-aligned face or
  // edge of a CAD part lies along them).
  static const Vec3d dirs[3] = {Vec3d(0.5377, 0.7123, 0.4512).normalized(), Vec3d(-0.6912, 0.2231, 0.6873).normalized(),
                                Vec3d(0.1749, -0.8433, -0.5081).normalized()};
  int odd = 0;
  for (int k = 0; k < 3; ++k) {
    odd += crossings(p, dirs[k]) & 1;
    if (odd >= 2) return true;
    if (odd + (2 - k) < 2) return false;
  }
  return odd >= 2;
}

int MeshQuery::closestTriangle(const Vec3d& p, double limit, double& dist) const {
  ClosestQuery q{&mesh_, p, limit * limit};
  RTCPointQuery pq;
  pq.x = float(p.x());
  pq.y = float(p.y());
  pq.z = float(p.z());
  pq.time = 0;
  pq.radius = std::isfinite(limit) ? float(limit) * 1.0001f + 1e-6f : std::numeric_limits<float>::infinity();
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(embree_->scene, &pq, &ctx, closestCallback, &q);
  dist = std::min(limit, std::sqrt(q.best2));
  return q.prim;
}

Vec3d MeshQuery::triangleNormal(int tri) const {
  const auto& t = mesh_.triangles.at(tri);
  const Vec3d a = mesh_.positions[t[0]].cast<double>(), b = mesh_.positions[t[1]].cast<double>(), c = mesh_.positions[t[2]].cast<double>();
  const Vec3d n = (b - a).cross(c - a);
  return n.norm() > 0 ? Vec3d(n.normalized()) : Vec3d::Zero();
}

double MeshQuery::distance(const Vec3d& p, double limit) const {
  double d = limit;
  closestTriangle(p, limit, d);
  return d;
}

double MeshQuery::firstHit(const Vec3d& o, const Vec3d& d, double tMin, double tMax, int* tri) const {
  RTCRayHit rh = makeRay(o, d, tMin, tMax);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(embree_->scene, &ctx, &rh);
  const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  if (tri) *tri = hit ? static_cast<int>(rh.hit.primID) : -1;
  return hit ? double(rh.ray.tfar) : tMax;
}

double MeshQuery::firstHit(const Vec3d& o, const Vec3d& d, double tMin, double tMax) const {
  RTCRayHit rh = makeRay(o, d, tMin, tMax);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(embree_->scene, &ctx, &rh);
  return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? tMax : double(rh.ray.tfar);
}

Vec3d closestPointOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return a;  // degenerate triangle: its edges are covered by the cases above
  const double v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;
}

}  // namespace binsynth
