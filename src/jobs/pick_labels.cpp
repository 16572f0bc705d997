#include "jobs/pick_labels.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/graph_layers.h"
#include "dataset/camera_json.h"
#include "physics/bin_boxes.h"

namespace binsynth {
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;
const Vec3d kUp(0, 0, 1);

// A part's contact probes: every mesh vertex and up to 600 of its surface samples (a fixed stride).
std::vector<Vec3d> probesOf(const PartSurface& s) {
  std::vector<Vec3d> p = s.vertices;
  const size_t stride = std::max<size_t>(1, s.samples.size() / 600);
  for (size_t i = 0; i < s.samples.size(); i += stride) p.push_back(s.samples[i]);
  return p;
}

Aabb3d worldBox(const Aabb3d& local, const Rigid3d& worldFromModel, double grow) {
  Aabb3d b;
  for (int k = 0; k < 8; ++k) {
    const Vec3d corner((k & 1) ? local.hi.x() : local.lo.x(), (k & 2) ? local.hi.y() : local.lo.y(), (k & 4) ? local.hi.z() : local.lo.z());
    b.extend(worldFromModel * corner);
  }
  b.lo.array() -= grow;
  b.hi.array() += grow;
  return b;
}

bool boxesOverlap(const Aabb3d& a, const Aabb3d& b) { return (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all(); }

// Distance from p to a turned box and the box's outward normal at the nearest point (world).
double boxDistance(const BoxPiece& b, const Vec3d& p, Vec3d& normal) {
  const Vec3d local = b.rotation.transpose() * (p - b.center);
  const Vec3d clamped = local.cwiseMax(-b.halfExtents).cwiseMin(b.halfExtents);
  const Vec3d out = local - clamped;
  if (out.norm() > 0) {
    normal = b.rotation * out.normalized();
    return out.norm();
  }
  int axis = 0;
  const Vec3d gap = b.halfExtents - local.cwiseAbs();
  gap.minCoeff(&axis);
  Vec3d n = Vec3d::Zero();
  n[axis] = local[axis] >= 0 ? 1 : -1;
  normal = b.rotation * n;
  return 0;
}

// Occlusion of a segment against the whole scene.
bool blocked(const EmbreeScene& es, const Vec3d& o, const Vec3d& d, double len) {
  if (!(len > 0)) return false;
  RTCRay r;
  r.org_x = float(o.x()), r.org_y = float(o.y()), r.org_z = float(o.z());
  r.dir_x = float(d.x()), r.dir_y = float(d.y()), r.dir_z = float(d.z());
  r.tnear = 0, r.tfar = float(len), r.time = 0, r.mask = 0xFFFFFFFFu, r.id = 0, r.flags = 0;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded1(es.top(), &ctx, &r);
  return r.tfar < 0;
}

// The first surface along a ray: its distance and scene instance (-1: none within tMax).
int firstInstance(const EmbreeScene& es, const Vec3d& o, const Vec3d& d, double tMax, double& t) {
  RTCRayHit rh;
  const float org[3] = {float(o.x()), float(o.y()), float(o.z())}, dir[3] = {float(d.x()), float(d.y()), float(d.z())};
  initRayHit(rh, org, dir, 0.0f, float(tMax));
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(es.top(), &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return -1;
  t = rh.ray.tfar;
  return static_cast<int>(rh.hit.instID[0]);
}

// A box (centre, world axes as columns, half extents) overlaps a surface of the scene: rays along
// its 12 edges and a 3 x 3 grid through it along each axis.
bool boxHitsScene(const EmbreeScene& es, const Vec3d& c, const Mat3d& axes, const Vec3d& h) {
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    const Vec3d dir = axes.col(a);
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j) {
        const Vec3d o = c - h[a] * dir + i * h[u] * axes.col(u) + j * h[v] * axes.col(v);
        if (blocked(es, o, dir, 2 * h[a])) return true;
      }
  }
  return false;
}

// About `count` contact candidates spread evenly by area: each triangle cut into k x k
// sub-triangles (k from its share of the area), their centres with the triangle they lie in.
// Centres stay off the edges, where the normal is ambiguous.
std::vector<std::pair<Vec3d, int>> graspCandidates(const TriangleMesh& mesh, int count) {
  auto corner = [&](size_t t, int k) { return mesh.positions[mesh.triangles[t][k]].cast<double>(); };
  double total = 0;
  std::vector<double> area(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) total += area[t] = 0.5 * (corner(t, 1) - corner(t, 0)).cross(corner(t, 2) - corner(t, 0)).norm();
  std::vector<std::pair<Vec3d, int>> out;
  if (!(total > 0)) return out;
  double carry = 0;  // the fractional share carried over to the next triangle
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    carry += count * area[t] / total;
    const int k = static_cast<int>(std::floor(std::sqrt(std::max(0.0, carry))));
    if (k < 1) continue;
    carry -= double(k) * k;
    const Vec3d a = corner(t, 0), ab = corner(t, 1) - a, ac = corner(t, 2) - a;
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        out.push_back({a + ((i + 1.0 / 3) * ab + (j + 1.0 / 3) * ac) / k, static_cast<int>(t)});  // an upright sub-triangle's centre
        if (i + j + 1 < k) out.push_back({a + ((i + 2.0 / 3) * ab + (j + 2.0 / 3) * ac) / k, static_cast<int>(t)});  // an inverted one's
      }
  }
  return out;
}

std::vector<Grasp> graspsOf(const PickScene& s, int inst, const PickConfig& c) {
  const PartSurface& surf = *s.surfaces[inst];
  const Rigid3d& worldFromModel = s.scene->instances[inst].worldFromModel;
  const ParallelGripper& g = c.gripper;
  const double cosFriction = std::cos(std::atan(c.friction)), cone = g.approachConeDeg * kPi / 180;
  const std::vector<std::pair<Vec3d, int>> contacts = graspCandidates(surf.query.mesh(), 256);
  std::vector<Grasp> all;
  for (const auto& [p, tri] : contacts) {
    const Vec3d n = surf.query.triangleNormal(tri);
    if (n.norm() == 0) continue;
    int other = -1;
    const double eps = 1e-3;
    const double d = surf.query.firstHit(p - eps * n, -n, 1e-4, g.maxWidthMm + 1, &other);
    if (other < 0) continue;
    const double width = d + eps;
    if (width < g.minWidthMm || width > g.maxWidthMm) continue;
    // The far contact's outward normal must lie within the friction cone of the closing axis.
    const double cosFar = surf.query.triangleNormal(other).dot(-n);
    if (cosFar < cosFriction) continue;
    const Vec3d x = worldFromModel.linear() * (-n), centre = worldFromModel * (p - n * (0.5 * width));
    Vec3d z = -kUp - (-kUp).dot(x) * x;  // straight down, made perpendicular to the closing axis
    if (z.norm() < 1e-6) continue;
    z.normalize();
    const double approach = std::acos(std::clamp(z.dot(-kUp), -1.0, 1.0));
    if (approach > cone + 1e-12) continue;
    Mat3d R;
    R.col(0) = x, R.col(2) = z, R.col(1) = z.cross(x);
    // Fingers beside the contacts (tips half a finger width past the centre), the palm above them.
    const Vec3d f = g.fingerMm;
    const double off = 0.5 * width + g.clearanceMm + 0.5 * f.x();
    const Vec3d fingerHalf(0.5 * f.x(), 0.5 * f.y(), 0.5 * f.z());
    const Vec3d fingerMid = centre + (0.5 * f.y() - 0.5 * f.z()) * z;
    const double palmX = g.palmMm.x() > 0 ? g.palmMm.x() : g.maxWidthMm + 2 * (g.clearanceMm + f.x());
    const Vec3d palmHalf(0.5 * palmX, 0.5 * g.palmMm.y(), 0.5 * g.palmMm.z());
    const Vec3d palmMid = centre + (0.5 * f.y() - f.z() - 0.5 * g.palmMm.z()) * z;
    if (boxHitsScene(*s.bvh, fingerMid + off * x, R, fingerHalf) || boxHitsScene(*s.bvh, fingerMid - off * x, R, fingerHalf) ||
        boxHitsScene(*s.bvh, palmMid, R, palmHalf))
      continue;
    const double farMargin = 1 - std::acos(std::clamp(cosFar, -1.0, 1.0)) / std::atan(c.friction);
    const double approachMargin = cone > 0 ? 1 - approach / cone : 1;
    all.push_back({centre, R, width, std::max(1e-6, farMargin * (0.5 + 0.5 * approachMargin))});
  }
  std::stable_sort(all.begin(), all.end(), [](const Grasp& a, const Grasp& b) { return a.score > b.score; });
  // The best of each cluster: a grasp within 3 mm of a better one, closing along the same axis, adds nothing.
  std::vector<Grasp> out;
  for (const Grasp& a : all) {
    if (static_cast<int>(out.size()) >= g.topK) break;
    bool near = false;
    for (const Grasp& b : out) near = near || ((a.center - b.center).norm() < 3 && std::abs(a.R.col(0).dot(b.R.col(0))) > 0.95);
    if (!near) out.push_back(a);
  }
  return out;
}

bool isBin(const Instance& i) { return i.name == "bin"; }
bool isFloor(const Instance& i) { return i.name == "floor"; }

}  // namespace

std::vector<PartPick> pickScene(const PickScene& s, const PickConfig& c) {
  const Scene& scene = *s.scene;
  const size_t n = scene.instances.size();
  std::vector<PartPick> out(n);
  const double cosSupport = std::cos(std::atan(c.friction));
  const std::vector<BoxPiece> boxes = s.bin.mesh ? std::vector<BoxPiece>{} : binBoxes(s.bin);
  std::vector<int> bodies, binSurface;
  for (size_t i = 0; i < n; ++i) {
    if (!s.surfaces[i]) continue;
    if (isBin(scene.instances[i])) binSurface.push_back(static_cast<int>(i));
    else if (!isFloor(scene.instances[i])) bodies.push_back(static_cast<int>(i));
  }
  std::vector<Aabb3d> box(n);
  for (const int i : bodies) box[i] = worldBox(s.surfaces[i]->query.bounds(), scene.instances[i].worldFromModel, c.contactMm);
  // Contacts of each body with the bodies, the bin and the floor below it.
  tbb::parallel_for(size_t(0), bodies.size(), [&](size_t bi) {
    const int a = bodies[bi];
    const Rigid3d& wa = scene.instances[a].worldFromModel;
    std::vector<Vec3d> probes = probesOf(*s.surfaces[a]);
    for (Vec3d& p : probes) p = wa * p;
    PartPick& pa = out[a];
    for (const int b : bodies) {
      if (b == a || !boxesOverlap(box[a], box[b])) continue;
      const Rigid3d bFromWorld = scene.instances[b].worldFromModel.inverse(Eigen::Isometry);
      const Mat3d& rb = scene.instances[b].worldFromModel.linear();
      for (const Vec3d& p : probes) {
        double d = 0;
        const int tri = s.surfaces[b]->query.closestTriangle(bFromWorld * p, c.contactMm, d);
        if (tri >= 0 && d <= c.contactMm && (rb * s.surfaces[b]->query.triangleNormal(tri)).dot(kUp) >= cosSupport) {
          pa.restsOn.push_back(b);
          break;
        }
      }
    }
    for (const Vec3d& p : probes) {
      if (!pa.onFloor && p.z() <= -s.bin.wall + c.contactMm) pa.onFloor = true;
      for (const BoxPiece& bp : boxes) {
        Vec3d nrm;
        if (!pa.onBin && boxDistance(bp, p, nrm) <= c.contactMm && nrm.dot(kUp) >= cosSupport) pa.onBin = true;
      }
      for (const int bs : binSurface) {
        double d = 0;
        const Rigid3d binFromWorld = scene.instances[bs].worldFromModel.inverse(Eigen::Isometry);
        const int tri = s.surfaces[bs]->query.closestTriangle(binFromWorld * p, c.contactMm, d);
        if (!pa.onBin && tri >= 0 && (scene.instances[bs].worldFromModel.linear() * s.surfaces[bs]->query.triangleNormal(tri)).dot(kUp) >= cosSupport)
          pa.onBin = true;
      }
    }
  });
  // free: nothing rests on it; layer: core/graph_layers.h (interlocked parts share one).
  std::vector<std::vector<int>> above(n);
  for (const int a : bodies)
    for (const int b : out[a].restsOn) above[b].push_back(a);
  const std::vector<int> layer = pileLayers(above);
  for (const int i : bodies) out[i].free = above[i].empty(), out[i].layer = layer[i];
  // Grasps of the annotated parts.
  std::vector<int> parts;
  for (const int i : bodies)
    if (scene.instances[i].annotated) parts.push_back(i);
  tbb::parallel_for(size_t(0), parts.size(), [&](size_t k) { out[parts[k]].grasps = graspsOf(s, parts[k], c); });
  return out;
}

double suctionSeal(const PickScene& s, int inst, const Vec3d& pw, const Vec3d& nw, const PickConfig& c) {
  const double r = 0.5 * c.suction.diameterMm, lift = std::max(2.0, r);
  // The rim: 16 points on the cup's circle in the tangent plane, each dropped onto the surface along -n.
  const Vec3d u = (std::abs(nw.z()) < 0.9 ? nw.cross(kUp) : nw.cross(Vec3d(1, 0, 0))).normalized(), v = nw.cross(u);
  double worst = 0;
  for (int k = 0; k < 16; ++k) {
    const double phi = 2 * kPi * k / 16;
    const Vec3d rim = pw + r * (std::cos(phi) * u + std::sin(phi) * v);
    double t = 0;
    if (firstInstance(*s.bvh, rim + lift * nw, -nw, 2 * lift + c.suction.maxDeviationMm, t) != inst) return 0;  // off the part: an edge, or another part
    worst = std::max(worst, std::abs(t - lift));
    if (blocked(*s.bvh, rim + (lift - t + 1e-2) * nw, nw, c.suction.approachMm)) return 0;  // the cup's way in, from the rim up
  }
  if (blocked(*s.bvh, pw + 1e-2 * nw, nw, c.suction.approachMm)) return 0;
  return std::max(0.0, 1 - worst / c.suction.maxDeviationMm);
}

std::vector<std::vector<SuctionPoint>> pickSuction(const PickScene& s, const PinholeCamera& camera, const GroundTruth& gt, const ViewLabels& labels,
                                                   const PickConfig& c) {
  const auto& ann = labels.annotated;
  std::vector<std::vector<SuctionPoint>> out(ann.size());
  const Rigid3d& worldFromCam = camera.worldFromCam;
  // Each instance's first-hit pixels: how many, and their rows and columns (one pass over the image).
  const size_t n = s.scene->instances.size();
  std::vector<int64_t> count(n, 0);
  std::vector<int> x0(n, gt.width), x1(n, -1), y0(n, gt.height), y1(n, -1);
  for (int y = 0; y < gt.height; ++y)
    for (int x = 0; x < gt.width; ++x) {
      const int i = gt.instance[gt.index(x, y)];
      if (i < 0) continue;
      ++count[i];
      x0[i] = std::min(x0[i], x), x1[i] = std::max(x1[i], x), y0[i] = std::min(y0[i], y), y1[i] = std::max(y1[i], y);
    }
  tbb::parallel_for(size_t(0), ann.size(), [&](size_t g) {
    const int inst = ann[g].instance;
    if (count[inst] == 0) return;
    // A grid of about 48 candidates over the image, visited inside the part's pixel box.
    const int step = std::max(1, static_cast<int>(std::lround(std::sqrt(double(count[inst]) / 48.0))));
    auto first = [&](int lo) { return step / 2 + std::max(0, (lo - step / 2 + step - 1) / step) * step; };
    std::vector<SuctionPoint> cands;
    for (int y = first(y0[inst]); y <= y1[inst]; y += step)
      for (int x = first(x0[inst]); x <= x1[inst]; x += step) {
        const size_t p = gt.index(x, y);
        if (gt.instance[p] != inst || !(gt.depth[p] > 0)) continue;
        const Vec3d pc = camera.intrinsics.camRayThrough(x, y) * double(gt.depth[p]);
        Vec3d nc = gt.normal[p].cast<double>();
        if (!(nc.norm() > 0.5)) continue;
        nc.normalize();
        const Vec3d pw = worldFromCam * pc, nw = worldFromCam.linear() * nc;
        const double seal = suctionSeal(s, inst, pw, nw, c);
        if (seal > 0) cands.push_back({pc, nc, seal});
      }
    std::stable_sort(cands.begin(), cands.end(), [](const SuctionPoint& a, const SuctionPoint& b) { return a.seal > b.seal; });
    if (static_cast<int>(cands.size()) > c.suction.topK) cands.resize(c.suction.topK);
    out[g] = std::move(cands);
  });
  return out;
}

json pickImageJson(const std::vector<PartPick>& parts, const std::vector<std::vector<SuctionPoint>>& suction, const ViewLabels& labels,
                   const Scene& scene, const PinholeCamera& camera) {
  std::vector<int> gtOf(scene.instances.size(), -1);
  for (size_t g = 0; g < labels.annotated.size(); ++g) gtOf[labels.annotated[g].instance] = static_cast<int>(g);
  const Rigid3d camFromWorld = camera.camFromWorld();
  json list = json::array();
  for (size_t g = 0; g < labels.annotated.size(); ++g) {
    const int inst = labels.annotated[g].instance;
    const PartPick& p = parts[inst];
    json rests = json::array();
    for (const int b : p.restsOn) {
      if (gtOf[b] >= 0) rests.push_back(gtOf[b]);
      else rests.push_back("distractor");
    }
    if (p.onBin) rests.push_back("bin");
    if (p.onFloor) rests.push_back("floor");
    json suc = json::array();
    if (g < suction.size())
      for (const SuctionPoint& s : suction[g]) suc.push_back({{"point", vec3Json(s.point)}, {"normal", vec3Json(s.normal)}, {"seal", s.seal}});
    json grasps = json::array();
    for (const Grasp& gr : p.grasps)
      grasps.push_back({{"center", vec3Json(camFromWorld * gr.center)}, {"R", rowMajorJson(camFromWorld.linear() * gr.R)}, {"width", gr.width},
                        {"score", gr.score}});
    list.push_back({{"rests_on", rests}, {"free", p.free}, {"layer", p.layer}, {"suction", suc}, {"grasps", grasps}});
  }
  return list;
}

}  // namespace binsynth
