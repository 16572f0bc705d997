# Light grey polypropylene bin (a common industrial tote colour).
description: light grey polypropylene bin, matte-satin
base_color: [0.32, 0.33, 0.34]
roughness: 0.55
metallic: 0.0
ior: 1.49
specular: 1.0
