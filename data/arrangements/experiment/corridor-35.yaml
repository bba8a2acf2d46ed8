# bent; chain gaps (m): 0.18 1.03 0.21 0.23 0.28 0.22 0.11 0.52 0.42; exit gap(s) at 2; colours free
name: corridor-35
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.952, y: -0.014, color: green}
  - {x: -0.963, y: 0.570, color: green}
  - {x: -1.010, y: 1.998, color: green}
  - {x: -0.992, y: 2.610, color: green}
  - {x: -0.358, y: 2.602, color: yellow}
  - {x: 0.320, y: 2.615, color: green}
  - {x: 0.813, y: 2.239, color: yellow}
  - {x: 0.909, y: 1.738, color: green}
  - {x: 1.017, y: 0.827, color: yellow}
  - {x: 0.993, y: 0.003, color: green}
