# The harvester of Table 1, Sensors 2023, 23, 5978 (a PSI-5H5E bimorph): a substrate whose
# clamped end is covered by two identical piezoelectric layers, series-connected.
name: "1"
source: "Sensors 2023, 23, 5978, Table 1 (e31 = -10.8 C/m^2; its magnitude enters theta^2)"
layers: 2
substrate:
  length_mm: 48.8
  width_mm: 12.7
  thickness_mm: 0.60
  density_kg_m3: 7640.0
  youngs_modulus_gpa: 167.0
piezo:
  length_mm: 13.2
  width_mm: 12.7
  thickness_mm: 0.277
  density_kg_m3: 7520.0
  youngs_modulus_gpa: 46.0
  e31_c_m2: 10.8
  eps33_nf_m: 25.1
damping_ratio: 0.0073     # eta = 2 zeta = 0.0146, the paper's baseline (section 3.3)
rotor:                    # the paper's plectrum in the default length scale W = 0.1 mm
  radius_mm: 30.0         # R = 300 W
  kappa: 316.23           # contact stiffness over the modal stiffness
  plectra: 1
  rpm: [100.0, 4500.0]
load_kohm: null           # null: the load that gives the paper's rho = 4.78
limits:
  max_contact_force_n: null     # null: no limit
  max_tip_displacement_mm: null
  max_strain: null
