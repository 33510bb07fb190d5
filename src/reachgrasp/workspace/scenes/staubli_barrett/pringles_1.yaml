name: staubli_barrett/pringles_1
robot: staubli_barrett
reachability: staubli-barrett-paper
hand: barrett
object:
  spec: cylinder:0.0375:0.25
  xyz:
  - 0.25
  - -0.3
  - 0.0
  rpy:
  - 0.0
  - 0.0
  - 1.9908
obstacles:
- type: box
  name: box0
  size:
  - 0.07
  - 0.07
  - 0.1959
  xyz:
  - 0.3264
  - -0.1298
  - 0.0979
  rpy:
  - 0.0
  - 0.0
  - 0.9928
- type: cylinder
  name: can1
  radius: 0.035
  length: 0.1617
  xyz:
  - 0.2431
  - -0.4503
  - 0.0808
