# Matte grey floor / table top: a diffuse background.
description: matte grey floor
base_color: [0.40, 0.40, 0.40]
roughness: 1.0
metallic: 0.0
ior: 1.5
specular: 0.1
