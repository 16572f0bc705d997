# XYZ-IBD's own synthetic training recipe (docs/rigs.md): 55-60 instances of one part dropped into
# a 355 x 265 x 150 mm tote with funnel walls, one grey + depth camera 0.6-0.75 m above the bin at
# 75-90 deg elevation and +-15 deg azimuth, 25 views per scene, grey metallic materials
# randomised, 1-2 small (point-like) lights, depth_scale 0.1. Its training images are in BOP's
# classic single-sensor layout (the BOP toolkit reads XYZ-IBD's PBR split without sensor names),
# as here: gray/ and depth/. 50 scenes x 25 views:
#   binsynth generate configs/xyzibd_pbr.yaml --out out/xyzibd_pbr
seed: 51
scenes: 50
views: 25
name: xyzibd_pbr
part: {mesh: ../scenes/models/l_bracket.ply, units: mm, material: brushed_steel, obj_id: 1}
count: [55, 60]
bin: {inner_size: [355, 265, 150], wall: 5, wall_slope_deg: 10, material: grey_bin}   # funnel walls: the floor is 302 x 212 mm
bin_appearance: {materials: [grey_bin, black_bin, blue_bin], hue_jitter_deg: 10, value_jitter: 0.3}
floor: {material: matte_floor, textures: procedural, tile_mm: [150, 600]}
camera:
  cap_angle_deg: 15
  azimuth_deg: [-15, 15]
  height_mm: [600, 750]
  roll_max_deg: 10
  rig:
    - {name: xyz, resolution: [1440, 1080], fov_deg: 45, modalities: [gray, depth]}
lights: {count: [1, 2], size_mm: 10, intensity: [1500, 5000], temperature_k: [4500, 6500], height_mm: [800, 1400], spread_mm: 500, environment: [0.05, 0.2]}
materials: {albedo_jitter: 0.1, roughness_jitter: 0.2}
render: {spp: 3, denoise: true, max_bounces: 3, glossy_bounces: 0}
output: {depth_scale: 0.1}
