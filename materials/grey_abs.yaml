# Grey ABS plastic of small injection-moulded industrial parts: slightly rough dielectric.
description: grey ABS plastic (injection moulded, satin finish)
base_color: [0.30, 0.30, 0.31]
roughness: 0.45
metallic: 0.0
ior: 1.54
specular: 1.0
