"""From the harvester's tables to the model: a stepped bimorph cantilever in SI units.

The beam is a substrate of length L whose clamped end is covered over L_p by two identical
piezoelectric layers (Tables 1 and A1). Covered and bare segments have their own bending
stiffness EI and mass per length m, so the first bending mode is that of a two-segment
clamped-free Euler-Bernoulli beam: the 8x8 characteristic determinant (built with sympy,
solved numerically) gives omega_n and the mode shape phi, normalised to phi(L) = 1 so the
modal coordinate is the tip deflection.

Modal mass M = int m phi^2, stiffness K = omega_n^2 M = int EI phi''^2. Appendix A (eq. A5),
series-connected layers: C_p = eps33 b L_p / (2 h_p), theta = e31 b (h_p + h_s)/2 phi'(L_p)
(the integral of phi'' from the clamp, phi'(0) = 0), with e31 = d31 E_p where a table gives
d31, and the table's permittivity taken as eps33^S.

Dimensionless groups (eqs. 4-5) for a load R_load: eta = 2 zeta, rho = 1/(R_load C_p omega_n),
and, dividing eq. (1) by M so its coupling is theta/M while eq. (2) keeps theta,
theta_e = theta^2 / (M C_p omega_n^2). Eq. (5) prints theta_e = 2 theta^2/(C_p omega_n^2): the
factor 2 (and the missing M) are examined in the report. Scales: T = 1/omega_n, a length W
(free for gamma = 0; chosen in config), V = omega_n^2 W M / theta, and a contact stiffness
k_c = kappa K for the tip force.

The package, one module per job: `harvester` (the beam's layers and sections), `files`
(harvester and device files: schema, checks, loaders), `beam` (the stepped beam's modes and
the modal model), `scales` (the dimensionless groups and their SI scales) and `si` (the
bridge the command line and the workflow use). Every public name is importable from
``plectrum.physical`` itself.
"""

from .beam import (
    MAX_SHEAR_CORRECTION,
    UNIFORM_ROOT,
    BeamModes,
    ModalModel,
    ModeShape,
    SteppedBeam,
    beam_modes,
    clamp_strain_per_tip,
    hermite_fe_frequencies,
    hermite_fe_frequency,
    max_modes,
    modal_model,
    mode_shape,
    natural_frequencies,
    natural_frequency,
    shear_correction,
    stepped_beam,
)
from .files import (
    BUILTIN,
    EPS0,
    FIELD_RANGES,
    HARVESTER_DIR,
    HARVESTER_KEYS,
    LAYER_FIELDS,
    LIMIT_KEYS,
    PIEZO_COUPLING,
    PIEZO_PERMITTIVITY,
    ROTOR_KEYS,
    TABLE_1,
    TABLE_A1,
    TABLES,
    Device,
    HarvesterFileError,
    Limits,
    Rotor,
    check_keys,
    harvester,
    load_device,
    load_harvester,
    positive_field,
    read_yaml,
)
from .harvester import Harvester, Layer
from .scales import Scales, dimensionless, dimensionless_modes, load_for_rho
from .si import (
    DEFAULT_LENGTH_SCALE,
    circuit_scales,
    circuit_summary_si,
    mode_summary_si,
    parameter_report,
    periodic_summary_si,
    si_model,
    single_summary_si,
)

__all__ = ["BUILTIN", "BeamModes", "DEFAULT_LENGTH_SCALE", "Device", "EPS0", "FIELD_RANGES",
           "HARVESTER_DIR", "HARVESTER_KEYS", "Harvester", "HarvesterFileError", "LAYER_FIELDS",
           "LIMIT_KEYS", "Layer", "Limits", "MAX_SHEAR_CORRECTION", "ModalModel", "ModeShape",
           "PIEZO_COUPLING", "PIEZO_PERMITTIVITY", "ROTOR_KEYS", "Rotor", "Scales", "SteppedBeam",
           "TABLES", "TABLE_1", "TABLE_A1", "UNIFORM_ROOT", "beam_modes", "check_keys",
           "circuit_scales", "circuit_summary_si", "clamp_strain_per_tip", "dimensionless",
           "dimensionless_modes",
           "harvester", "hermite_fe_frequencies", "hermite_fe_frequency", "load_device",
           "load_for_rho", "load_harvester", "max_modes", "modal_model", "mode_shape",
           "mode_summary_si",
           "natural_frequencies", "natural_frequency", "parameter_report", "periodic_summary_si",
           "positive_field", "read_yaml", "shear_correction", "si_model", "single_summary_si",
           "stepped_beam"]
