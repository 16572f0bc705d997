# Used for objects that name no material and whose mesh file carries none.
description: neutral mid-grey plastic
base_color: [0.5, 0.5, 0.5]
roughness: 0.5
metallic: 0.0
ior: 1.5
specular: 1.0
