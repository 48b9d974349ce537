"""Material parameters: names, SI units, and their packing into compiled-kernel tables.

Every material of a scene is one row of a ``float64[n_materials, N_PARAMS]`` table; the
compiled kernels read a parameter as ``params[material_id, SLOT]`` with the slot
constants below, and choose the physics of a material through small integer model codes
(``EOS_*``, ``YIELD_*``, ``FRICTION_*``, ``POROSITY_*``). Integer dispatch keeps Numba's
on-disk cache valid for every scene (no closures compiled per configuration).

The built-in library of named materials, with a citation for every value, lives in
:mod:`sph.materials.library`; a scene names a material from it and may override any
parameter by its name in :data:`PARAMETERS`.
"""
from __future__ import annotations

import numpy as np

# --- model codes -------------------------------------------------------------------------
EOS_IDEAL_GAS = 0
EOS_TILLOTSON = 1
EOS_MURNAGHAN = 2
EOS_MODELS = {"ideal_gas": EOS_IDEAL_GAS, "tillotson": EOS_TILLOTSON, "murnaghan": EOS_MURNAGHAN}

YIELD_NONE = 0               # fluid: no deviatoric stress at all
YIELD_ELASTIC = 1            # elastic, never yields (tests, rubber rings)
YIELD_VON_MISES = 2          # constant Y_0 (Benz & Asphaug 1994), Y -> (1-D) Y_0
YIELD_PRESSURE_DEPENDENT = 3  # Jutzi 2015 eqs. 3-6: Collins et al. 2004 intact + friction
YIELD_MODELS = {
    "none": YIELD_NONE,
    "elastic": YIELD_ELASTIC,
    "von_mises": YIELD_VON_MISES,
    "pressure_dependent": YIELD_PRESSURE_DEPENDENT,
}

FRICTION_CONSTANT = 0        # mu = mu_d (eq. 9)
FRICTION_MU_OF_I = 1         # mu(I) of Jop et al. 2006 (eqs. 7-8)
FRICTION_MODELS = {"constant": FRICTION_CONSTANT, "mu_of_I": FRICTION_MU_OF_I}

POROSITY_NONE = 0
POROSITY_PALPHA_QUADRATIC = 1    # Jutzi et al. 2008 quadratic crush curve (P_e, P_s, alpha_e)
POROSITY_PALPHA_TWO_POWER = 2    # Jutzi et al. 2009 two-part crush curve (P_e, P_t, P_s, n1, n2)
POROSITY_MODELS = {
    "none": POROSITY_NONE,
    "palpha_quadratic": POROSITY_PALPHA_QUADRATIC,
    "palpha_two_power": POROSITY_PALPHA_TWO_POWER,
}

DAMAGE_NONE = 0
DAMAGE_GRADY_KIPP = 1
DAMAGE_MODELS = {"none": DAMAGE_NONE, "grady_kipp": DAMAGE_GRADY_KIPP}

MODEL_TABLES = {
    "eos": EOS_MODELS,
    "yield_model": YIELD_MODELS,
    "friction_law": FRICTION_MODELS,
    "porosity_model": POROSITY_MODELS,
    "damage_model": DAMAGE_MODELS,
}

# --- parameter slots: (name, SI unit, description) ---------------------------------------
# The order fixes the column of each parameter in the packed table. Append only.
PARAMETERS = [
    ("rho0", "kg/m^3", "reference (zero-pressure) density of the solid matrix"),
    ("gamma", "1", "ideal-gas adiabatic index"),
    ("tillotson_A", "Pa", "Tillotson A (bulk modulus)"),
    ("tillotson_B", "Pa", "Tillotson B"),
    ("tillotson_E0", "J/kg", "Tillotson E_0"),
    ("tillotson_Eiv", "J/kg", "Tillotson energy of incipient vaporisation E_iv"),
    ("tillotson_Ecv", "J/kg", "Tillotson energy of complete vaporisation E_cv"),
    ("tillotson_a", "1", "Tillotson a"),
    ("tillotson_b", "1", "Tillotson b"),
    ("tillotson_alpha", "1", "Tillotson alpha"),
    ("tillotson_beta", "1", "Tillotson beta"),
    ("murnaghan_K0", "Pa", "Murnaghan bulk modulus K_0"),
    ("murnaghan_n", "1", "Murnaghan exponent n"),
    ("bulk_modulus", "Pa", "bulk modulus used for elastic wave speeds and strain conversion"),
    ("shear_modulus", "Pa", "shear modulus mu (Hooke's law for the deviatoric stress)"),
    ("cohesion_Y0", "Pa", "shear strength at zero pressure Y_0 (von Mises yield stress)"),
    ("internal_friction_mu_i", "1", "coefficient of internal friction of intact rock mu_i (eq. 3)"),
    ("limiting_strength_Y_M", "Pa", "shear strength at infinite pressure Y_M (eq. 3)"),
    ("damaged_friction_mu_d", "1", "friction coefficient of damaged material mu_d (eqs. 5, 9)"),
    ("melt_energy_u_melt", "J/kg", "specific melt energy u_melt (eq. 4); 0 disables softening"),
    ("mu_s", "1", "mu(I): static friction coefficient mu_s (eq. 8)"),
    ("mu_2", "1", "mu(I): limiting friction coefficient mu_2 (eq. 8)"),
    ("I_0", "1", "mu(I): inertial-number constant I_0 (eq. 8)"),
    ("grain_size", "m", "mu(I): grain size d in the inertial number (eq. 7); 0 = particle size"),
    ("weibull_k", "1/m^3", "Weibull flaw density coefficient k"),
    ("weibull_m", "1", "Weibull exponent m"),
    ("crack_speed_fraction", "1", "crack growth speed over the longitudinal sound speed"),
    ("alpha_0", "1", "initial distention alpha_0 = rho_s / rho"),
    ("alpha_e", "1", "distention at the elastic limit alpha_e"),
    ("alpha_t", "1", "distention at the transition pressure alpha_t (two-power curve)"),
    ("P_e", "Pa", "crush curve: elastic limit pressure P_e"),
    ("P_t", "Pa", "crush curve: transition pressure P_t (two-power curve)"),
    ("P_s", "Pa", "crush curve: full-compaction pressure P_s"),
    ("crush_n1", "1", "crush curve exponent n_1 (two-power curve)"),
    ("crush_n2", "1", "crush curve exponent n_2 (two-power curve)"),
    ("porous_sound_speed", "m/s", "sound speed of the porous material in the elastic regime c_e"),
    ("density_floor_fraction", "1", "lower bound of density as a fraction of rho0 (0 = none)"),
    ("vaporisation_energy", "J/kg", "specific energy above which a particle counts as vapour"),
    ("grain_density", "kg/m^3", "mu(I): grain density rho_s in the inertial number (eq. 7); 0 = alpha rho"),
    ("intact_tension_constant", "1", "intact yield in tension (P < 0): 0 continues eq. 3 "
     "linearly, Y_i = max(0, Y_0 + mu_i P); 1 keeps Y_i = Y_0 (miluphcuda COLLINS_PLASTICITY)"),
]
PARAMETER_NAMES = [p[0] for p in PARAMETERS]
SLOT = {name: i for i, name in enumerate(PARAMETER_NAMES)}
N_PARAMS = len(PARAMETERS)

# Module-level integer constants for use inside @njit kernels (Numba freezes globals).
RHO0 = SLOT["rho0"]
GAMMA = SLOT["gamma"]
TILL_A = SLOT["tillotson_A"]
TILL_B = SLOT["tillotson_B"]
TILL_E0 = SLOT["tillotson_E0"]
TILL_EIV = SLOT["tillotson_Eiv"]
TILL_ECV = SLOT["tillotson_Ecv"]
TILL_SMALL_A = SLOT["tillotson_a"]
TILL_SMALL_B = SLOT["tillotson_b"]
TILL_ALPHA = SLOT["tillotson_alpha"]
TILL_BETA = SLOT["tillotson_beta"]
MURN_K0 = SLOT["murnaghan_K0"]
MURN_N = SLOT["murnaghan_n"]
BULK_MODULUS = SLOT["bulk_modulus"]
SHEAR_MODULUS = SLOT["shear_modulus"]
Y0 = SLOT["cohesion_Y0"]
MU_I = SLOT["internal_friction_mu_i"]
Y_M = SLOT["limiting_strength_Y_M"]
MU_D = SLOT["damaged_friction_mu_d"]
U_MELT = SLOT["melt_energy_u_melt"]
MU_S = SLOT["mu_s"]
MU_2 = SLOT["mu_2"]
I_0 = SLOT["I_0"]
GRAIN_SIZE = SLOT["grain_size"]
GRAIN_DENSITY = SLOT["grain_density"]
WEIBULL_K = SLOT["weibull_k"]
WEIBULL_M = SLOT["weibull_m"]
CRACK_SPEED_FRACTION = SLOT["crack_speed_fraction"]
ALPHA_0 = SLOT["alpha_0"]
ALPHA_E = SLOT["alpha_e"]
ALPHA_T = SLOT["alpha_t"]
P_E = SLOT["P_e"]
P_T = SLOT["P_t"]
P_S = SLOT["P_s"]
CRUSH_N1 = SLOT["crush_n1"]
CRUSH_N2 = SLOT["crush_n2"]
POROUS_SOUND_SPEED = SLOT["porous_sound_speed"]
DENSITY_FLOOR_FRACTION = SLOT["density_floor_fraction"]
VAPORISATION_ENERGY = SLOT["vaporisation_energy"]
INTACT_TENSION_CONSTANT = SLOT["intact_tension_constant"]

# Defaults for parameters a material does not set (dimensionless switches off).
DEFAULTS = {
    "gamma": 5.0 / 3.0,
    "crack_speed_fraction": 0.4,   # Benz & Asphaug 1994: c_g = 0.4 c_l
    "alpha_0": 1.0,
    "alpha_e": 1.0,
    "alpha_t": 1.0,
    # miluphcuda keeps the density of solids above ~1 % of rho0: an expanding spall or
    # fragment cloud can otherwise drive the continuity density to zero or below (seen in
    # the gypsum projectile at 3000 particles); gases have rho0 = 0 and so no floor
    "density_floor_fraction": 0.01,
}

MODEL_DEFAULTS = {
    "eos": "ideal_gas",
    "yield_model": "none",
    "friction_law": "constant",
    "porosity_model": "none",
    "damage_model": "none",
}


class MaterialTable:
    """The materials of one scene, packed for the compiled kernels.

    Attributes
    ----------
    names : list[str]
    params : float64[n_materials, N_PARAMS]
    eos, yield_model, friction_law, porosity_model, damage_model : int64[n_materials]
    records : list[dict]  the resolved parameter dicts (with ``source`` citations) for I/O
    """

    def __init__(self, records: list[dict]):
        n = len(records)
        self.records = records
        self.names = [r["name"] for r in records]
        self.params = np.zeros((n, N_PARAMS))
        self.codes = {key: np.zeros(n, dtype=np.int64) for key in MODEL_TABLES}
        for m, rec in enumerate(records):
            for key, table in MODEL_TABLES.items():
                value = rec.get(key, MODEL_DEFAULTS[key])
                if value not in table:
                    raise ValueError(
                        f"materials[{m}].{key}: unknown value {value!r}; expected one of {sorted(table)}")
                self.codes[key][m] = table[value]
            for name in PARAMETER_NAMES:
                value = rec.get(name, DEFAULTS.get(name, 0.0))
                self.params[m, SLOT[name]] = float(value)

    @property
    def eos(self):
        return self.codes["eos"]

    @property
    def yield_model(self):
        return self.codes["yield_model"]

    @property
    def friction_law(self):
        return self.codes["friction_law"]

    @property
    def porosity_model(self):
        return self.codes["porosity_model"]

    @property
    def damage_model(self):
        return self.codes["damage_model"]

    def __len__(self):
        return len(self.records)

    def uses(self, key: str, off_code: int = 0) -> bool:
        """True when any material switches the model ``key`` on (code != off_code)."""
        return bool(np.any(self.codes[key] != off_code))
