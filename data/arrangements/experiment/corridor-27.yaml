# bent; chain gaps (m): 0.17 0.22 0.51 0.14 0.36 0.39 0.11 0.46 0.94; exit gap(s) at 9; colours free
name: corridor-27
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.992, y: -0.008, color: green}
  - {x: -0.994, y: 0.563, color: red}
  - {x: -1.021, y: 1.179, color: green}
  - {x: -0.698, y: 2.032, color: red}
  - {x: -0.463, y: 2.517, color: green}
  - {x: 0.294, y: 2.448, color: green}
  - {x: 1.072, y: 2.559, color: yellow}
  - {x: 1.399, y: 2.164, color: red}
  - {x: 1.142, y: 1.339, color: green}
  - {x: 1.076, y: -0.001, color: yellow}
