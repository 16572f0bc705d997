# The sensors of BOP 2025's ITODD-MV scenes (docs/rigs.md): 3dlong (grey + depth, 1280x960, .tif;
# the evaluation sensor) and cam0-cam2 (grey only, 4224x2838, .tif). Names, modalities, sizes and
# file formats are the BOP toolkit's (dataset_params.py, itoddmv); intrinsics and the sensors'
# poses in the rig are nominal. 10 scenes x 10 views:
#   binsynth generate configs/itoddmv_rig.yaml --out out/itoddmv_rig
seed: 50
scenes: 10
views: 10
name: itoddmv_rig
part: {mesh: ../scenes/models/pegs.ply, units: mm, material: brushed_steel, obj_id: 1}
count: [40, 60]
bin: {inner_size: [400, 300, 150], wall: 8, material: grey_bin}
floor: {material: matte_floor, textures: procedural, tile_mm: [150, 600]}
camera:
  cap_angle_deg: 20
  height_mm: [640, 780]      # ITODD-MV's test camera-object distances: 638-776 mm (dataset_params.py)
  rig:
    - {name: 3dlong, resolution: [1280, 960], fov_deg: 40, modalities: [gray, depth], formats: {gray: tif, depth: tif}}
    - {name: cam0, resolution: [4224, 2838], fov_deg: 40, modalities: [gray], formats: {gray: tif}, rig_from_sensor: {t: [-200, 0, 0], euler_xyz_deg: [0, 15, 0]}}
    - {name: cam1, resolution: [4224, 2838], fov_deg: 40, modalities: [gray], formats: {gray: tif}, rig_from_sensor: {t: [100, -175, 0], euler_xyz_deg: [-13, -8, 0]}}
    - {name: cam2, resolution: [4224, 2838], fov_deg: 40, modalities: [gray], formats: {gray: tif}, rig_from_sensor: {t: [100, 175, 0], euler_xyz_deg: [13, -8, 0]}}
lights: {count: [1, 3], intensity: [4, 12], temperature_k: [4000, 6500], height_mm: [1000, 1500], environment: [0.1, 0.3]}
materials: {albedo_jitter: 0.08, roughness_jitter: 0.15}
render: {spp: 3, denoise: true, max_bounces: 3, glossy_bounces: 0}
output: {depth_scale: 0.1}
