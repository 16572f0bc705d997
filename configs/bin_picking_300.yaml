# 300 parts per scene (dense piles), like the reference study's realistic training set (BOP-style 25 views per scene).
# Makes 1,000 images (40 scenes x 25 views), about 3.8 s per image on 2 cores (measured
# 2026-12-24, docs/dataset.md):
#   binsynth generate configs/bin_picking_300.yaml --out out/bin_picking_300
# The study's 5,000 images are 200 scenes: 5 jobs of 40 into one dataset, about 5.3 h on 2 cores
# (or a Slurm array, docs/cluster.md):
#   for i in $(seq 0 4); do binsynth generate configs/bin_picking_300.yaml --out out/bin_picking_300 --first-scene $((40 * i)); done
seed: 300
scenes: 40
views: 25
name: bin_picking_300
part: {mesh: ../scenes/models/plate.ply, units: mm, material: grey_abs, obj_id: 1}
count: 300
bin: {inner_size: [400, 300, 120], wall: 8, material: blue_bin}
# Domain randomisation of the background: bin colour per scene (the blue test bin among others), textured floors.
bin_appearance: {materials: [blue_bin, grey_bin, black_bin, red_bin], hue_jitter_deg: 8, value_jitter: 0.25}
floor: {material: matte_floor, textures: procedural, tile_mm: [150, 600]}
camera: {preset: realsense_d435_640x480, cap_angle_deg: 20, height_mm: [270, 330]}
lights: {count: [1, 4], intensity: [3, 12], temperature_k: [3500, 6500], environment: [0.1, 0.4]}
materials: {albedo_jitter: 0.05, roughness_jitter: 0.1}
# BlenderProc's bounce limits (max 3 bounces, no glossy bounces; glossy_bounces: 1 adds glossy
# interreflections) at equal or better quality than its Cycles at 50 samples: 3 samples and the
# denoiser (8x at instance edges and where it pools little, plane fits in its first passes)
# score 0.3-5.4 dB above Cycles' 50-spp PSNR on all three scripts/bench_vs_cycles scenes (seeds
# 1-6) and 0.7-1.5 dB above on the cup pile (seeds 1-5)
# (docs/rendering.md). denoise: false and spp: 50 give the raw path tracer at about that quality.
render: {spp: 3, denoise: true, max_bounces: 3, glossy_bounces: 0}
# Pick labels (docs/pick.md): scene_pick.json per scene, the study's 8 mm cup; about 1 % of the render time.
pick: {suction: {cup_diameter_mm: 8}}
