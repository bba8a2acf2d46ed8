# bent; chain gaps (m): 0.45 0.32 0.30 0.34 0.45 0.16 0.23 0.51 1.05; exit gap(s) at 9
name: corridor-23
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.023, y: 0.000, color: green}
  - {x: -0.996, y: 0.847, color: yellow}
  - {x: -1.104, y: 1.554, color: red}
  - {x: -1.230, y: 2.243, color: yellow}
  - {x: -1.293, y: 2.978, color: green}
  - {x: -0.451, y: 2.904, color: red}
  - {x: 0.108, y: 2.906, color: yellow}
  - {x: 0.346, y: 2.323, color: red}
  - {x: 0.622, y: 1.452, color: yellow}
  - {x: 0.630, y: -0.001, color: yellow}
