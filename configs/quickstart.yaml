# A tiny dataset in seconds (about 10 s on 2 cores, at the presets' render settings): 2 scenes x 2
# views of a real pile (90-110 U-channel parts, two to three
# layers deep) in a blue bin, 640x480.
#   binsynth generate configs/quickstart.yaml --out out/quickstart
seed: 1
scenes: 2
views: 2
name: binsynth_quickstart
part: {mesh: ../scenes/models/channel.ply, units: mm, material: grey_abs, obj_id: 1}
count: [90, 110]
bin: {inner_size: [200, 150, 80], wall: 6, material: blue_bin}
camera: {preset: realsense_d435_640x480, cap_angle_deg: 20, height_mm: [270, 330]}
lights: {count: [1, 2], intensity: [4, 10], temperature_k: [4000, 6500], environment: [0.1, 0.3]}
render: {spp: 3, denoise: true, max_bounces: 3, glossy_bounces: 0}   # the presets' settings (docs/rendering.md)
