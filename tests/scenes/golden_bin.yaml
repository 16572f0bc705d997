# Golden scene: an open bin seen from above with a tilted mesh part (OBJ file) and a box on top.
camera:
  resolution: [128, 96]
  fov_deg: 60
  pose:
    cam_R_w2c: [1, 0, 0, 0, -1, 0, 0, 0, -1]
    cam_t_w2c: [0, 0, 250]
objects:
  - {name: bin, primitive: {type: bin, inner_size: [200, 150, 60], wall: 5}, material: blue_bin}
  - name: wedge
    mesh: wedge.obj
    units: cm
    material: grey_abs
    obj_id: 1
    pose: {t: [10, -5, 0], axis_angle_deg: [0, 0, 1, 35]}
  - {name: lid, primitive: {type: box, size: [30, 30, 5]}, material: cardboard, obj_id: 2, pose: {t: [0, -5, 32.5], euler_xyz_deg: [8, 0, 0]}}
lights:
  - {type: point, position: [100, -150, 400], intensity: 1.5}
  - {type: environment, color: [0.8, 0.85, 1.0], intensity: 0.4}
render: {spp: 16, max_bounces: 3, glossy_bounces: 0}  # BlenderProc's limits, as the dataset presets
