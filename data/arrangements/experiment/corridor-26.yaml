# funnel; chain gaps (m): 0.24 0.52 0.32 0.36 0.16 0.22 0.23 0.92 0.33; exit gap(s) at 8; colours free
name: corridor-26
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.985, y: -0.020, color: green}
  - {x: -1.003, y: 0.619, color: red}
  - {x: -0.956, y: 1.536, color: yellow}
  - {x: -0.986, y: 2.257, color: green}
  - {x: -0.226, y: 2.198, color: red}
  - {x: 0.338, y: 2.201, color: red}
  - {x: 0.956, y: 2.218, color: yellow}
  - {x: 1.497, y: 1.902, color: green}
  - {x: 0.936, y: 0.704, color: green}
  - {x: 0.718, y: 0.007, color: red}
