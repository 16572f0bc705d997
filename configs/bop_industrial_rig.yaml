# A three-sensor rig over a bin in BOP's multi-sensor layout (BOP-Industrial, docs/rigs.md): a
# structured-light 3D sensor (grey + depth, as the industrial datasets' Photoneo and 3D-long
# scanners), an RGB-D camera and a grey-only high-resolution camera, all seeing one settled pile.
# 200 views (20 scenes x 10 views) of 3 sensors, 5.3 megapixels per view:
#   binsynth generate configs/bop_industrial_rig.yaml --out out/bop_industrial_rig
# Files: rgb_rgbd/, gray_depth3d/ and gray_mono/ (.tif), depth_{sensor}/, mask_{sensor}/,
# mask_visib_{sensor}/, scene_*_{sensor}.json per scene and camera_{sensor}.json at the root.
seed: 2025
scenes: 20
views: 10
name: bop_industrial_rig
part: {mesh: ../scenes/models/l_bracket.ply, units: mm, material: brushed_steel, obj_id: 1}
count: [60, 80]
bin: {inner_size: [400, 300, 150], wall: 8, material: grey_bin}
bin_appearance: {materials: [grey_bin, black_bin, blue_bin], hue_jitter_deg: 8, value_jitter: 0.25}
floor: {material: matte_floor, textures: procedural, tile_mm: [150, 600]}
camera:
  cap_angle_deg: 15          # the rig's pose, drawn per view: within 15 deg of vertical ...
  height_mm: [650, 750]      # ... 0.65-0.75 m above the bin floor
  rig:
    - name: depth3d           # the rig's reference: structured light, grey + depth
      resolution: [1280, 960]
      fov_deg: 45
      modalities: [gray, depth]
      formats: {gray: tif, depth: tif}
    - name: rgbd              # an RGB-D camera beside it, turned towards the bin centre
      resolution: [1280, 720]
      fov_deg: 69
      modalities: [rgb, depth]
      sensor: realsense_d435
      rig_from_sensor: {t: [-120, 0, 0], euler_xyz_deg: [0, 10, 0]}
    - name: mono              # a grey-only high-resolution camera on the other side
      resolution: [2048, 1536]
      fov_deg: 40
      modalities: [gray]
      formats: {gray: tif}
      rig_from_sensor: {t: [150, 0, 0], euler_xyz_deg: [0, -12, 0]}
lights: {count: [1, 3], intensity: [4, 12], temperature_k: [4000, 6500], height_mm: [900, 1400], environment: [0.1, 0.3]}
materials: {albedo_jitter: 0.08, roughness_jitter: 0.15}
render: {spp: 3, denoise: true, max_bounces: 3, glossy_bounces: 0}   # the presets' settings (docs/rendering.md)
output: {depth_scale: 0.1}
