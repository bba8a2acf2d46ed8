# bent; chain gaps (m): 0.26 0.43 0.86 0.27 0.30 0.22 0.45 0.39 0.24; exit gap(s) at 3
name: corridor-15
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.875, y: 0.012, color: red}
  - {x: -0.841, y: 0.673, color: green}
  - {x: -1.057, y: 1.477, color: red}
  - {x: -1.464, y: 2.670, color: green}
  - {x: -0.799, y: 2.653, color: red}
  - {x: -0.098, y: 2.682, color: green}
  - {x: 0.315, y: 2.215, color: red}
  - {x: 0.634, y: 1.428, color: red}
  - {x: 0.786, y: 0.651, color: red}
  - {x: 0.768, y: 0.015, color: green}
