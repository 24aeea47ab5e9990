schema: 1
name: still-air
kind: environment
description: Laboratory air at rest around the actuator
properties:
  ambient_temperature:
    value: 23 degC
    source: "paper, Sec. II-B: room temperature of the tests"
  convection_top:
    value: 10 W/m^2/K
    source: "natural convection from a small horizontal plate, Nu = 0.54 Ra^(1/4): 5-12 W/m^2 K"
  convection_bottom:
    value: 10 W/m^2/K
    source: "natural convection, face down (Nu = 0.27 Ra^(1/4)) is lower; 10 taken for both, assumed"
  convection_edge:
    value: 10 W/m^2/K
    source: assumed (same order as the faces)
