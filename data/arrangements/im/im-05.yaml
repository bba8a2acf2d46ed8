# straight; chain gaps (m): 0.23 0.47 0.24 0.15 0.33 0.16 0.16 0.94 0.15; exit gap(s) at 8
name: im-05
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.992, y: 0.008, color: green}
  - {x: -0.986, y: 0.640, color: green}
  - {x: -1.012, y: 1.512, color: green}
  - {x: -1.014, y: 2.148, color: yellow}
  - {x: -0.495, y: 2.336, color: red}
  - {x: 0.237, y: 2.295, color: green}
  - {x: 0.792, y: 2.319, color: red}
  - {x: 1.154, y: 1.889, color: green}
  - {x: 1.170, y: 0.552, color: green}
  - {x: 1.152, y: 0.001, color: red}
