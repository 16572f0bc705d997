# The sensors of BOP 2025's XYZ-IBD test scenes (docs/rigs.md): photoneo (grey + depth,
# 2064x1544), xyz (grey + depth, 1440x1080; the evaluation sensor) and realsense (rgb + depth,
# 1280x720), over XYZ-IBD's tote (355 x 265 x 150 mm, funnel walls). Names, modalities and sizes
# are the BOP toolkit's (dataset_params.py, xyzibd); the intrinsics and the sensors' poses in the
# rig are nominal, not the dataset's calibration. 20 scenes x 25 views:
#   binsynth generate configs/xyzibd_rig.yaml --out out/xyzibd_rig
seed: 75
scenes: 20
views: 25
name: xyzibd_rig
part: {mesh: ../scenes/models/l_bracket.ply, units: mm, material: brushed_steel, obj_id: 1}
count: [55, 60]
bin: {inner_size: [355, 265, 150], wall: 5, wall_slope_deg: 10, material: grey_bin}   # funnel walls: the floor is 302 x 212 mm
bin_appearance: {materials: [grey_bin, black_bin, blue_bin], hue_jitter_deg: 10, value_jitter: 0.3}
floor: {material: matte_floor, textures: procedural, tile_mm: [150, 600]}
camera:
  cap_angle_deg: 15            # elevation 75-90 deg
  azimuth_deg: [-15, 15]
  height_mm: [600, 750]
  roll_max_deg: 10
  rig:
    - {name: photoneo, resolution: [2064, 1544], fov_deg: 42, modalities: [gray, depth], rig_from_sensor: {t: [150, 0, 0], euler_xyz_deg: [0, -12, 0]}}
    - {name: xyz, resolution: [1440, 1080], fov_deg: 45, modalities: [gray, depth]}
    - name: realsense
      resolution: [1280, 720]
      fov_deg: 69
      modalities: [rgb, depth]
      sensor: realsense_d435
      formats: {rgb: png}
      rig_from_sensor: {t: [-130, 0, 0], euler_xyz_deg: [0, 10, 0]}
lights: {count: [1, 2], size_mm: 10, intensity: [1500, 5000], temperature_k: [4500, 6500], height_mm: [800, 1400], spread_mm: 500, environment: [0.05, 0.2]}
materials: {albedo_jitter: 0.1, roughness_jitter: 0.2}   # grey metallic randomisation
render: {spp: 3, denoise: true, max_bounces: 3, glossy_bounces: 0}
output: {depth_scale: 0.1}
