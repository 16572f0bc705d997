# The reference study's pose test set: 1,000 images of 300 parts, the camera fixed 30 cm straight
# above the bin ground, a plain blue bin, each image a new pile (1,000 scenes of one view).
# At the presets' render settings (3 spp + the denoiser, docs/rendering.md); about 7 s per image
# on 2 cores (300-part physics 4.1 s, render 2.4 s; 3 scenes, 2026-12-24), so about 2 h in all:
#   binsynth generate configs/bin_test_blue.yaml --out out/bin_test_blue
#   binsynth generate configs/bin_test_blue.yaml --out out/bin_test_blue --shard $SLURM_ARRAY_TASK_ID/8   # on a cluster (docs/cluster.md)
seed: 7
scenes: 1000
views: 1
name: bin_test_blue
part: {mesh: ../scenes/models/plate.ply, units: mm, material: grey_abs, obj_id: 1}
count: 300
bin: {inner_size: [400, 300, 120], wall: 8, material: blue_bin}
camera: {preset: realsense_d435_640x480, cap_angle_deg: 0, height_mm: [300, 300], look_jitter_mm: 0, roll_max_deg: 0}
lights: {count: [2, 2], intensity: [6, 6], temperature_k: [5500, 5500], environment: [0.2, 0.2]}
materials: {albedo_jitter: 0.0, roughness_jitter: 0.0}
render: {spp: 3, denoise: true, max_bounces: 3, glossy_bounces: 0}
