#include "config/pick_config.h"

namespace binsynth {

PickConfig parsePickConfig(const YamlNode& n) {
  PickConfig c;
  n.allowOnly({"enabled", "friction", "contact_mm", "suction", "gripper"}, " for pick");
  c.enabled = n.has("enabled") ? n["enabled"].asBool() : true;
  if (auto v = n.optional("friction")) c.friction = v->asDoubleIn(0.01, 5);
  if (auto v = n.optional("contact_mm")) c.contactMm = v->asDoubleIn(0.01, 10);
  if (auto s = n.optional("suction")) {
    s->allowOnly({"cup_diameter_mm", "max_deviation_mm", "approach_mm", "top_k"}, " for pick.suction");
    if (auto v = s->optional("cup_diameter_mm")) c.suction.diameterMm = v->asDoubleIn(0.5, 500);
    if (auto v = s->optional("max_deviation_mm")) c.suction.maxDeviationMm = v->asDoubleIn(0.001, 50);
    if (auto v = s->optional("approach_mm")) c.suction.approachMm = v->asDoubleIn(0, 2000);
    if (auto v = s->optional("top_k")) c.suction.topK = static_cast<int>(v->asIntIn(0, 1000));
  }
  if (auto g = n.optional("gripper")) {
    g->allowOnly({"width_mm", "finger_mm", "palm_mm", "clearance_mm", "approach_cone_deg", "top_k"}, " for pick.gripper");
    if (auto v = g->optional("width_mm")) {
      const auto w = v->asDoubles(2);
      if (!(w[0] > 0 && w[0] < w[1] && w[1] <= 1000)) v->fail("width_mm must be [min, max] with 0 < min < max <= 1000");
      c.gripper.minWidthMm = w[0], c.gripper.maxWidthMm = w[1];
    }
    auto box = [](const YamlNode& v, bool zeroX) {
      const auto b = v.asDoubles(3);
      for (int i = 0; i < 3; ++i)
        if (!((b[i] > 0 || (zeroX && i == 0 && b[i] == 0)) && b[i] <= 1000)) v.fail("sizes must be in (0, 1000] mm");
      return Vec3d(b[0], b[1], b[2]);
    };
    if (auto v = g->optional("finger_mm")) c.gripper.fingerMm = box(*v, false);
    if (auto v = g->optional("palm_mm")) c.gripper.palmMm = box(*v, true);
    if (auto v = g->optional("clearance_mm")) c.gripper.clearanceMm = v->asDoubleIn(0, 50);
    if (auto v = g->optional("approach_cone_deg")) c.gripper.approachConeDeg = v->asDoubleIn(0, 90);
    if (auto v = g->optional("top_k")) c.gripper.topK = static_cast<int>(v->asIntIn(0, 1000));
  }
  return c;
}

}  // namespace binsynth
