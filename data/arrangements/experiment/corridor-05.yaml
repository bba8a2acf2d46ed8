# straight; chain gaps (m): 0.15 0.30 0.20 0.39 0.28 0.41 0.28 0.90 0.30; exit gap(s) at 8; colours free
name: corridor-05
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.972, y: 0.007, color: green}
  - {x: -0.940, y: 0.557, color: green}
  - {x: -0.983, y: 1.253, color: red}
  - {x: -0.982, y: 1.848, color: red}
  - {x: -0.960, y: 2.638, color: yellow}
  - {x: -0.282, y: 2.679, color: yellow}
  - {x: 0.528, y: 2.639, color: yellow}
  - {x: 0.707, y: 1.979, color: yellow}
  - {x: 0.689, y: 0.680, color: yellow}
  - {x: 0.692, y: -0.017, color: yellow}
