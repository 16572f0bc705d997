#include "codebook/crop_render.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/light_set.h"
#include "render/screen_bounds.h"
#include "render/texture.h"

namespace binsynth {

PixelBox referenceBox(const PixelHits& hb, const PinholeIntrinsics& k, int object) {
  int xmin = std::numeric_limits<int>::max(), ymin = xmin, xmax = -1, ymax = -1;
  for (int ly = 0; ly < hb.h; ++ly)
    for (int lx = 0; lx < hb.w; ++lx) {
      const size_t i = static_cast<size_t>(ly) * hb.w + lx;
      if (hb.t[i] > 0 && (object < 0 || hb.object[i] == object)) {
        xmin = std::min(xmin, hb.x0 + lx), xmax = std::max(xmax, hb.x0 + lx);
        ymin = std::min(ymin, hb.y0 + ly), ymax = std::max(ymax, hb.y0 + ly);
      }
    }
  PixelBox b;
  if (xmax < 0) return b;
  b.empty = false;
  b.x = std::max(xmin - 1, 0), b.y = std::max(ymin - 1, 0);
  b.w = std::min(xmax + 1, k.width - 1) - b.x;
  b.h = std::min(ymax + 1, k.height - 1) - b.y;
  return b;
}

CropWindow cropWindow(const PixelBox& box, double padFactor, const PinholeIntrinsics& k, CropBorder border, double dx, double dy) {
  // numpy's astype(np.int32) truncates toward zero, as static_cast does; Python's int() too.
  const int x = static_cast<int>(box.x + dx), y = static_cast<int>(box.y + dy);
  const int side = static_cast<int>(std::max(box.w, box.h) * padFactor);
  const double cx = x + box.w / 2.0, cy = y + box.h / 2.0;
  CropWindow w;
  if (border == CropBorder::Clip) {
    w.left = static_cast<int>(std::max(cx - side / 2.0, 0.0));
    w.right = static_cast<int>(std::min(cx + side / 2.0, double(k.width)));
    w.top = static_cast<int>(std::max(cy - side / 2.0, 0.0));
    w.bottom = static_cast<int>(std::min(cy + side / 2.0, double(k.height)));
  } else {
    w.left = static_cast<int>(cx - side / 2.0);
    w.top = static_cast<int>(cy - side / 2.0);
    w.right = w.left + side;
    w.bottom = w.top + side;
  }
  return w;
}

namespace {

// The path-traced colours of the window (only where objects are; the rest stays black).
std::vector<Vec3d> pathTraceWindow(const EmbreeScene& es, const std::vector<PlacedObject>& objects, const CropWindow& win,
                                   const PinholeIntrinsics& k, const CropShading& sh) {
  Scene scene;
  scene.camera.intrinsics = k;
  scene.camera.worldFromCam = Rigid3d::Identity();
  scene.models = es.scene().models;
  // Each model with its own colours and textures over the crop material (assets/appearance.h).
  std::vector<std::vector<int>> modelMats(scene.models.size());
  for (const PlacedObject& o : objects) {
    std::vector<int>& mats = modelMats[o.model];
    if (mats.empty())
      for (const Material& m : partMaterials(*scene.models[o.model], sh.material, sh.fileAppearance)) mats.push_back(scene.addMaterial(m));
    scene.addInstance("object", o.model, o.camFromModel, mats[0]).partMaterials = mats;
  }
  // The Phong weights carried over: a point light giving a white Lambertian surface facing it at
  // the first object's origin the radiance `diffuse`, and a constant environment of radiance
  // `ambient` (occluded where the part shadows itself). The background stays black (the crop
  // keeps object pixels only).
  Light l;
  l.type = LightType::Point;
  l.position = sh.light.positionCam;
  const double dm = (sh.light.positionCam - objects[0].camFromModel.translation()).norm() * 1e-3;
  l.intensity = sh.light.diffuse * 3.14159265358979323846 * dm * dm;
  Light env;
  env.type = LightType::Environment;
  env.intensity = sh.light.ambient;
  scene.lights = {l, env};
  EmbreeDevice device;
  EmbreeScene pes(device, scene);
  const LightSet lights(scene.lights);
  const TextureCache tex(scene);
  PathTracerSettings st = sh.pathTracer;
  st.windowX0 = std::max(0, win.left);
  st.windowY0 = std::max(0, win.top);
  st.windowW = std::min(k.width, win.right) - st.windowX0;
  st.windowH = std::min(k.height, win.bottom) - st.windowY0;
  std::vector<Vec3d> colours;
  if (st.windowW <= 0 || st.windowH <= 0) return colours;
  const ImageF img = renderPathTraced(pes, lights, tex, st);
  colours.resize(static_cast<size_t>(win.width()) * win.height(), Vec3d::Zero());
  for (int y = 0; y < st.windowH; ++y)
    for (int x = 0; x < st.windowW; ++x) {
      const int cx = st.windowX0 + x - win.left, cy = st.windowY0 + y - win.top;
      colours[static_cast<size_t>(cy) * win.width() + cx] = Vec3d(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2));
    }
  return colours;
}

}  // namespace

Vec3d phongFragment(const PhongLight& L, const Vec3d& color, const Vec3d& N, const Vec3d& l, const Vec3d& v) {
  const double ndl = N.dot(l);
  const Vec3d r = 2 * ndl * N - l;  // GLSL reflect(-l, N)
  return L.ambient * color + L.diffuse * std::max(0.0, ndl) * color + L.specular * std::max(0.0, r.dot(v)) * color;
}

Vec3d phongShade(const PhongLight& L, const Vec3d& color, const Vec3d& p, Vec3d n) {
  n.normalize();
  if (n.dot(p) > 0) n = -n;
  return phongFragment(L, color, n, (L.positionCam - p).normalized(), (-p).normalized());
}

namespace {

// What AAE's vertex and fragment shaders compute at a hit (all in the OpenCV camera frame: the
// reference's eye frame is this one with z negated, which keeps every dot product). Reconst
// (depth_shader_phong.vs): v_normal = normalize(transpose(inverse(view)) * vec4(n, 1)).xyz, whose
// fourth component 1 + c.n (c: the camera centre in model coordinates) weights each vertex's
// normal by 1 / sqrt(1 + (1 + c.n)^2) before interpolation; v_L = normalize(light - P) per vertex;
// v_color the vertex colour. Cad (cad_shader.vs, meshrenderer's recalculated normals): the face
// normal; the light direction light - P interpolated, i.e. exact per pixel; one colour.
Vec3d referenceShade(const Model& model, uint32_t partIndex, uint32_t prim, const Vec2f& uv, const Rigid3d& camFromModel, const CropShading& sh) {
  const TriangleMesh& mesh = model.parts[partIndex].mesh;
  const auto& tri = mesh.triangles[prim];
  const double b[3] = {1.0 - uv.x() - uv.y(), uv.x(), uv.y()};
  Vec3d P[3], p = Vec3d::Zero();
  for (int i = 0; i < 3; ++i) {
    P[i] = camFromModel * mesh.positions[tri[i]].cast<double>();
    p += b[i] * P[i];
  }
  const Mat3d& rot = camFromModel.linear();
  Vec3d n = Vec3d::Zero(), l = Vec3d::Zero(), color = sh.color;
  if (sh.model == AaeModel::Reconst) {
    const Vec3d c = -(rot.transpose() * camFromModel.translation());  // camera centre, model frame
    for (int i = 0; i < 3; ++i) {
      const Vec3d ni = mesh.normals[tri[i]].cast<double>();
      const double w = 1.0 + c.dot(ni);  // the vec4's fourth component
      n += b[i] * (rot * ni) / std::sqrt(ni.squaredNorm() + w * w);
      l += b[i] * (sh.light.positionCam - P[i]).normalized();
    }
    if (!mesh.colors.empty()) {
      color = Vec3d::Zero();
      for (int i = 0; i < 3; ++i) color += b[i] * mesh.colors[tri[i]].cast<double>();
    }
  } else {
    const Vec3f m0 = mesh.positions[tri[0]], m1 = mesh.positions[tri[1]], m2 = mesh.positions[tri[2]];
    const Vec3f f = (m1 - m0).cross(m2 - m0);  // calc_normals, in float as the reference
    const float len = f.norm();
    n = len > 0 ? Vec3d(rot * (f / len).cast<double>()) : Vec3d::Zero();
    l = sh.light.positionCam - p;
  }
  const double nl = n.norm(), ll = l.norm();
  return phongFragment(sh.light, color, nl > 0 ? Vec3d(n / nl) : n, ll > 0 ? Vec3d(l / ll) : l, (-p).normalized());
}

}  // namespace

CropPixels renderCrop(const EmbreeScene& es, const std::vector<PlacedObject>& objects, const PixelHits& hb, const CropWindow& win, int S,
                      const PinholeIntrinsics& k, const CropShading& sh, bool depth) {
  CropPixels out;
  out.bgr.assign(static_cast<size_t>(S) * S * 3, 0);
  out.object.assign(static_cast<size_t>(S) * S, 255);
  if (depth) out.depth.assign(static_cast<size_t>(S) * S, 0.0f);
  if (hb.t.empty() || win.empty()) return out;
  // Source pixel of each crop pixel, as cv2.resize with INTER_NEAREST picks it (resizeNN:
  // min(floor(dst * (1 / (dst_size / src_size))), src_size - 1)).
  std::vector<int> srcX(S), srcY(S);
  const double ifx = 1.0 / (double(S) / win.width()), ify = 1.0 / (double(S) / win.height());
  for (int i = 0; i < S; ++i) {
    srcX[i] = win.left + std::min(static_cast<int>(std::floor(i * ifx)), win.width() - 1);
    srcY[i] = win.top + std::min(static_cast<int>(std::floor(i * ify)), win.height() - 1);
  }
  const std::vector<Vec3d> path = sh.pathTraced ? pathTraceWindow(es, objects, win, k, sh) : std::vector<Vec3d>{};
  // Shade each covered source pixel once (the resize repeats most of them), as BGR bytes.
  std::vector<std::array<uint8_t, 3>> shaded(hb.t.size());
  std::vector<uint8_t> done(hb.t.size(), 0);
  auto shade = [&](size_t i, int x, int y) {
    Vec3d c;
    if (sh.pathTraced) {
      const int cx = x - win.left, cy = y - win.top;
      c = (path.empty() || cx < 0 || cy < 0 || cx >= win.width() || cy >= win.height()) ? Vec3d::Zero()
                                                                                          : path[static_cast<size_t>(cy) * win.width() + cx];
    } else {
      const PlacedObject& o = objects[hb.object[i]];
      c = referenceShade(*es.scene().models[o.model], hb.part[i], hb.prim[i], hb.bary[i], o.camFromModel, sh);
    }
    // GL_RGB8: clamped to [0, 1], rounded to the nearest of 255 steps; NaN (a degenerate normal) -> 0.
    for (int ch = 0; ch < 3; ++ch) {
      const double v = c[2 - ch] > 0 ? std::min(c[2 - ch], 1.0) : 0.0;
      shaded[i][ch] = static_cast<uint8_t>(std::lround(255.0 * v));  // BGR
    }
    done[i] = 1;
  };
  for (int v = 0; v < S; ++v)
    for (int u = 0; u < S; ++u) {
      size_t i;
      const int x = srcX[u], y = srcY[v];
      if (x < 0 || y < 0 || x >= k.width || y >= k.height || !hb.at(x, y, i)) continue;
      if (!done[i]) shade(i, x, y);
      const size_t p = static_cast<size_t>(v) * S + u;
      out.bgr[p * 3] = shaded[i][0];
      out.bgr[p * 3 + 1] = shaded[i][1];
      out.bgr[p * 3 + 2] = shaded[i][2];
      out.object[p] = hb.object[i];
      if (depth) out.depth[p] = hb.t[i];
    }
  return out;
}

}  // namespace binsynth
