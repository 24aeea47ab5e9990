schema: 1
name: nylon-200d-tpu
kind: sheet
description: Thermoplastic-impregnated nylon 200D heat-sealable fabric (Seattle Fabrics)
properties:
  youngs_modulus:
    value: 510 MPa
    source: "paper, Sec. II: uniaxial quasi-static tensile test, Fig. 3A"
  poisson_ratio:
    value: 0.38
    source: "paper, Sec. IV-A: value used in the ABAQUS model"
  thickness:
    value: 0.15 mm
    source: assumed (typical 200D TPU-coated nylon)
  density:
    value: 1100 kg/m^3
    source: assumed (nylon 6,6 1140 kg/m^3, TPU 1100-1200 kg/m^3)
  thermal_conductivity:
    value: 0.25 W/m/K
    source: "nylon/TPU handbook values (nylon 0.25, TPU 0.19-0.25 W/m K)"
  specific_heat:
    value: 1700 J/kg/K
    source: "nylon/TPU handbook values (nylon 1670, TPU 1800 J/kg K)"
  emissivity:
    value: 0.9
    source: "tables: polymer fabrics 0.88-0.95"
  max_temperature:
    value: 450 degC
    source: "assumed: nylon 6,6 and TPU decompose from about 350-400 degC (TGA onsets in polymer handbooks); past this the run stops, as the laminate would not survive"
