# Golden scene: three boxes on a floor, oblique camera, one box truncated by the image border.
camera:
  resolution: [128, 96]
  intrinsics: {fx: 120, fy: 121, cx: 63.5, cy: 47.5}
  pose:
    look_at: {eye: [60, -140, 220], target: [0, 0, 0], up: [0, 0, 1]}
objects:
  - {name: floor, primitive: {type: plane, size: [1000, 1000]}, material: matte_floor}
  - {name: a, primitive: {type: box, size: [36, 23, 8]}, material: grey_abs, obj_id: 1, pose: {t: [0, 0, 4], euler_xyz_deg: [0, 0, 20]}}
  - {name: b, primitive: {type: box, size: [30, 20, 20]}, material: cardboard, obj_id: 2, pose: {t: [-25, 25, 10], euler_xyz_deg: [0, 0, -30]}}
  - {name: c, primitive: {type: box, size: [40, 40, 40]}, material: brushed_steel, obj_id: 3, pose: {t: [118, 45, 20], euler_xyz_deg: [0, 0, 10]}}
lights:
  - {type: point, position: [100, -150, 400], intensity: 1.5}
  - {type: environment, color: [0.8, 0.85, 1.0], intensity: 0.4}
render: {spp: 16, max_bounces: 3}
