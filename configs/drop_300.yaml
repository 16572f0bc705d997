# 300 U-channel parts (non-convex: convex decomposition) in a 40 x 30 cm bin.
seed: 1
part:
  mesh: ../scenes/models/channel.ply
  units: mm
  collision: auto
  material: grey_abs
  obj_id: 1
count: 300
bin: {inner_size: [400, 300, 120], wall: 8, material: blue_bin}
