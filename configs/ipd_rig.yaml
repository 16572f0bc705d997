# The sensors of BOP 2025's IPD scenes (docs/rigs.md): photoneo (rgb + depth, 2064x1544; the
# evaluation sensor) and cam1-cam3 (rgb + depth, 3840x2160). IPD's polarisation images (aolp,
# dolp) are not rendered (not supported yet). Names, modalities and sizes are the BOP toolkit's
# (dataset_params.py, ipd); intrinsics and the sensors' poses in the rig are nominal. 10 scenes x 10 views:
#   binsynth generate configs/ipd_rig.yaml --out out/ipd_rig
seed: 41
scenes: 10
views: 10
name: ipd_rig
part: {mesh: ../scenes/models/channel.ply, units: mm, material: brushed_steel, obj_id: 1}
count: [60, 90]
bin: {inner_size: [400, 300, 150], wall: 8, material: grey_bin}
bin_appearance: {materials: [grey_bin, black_bin], hue_jitter_deg: 8, value_jitter: 0.25}
floor: {material: matte_floor, textures: procedural, tile_mm: [150, 600]}
camera:
  cap_angle_deg: 15
  height_mm: [700, 800]
  rig:
    - {name: photoneo, resolution: [2064, 1544], fov_deg: 42, modalities: [rgb, depth], formats: {rgb: png}}
    - {name: cam1, resolution: [3840, 2160], fov_deg: 50, modalities: [rgb, depth], formats: {rgb: png}, rig_from_sensor: {t: [-250, 0, 0], euler_xyz_deg: [0, 17, 0]}}
    - {name: cam2, resolution: [3840, 2160], fov_deg: 50, modalities: [rgb, depth], formats: {rgb: png}, rig_from_sensor: {t: [0, -250, 0], euler_xyz_deg: [-17, 0, 0]}}
    - {name: cam3, resolution: [3840, 2160], fov_deg: 50, modalities: [rgb, depth], formats: {rgb: png}, rig_from_sensor: {t: [250, 0, 0], euler_xyz_deg: [0, -17, 0]}}
lights: {count: [1, 3], intensity: [4, 12], temperature_k: [4000, 6500], height_mm: [1000, 1500], environment: [0.1, 0.3]}
materials: {albedo_jitter: 0.08, roughness_jitter: 0.15}
render: {spp: 3, denoise: true, max_bounces: 3, glossy_bounces: 0}
output: {depth_scale: 0.1}
