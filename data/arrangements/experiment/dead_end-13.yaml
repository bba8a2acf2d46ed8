# straight; chain gaps (m): 0.45 0.25 0.28 0.25 0.49 0.22 0.41 0.15 0.50; colours free
name: dead_end-13
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.035, y: 0.008, color: green}
  - {x: -1.118, y: 0.851, color: yellow}
  - {x: -1.078, y: 1.501, color: red}
  - {x: -1.034, y: 2.182, color: green}
  - {x: -0.398, y: 2.325, color: yellow}
  - {x: 0.484, y: 2.414, color: red}
  - {x: 1.080, y: 2.257, color: yellow}
  - {x: 1.148, y: 1.445, color: green}
  - {x: 1.181, y: 0.901, color: yellow}
  - {x: 1.148, y: -0.003, color: yellow}
