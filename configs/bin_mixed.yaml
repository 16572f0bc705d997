# Six part types mixed in one bin: the two sample parts and four of the hard industrial shapes
# (scripts/make_parts.py makes every one of them), 30-50 parts per scene shared by weight, with
# their symmetries in models_info.json (checked against the meshes when the config is read).
seed: 40
scenes: 40
views: 25
name: bin_mixed
parts:
  - {mesh: ../scenes/models/plate.ply, obj_id: 1, name: plate, weight: 2, material: grey_abs,
     symmetry: {discrete: [[1, 0, 0, 0,  0, -1, 0, 0,  0, 0, -1, 0,  0, 0, 0, 1]]}}
  - {mesh: ../scenes/models/channel.ply, obj_id: 2, name: channel, weight: 2, material: brushed_steel,
     symmetry: {discrete: [[-1, 0, 0, 0,  0, -1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]]}}
  - {mesh: ../scenes/models/ring.ply, obj_id: 3, name: ring, weight: 1, material: brushed_steel,
     symmetry: {continuous: [{axis: [0, 0, 1], offset: [0, 0, 0]}], discrete: [[1, 0, 0, 0,  0, -1, 0, 0,  0, 0, -1, 0,  0, 0, 0, 1]]}}
  - {mesh: ../scenes/models/l_bracket.ply, obj_id: 4, name: l_bracket, weight: 1, material: grey_abs}
  - {mesh: ../scenes/models/pegs.ply, obj_id: 5, name: pegs, weight: 1, material: grey_abs}
  - {mesh: ../scenes/models/cup.ply, obj_id: 6, name: cup, count: [2, 4], material: grey_abs,
     symmetry: {continuous: [{axis: [0, 0, 1], offset: [0, 0, 0]}]}}
count: [30, 50]
bin: {inner_size: [300, 200, 100], wall: 8, material: blue_bin}
bin_appearance: {materials: [blue_bin, grey_bin, black_bin, red_bin], hue_jitter_deg: 8, value_jitter: 0.25}
floor: {material: matte_floor, textures: procedural, tile_mm: [150, 600]}
camera: {preset: realsense_d435_640x480, cap_angle_deg: 20, height_mm: [270, 330]}
lights: {count: [1, 4], intensity: [3, 12], temperature_k: [3500, 6500], environment: [0.1, 0.4]}
materials: {albedo_jitter: 0.05, roughness_jitter: 0.1}
render: {spp: 3, denoise: true, max_bounces: 3, glossy_bounces: 0}
# Pick labels (docs/pick.md): scene_pick.json per scene, the study's 8 mm cup; about 1 % of the render time.
pick: {suction: {cup_diameter_mm: 8}}
