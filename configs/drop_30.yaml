# 30 plates with a hole dropped into a small bin; `binsynth drop configs/drop_30.yaml --out out/drop30`
seed: 1
part:
  mesh: ../scenes/models/plate.ply
  units: mm
  collision: auto
  friction: 0.5
  restitution: 0.05
  material: grey_abs
  obj_id: 1
count: 30
bin: {inner_size: [200, 150, 80], wall: 6, material: blue_bin}
