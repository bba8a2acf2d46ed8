# straight; chain gaps (m): 0.17 0.22 0.54 0.09 0.93 0.16 0.16 0.38 0.41; exit gap(s) at 5; colours free
name: corridor-37
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.127, y: -0.012, color: yellow}
  - {x: -1.111, y: 0.562, color: red}
  - {x: -1.161, y: 1.180, color: yellow}
  - {x: -1.149, y: 2.123, color: red}
  - {x: -0.750, y: 2.400, color: red}
  - {x: 0.578, y: 2.447, color: green}
  - {x: 1.036, y: 2.127, color: yellow}
  - {x: 1.067, y: 1.565, color: yellow}
  - {x: 1.111, y: 0.783, color: red}
  - {x: 1.038, y: -0.019, color: yellow}
