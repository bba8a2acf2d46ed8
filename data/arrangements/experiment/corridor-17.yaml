# straight; chain gaps (m): 0.87 0.27 0.16 0.33 0.34 0.12 0.34 0.25 0.34; exit gap(s) at 1; colours free
name: corridor-17
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.020, y: -0.002, color: red}
  - {x: -1.005, y: 1.272, color: yellow}
  - {x: -0.996, y: 1.943, color: yellow}
  - {x: -0.923, y: 2.503, color: red}
  - {x: -0.196, y: 2.455, color: green}
  - {x: 0.546, y: 2.450, color: yellow}
  - {x: 0.941, y: 2.119, color: green}
  - {x: 0.896, y: 1.378, color: red}
  - {x: 0.938, y: 0.729, color: yellow}
  - {x: 0.944, y: -0.012, color: red}
