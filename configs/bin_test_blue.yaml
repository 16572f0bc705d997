# Like the reference test set: camera fixed 30 cm straight above a plain blue bin.
seed: 7
scenes: 10
views: 1
name: bin_test_blue
part: {mesh: ../scenes/models/plate.ply, units: mm, material: grey_abs, obj_id: 1}
count: [20, 40]
bin: {inner_size: [300, 200, 100], wall: 8, material: blue_bin}
camera: {preset: realsense_d435_640x480, cap_angle_deg: 0, height_mm: [300, 300], look_jitter_mm: 0, roll_max_deg: 0}
lights: {count: [2, 2], intensity: [6, 6], temperature_k: [5500, 5500], environment: [0.2, 0.2]}
materials: {albedo_jitter: 0.0, roughness_jitter: 0.0}
render: {spp: 64, max_bounces: 3}
