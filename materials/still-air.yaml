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
  # Air properties at 1 atm for `convection: natural` (film temperature (T_s + T_a)/2),
  # interpolated linearly between the points and held constant outside 250-600 K.
  air_conductivity:
    x: [250 K, 300 K, 350 K, 400 K, 450 K, 500 K, 550 K, 600 K]
    y: [0.0223 W/m/K, 0.0263 W/m/K, 0.0300 W/m/K, 0.0338 W/m/K, 0.0373 W/m/K, 0.0407 W/m/K, 0.0439 W/m/K, 0.0469 W/m/K]
    source: "Incropera & DeWitt, Fundamentals of Heat and Mass Transfer, Table A.4 (air, 1 atm)"
  air_viscosity:
    x: [250 K, 300 K, 350 K, 400 K, 450 K, 500 K, 550 K, 600 K]
    y: [1.596e-5 Pa*s, 1.846e-5 Pa*s, 2.082e-5 Pa*s, 2.301e-5 Pa*s, 2.507e-5 Pa*s, 2.701e-5 Pa*s, 2.884e-5 Pa*s, 3.058e-5 Pa*s]
    source: "Incropera & DeWitt, Table A.4 (air, 1 atm)"
  air_density:
    x: [250 K, 300 K, 350 K, 400 K, 450 K, 500 K, 550 K, 600 K]
    y: [1.3947 kg/m^3, 1.1614 kg/m^3, 0.9950 kg/m^3, 0.8711 kg/m^3, 0.7740 kg/m^3, 0.6964 kg/m^3, 0.6329 kg/m^3, 0.5804 kg/m^3]
    source: "Incropera & DeWitt, Table A.4 (air, 1 atm)"
  air_prandtl:
    x: [250 K, 300 K, 350 K, 400 K, 450 K, 500 K, 550 K, 600 K]
    y: [0.720, 0.707, 0.700, 0.690, 0.686, 0.684, 0.683, 0.685]
    source: "Incropera & DeWitt, Table A.4 (air, 1 atm)"
