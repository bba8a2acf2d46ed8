# straight; chain gaps (m): 0.39 0.97 0.22 0.29 0.30 0.10 0.29 0.43 0.51; exit gap(s) at 2; colours free
name: corridor-29
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.055, y: -0.008, color: green}
  - {x: -1.119, y: 0.775, color: yellow}
  - {x: -1.059, y: 2.143, color: red}
  - {x: -0.907, y: 2.741, color: red}
  - {x: -0.218, y: 2.773, color: green}
  - {x: 0.476, y: 2.723, color: green}
  - {x: 0.893, y: 2.440, color: red}
  - {x: 0.895, y: 1.751, color: green}
  - {x: 0.935, y: 0.918, color: green}
  - {x: 0.909, y: 0.012, color: green}
