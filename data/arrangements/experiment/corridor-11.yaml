# bent; chain gaps (m): 0.21 1.01 0.16 0.33 0.24 0.30 0.49 0.44 0.14; exit gap(s) at 2; colours free
name: corridor-11
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.076, y: 0.011, color: yellow}
  - {x: -1.078, y: 0.621, color: green}
  - {x: -1.343, y: 2.007, color: yellow}
  - {x: -1.349, y: 2.563, color: red}
  - {x: -0.622, y: 2.557, color: green}
  - {x: 0.016, y: 2.607, color: red}
  - {x: 0.597, y: 2.222, color: green}
  - {x: 0.833, y: 1.368, color: yellow}
  - {x: 0.884, y: 0.529, color: yellow}
  - {x: 0.889, y: -0.007, color: green}
