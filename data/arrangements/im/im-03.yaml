# bent; chain gaps (m): 0.25 0.18 0.88 0.50 0.39 0.27 0.18 0.22 0.36; exit gap(s) at 3
name: im-03
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.056, y: -0.016, color: green}
  - {x: -1.060, y: 0.630, color: red}
  - {x: -1.033, y: 1.206, color: yellow}
  - {x: -1.411, y: 2.431, color: red}
  - {x: -0.513, y: 2.418, color: yellow}
  - {x: 0.277, y: 2.416, color: green}
  - {x: 0.710, y: 1.906, color: red}
  - {x: 0.893, y: 1.356, color: green}
  - {x: 0.994, y: 0.743, color: red}
  - {x: 0.990, y: -0.014, color: red}
