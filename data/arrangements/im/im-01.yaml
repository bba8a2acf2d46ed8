# straight; chain gaps (m): 0.14 0.90 0.17 0.32 0.25 0.12 0.47 0.30 0.33; exit gap(s) at 2
name: im-01
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.968, y: 0.008, color: green}
  - {x: -0.963, y: 0.547, color: green}
  - {x: -0.928, y: 1.851, color: yellow}
  - {x: -0.722, y: 2.386, color: green}
  - {x: 0.000, y: 2.413, color: yellow}
  - {x: 0.644, y: 2.460, color: green}
  - {x: 1.136, y: 2.296, color: red}
  - {x: 1.064, y: 1.427, color: yellow}
  - {x: 1.043, y: 0.730, color: red}
  - {x: 1.082, y: 0.002, color: red}
