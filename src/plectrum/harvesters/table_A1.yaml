# The harvester of Table A1, Sensors 2023, 23, 5978 (the harvester of the paper's Ref. [37]).
name: "A1"
source: "Sensors 2023, 23, 5978, Table A1; e31 = d31 E_p = 186 pm/V x 40 GPa = 7.44 C/m^2"
layers: 2
substrate:
  length_mm: 56.8
  width_mm: 10.5
  thickness_mm: 0.6
  density_kg_m3: 8363.0
  youngs_modulus_gpa: 75.0
piezo:
  length_mm: 46.4
  width_mm: 6.5
  thickness_mm: 0.2
  density_kg_m3: 7488.0
  youngs_modulus_gpa: 40.0
  d31_pm_v: 186.0
  eps33_nf_m: 19.52
damping_ratio: 0.0073
rotor:
  radius_mm: 30.0
  kappa: 316.23
  plectra: 1
  rpm: [100.0, 4500.0]
load_kohm: null
limits:
  max_contact_force_n: null
  max_tip_displacement_mm: null
  max_strain: null
