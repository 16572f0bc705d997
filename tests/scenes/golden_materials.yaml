# Golden scene for the path tracer: plastic, metal and cardboard under a rect light, a spot
# and an equirectangular sky (tests/scenes/sky.png, 32x16) on a matte floor.
camera:
  resolution: [128, 96]
  intrinsics: {fx: 130, fy: 130, cx: 63.5, cy: 47.5}
  pose: {look_at: {eye: [0, -220, 160], target: [0, 0, 15], up: [0, 0, 1]}}
objects:
  - {name: floor, primitive: {type: plane, size: [2000, 2000]}, material: matte_floor}
  - {name: plastic, primitive: {type: box, size: [40, 40, 30]}, material: grey_abs, obj_id: 1, pose: {t: [-50, 0, 15], euler_xyz_deg: [0, 0, 30]}}
  - {name: steel, primitive: {type: box, size: [40, 40, 30]}, material: brushed_steel, obj_id: 2, pose: {t: [0, 20, 15], euler_xyz_deg: [0, 0, -20]}}
  - {name: box, primitive: {type: box, size: [40, 30, 30]}, material: cardboard, obj_id: 3, pose: {t: [50, -10, 15], euler_xyz_deg: [0, 0, 10]}}
lights:
  - {type: rect, position: [-100, -100, 300], target: [0, 0, 0], size: [150, 150], intensity: 4, temperature_k: 5500}
  - {type: spot, position: [150, -50, 200], target: [50, -10, 0], cone_deg: 20, falloff_deg: 5, intensity: 0.08}
  - {type: environment, map: sky.png, intensity: 0.6, rotation_deg: 45}
render: {spp: 32, max_bounces: 4}
