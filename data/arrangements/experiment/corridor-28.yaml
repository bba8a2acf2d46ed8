# offset; chain gaps (m): 0.35 1.03 0.21 0.24 0.29 0.30 0.17 0.36 0.48; exit gap(s) at 2
name: corridor-28
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.871, y: 0.012, color: green}
  - {x: -0.867, y: 0.760, color: green}
  - {x: -1.213, y: 2.143, color: green}
  - {x: -1.028, y: 2.721, color: yellow}
  - {x: -0.392, y: 2.817, color: yellow}
  - {x: 0.293, y: 2.778, color: green}
  - {x: 0.438, y: 2.097, color: red}
  - {x: 0.709, y: 1.595, color: yellow}
  - {x: 0.931, y: 0.870, color: green}
  - {x: 0.889, y: -0.012, color: green}
