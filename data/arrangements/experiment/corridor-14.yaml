# funnel; chain gaps (m): 0.48 0.44 0.22 0.25 0.41 0.24 0.28 0.32 0.86; exit gap(s) at 9; colours free
name: corridor-14
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.984, y: 0.003, color: yellow}
  - {x: -0.785, y: 0.861, color: green}
  - {x: -0.668, y: 1.691, color: green}
  - {x: -0.459, y: 2.271, color: red}
  - {x: 0.076, y: 2.638, color: green}
  - {x: 0.885, y: 2.641, color: green}
  - {x: 1.523, y: 2.593, color: red}
  - {x: 1.414, y: 1.922, color: yellow}
  - {x: 1.179, y: 1.238, color: yellow}
  - {x: 0.920, y: 0.010, color: green}
