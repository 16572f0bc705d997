# Brushed stainless steel: conductor with a rough, grey-white specular colour.
description: brushed stainless steel
base_color: [0.66, 0.64, 0.62]
roughness: 0.35
metallic: 1.0
ior: 1.5
specular: 1.0
