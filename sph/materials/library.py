"""Built-in named materials, every value with its source (SI units).

``MATERIALS[name]`` is a dict of parameter values keyed by the names of
:data:`sph.materials.PARAMETERS` and the model keys of :data:`sph.materials.MODEL_TABLES`
(``eos``, ``yield_model``, ``friction_law``, ``porosity_model``, ``damage_model``), plus
``"source"``: a dict giving, for every one of those keys, the paper, table or code file the
value comes from. A source containing ``check`` marks a value quoted from a secondary source
or not confirmed against the original; ``ASSUMED`` marks a choice of ours where no source
gives the value (each is listed in ``docs/materials.md``). Parameters a material does not
set take :data:`sph.materials.DEFAULTS` (0 otherwise) when packed.

A scene names a material and may override parameters::

    record = resolve_material("basalt", {"cohesion_Y0": 1e9})

which returns a copy with the overrides applied (their source becomes ``"override"``),
checked for unknown keys and unphysical values (``ValueError`` naming the key).

Unit conversions from cgs sources: 1 dyn/cm^2 = 0.1 Pa, 1 erg/g = 1e-4 J/kg,
1 g/cm^3 = 1000 kg/m^3, and a Weibull ``k`` per cm^3 is 1e6 times that per m^3.
"""
from __future__ import annotations

import copy
import math

import numpy as np

from sph.materials import (
    DEFAULTS,
    MODEL_DEFAULTS,
    MODEL_TABLES,
    PARAMETER_NAMES,
    MaterialTable,
)

__all__ = ["MATERIALS", "DESCRIPTIONS", "list_materials", "resolve_material", "params_row",
           "parameter_tables_markdown"]

# --- citations used more than once -------------------------------------------------------
_BA99 = "Benz & Asphaug 1999, Icarus 142, 5, Table II"
_BA99_TILL_BASALT = (_BA99 + " (basalt); SI as in miluphcuda material_data/BasaltNakamura.cfg "
                     "and sphlatch param/tillotson_cgs.txt mat=2")
_BA99_BERN_BASALT = _BA99 + " (basalt), via sphlatch param/tillotson.txt mat=20 (cgs)"
_BA94_CRACK = "Benz & Asphaug 1994, Icarus 107, 98: crack growth speed 0.4 c_l"
_ALLEN_GRANITE = ("Allen 1967 via miluphcuda material_data/Granite.cfg (Marinova et al. 2011) "
                  "and sphlatch param/tillotson_cgs.txt mat=1")
_COLLINS_GRANITE = "miluphcuda material_data/Granite.cfg (Collins et al. 2004 model parameters)"
_BA99_ICE = (_BA99 + " (ice); SI as in miluphcuda material_data/Ice.cfg and sphlatch "
             "param/tillotson_cgs.txt mat=17")
_J15 = "Jutzi 2015, Planet. Space Sci. 107, 3"
_J15_GYPSUM = _J15 + ", sec. 2.3.2 (gypsum, Okamoto & Arakawa 2009)"
_J15_CLIFF = _J15 + ", sec. 2.3.1 (Jop et al. 2006 values)"
_J15_QSTAR = _J15 + ", sec. 3.2"
_J09_PUMICE = ("Jutzi et al. 2009 pumice crush curve, as in the miluphcuda documentation "
               "(reference/numbers.md; check)")
_SPHERAL_PUMICE = ("Spheral src/SolidMaterial/MaterialPropertiesLib.py 'pumice' (basalt "
                   "Tillotson constants, rho0 = 2.327 g/cm^3; check)")
_SPHERAL_NYLON = ("Spheral src/SolidMaterial/MaterialPropertiesLib.py 'nylon' (cgs; the "
                  "Tillotson constants of lucite, sphlatch param/tillotson_cgs.txt mat=6; check)")
_REGOLITH = "miluphcuda material_data/Regolith.cfg (Murnaghan granular regolith)"
_GMS01 = "Gray, Monaghan & Swift 2001, CMAME 190, 6641 (colliding rubber rings)"
_ECV_VAPOUR = "= tillotson_Ecv: energy of complete vaporisation (Tillotson 1962 definition)"
_A_IS_K = "= tillotson_A (the EOS bulk modulus; miluphcuda uses bulk_modulus = till_A for basalt)"

_BASALT_TILLOTSON = {
    "tillotson_A": (26.7e9, _BA99_TILL_BASALT),
    "tillotson_B": (26.7e9, _BA99_TILL_BASALT),
    "tillotson_E0": (487.0e6, _BA99_TILL_BASALT),
    "tillotson_Eiv": (4.72e6, _BA99_TILL_BASALT),
    "tillotson_Ecv": (18.2e6, _BA99_TILL_BASALT),
    "tillotson_a": (0.5, _BA99_TILL_BASALT),
    "tillotson_b": (1.5, _BA99_TILL_BASALT),
    "tillotson_alpha": (5.0, _BA99_TILL_BASALT),
    "tillotson_beta": (5.0, _BA99_TILL_BASALT),
}


def _proxy(table: dict, why: str) -> dict:
    """The same values with the source marked as a proxy for another material."""
    return {k: (v, f"PROXY ({why}): {src}") for k, (v, src) in table.items()}


def _till_derived(tillotson: dict) -> dict:
    """bulk_modulus = A and vaporisation_energy = E_cv for a Tillotson material."""
    return {
        "bulk_modulus": (tillotson["tillotson_A"][0], _A_IS_K),
        "vaporisation_energy": (tillotson["tillotson_Ecv"][0], _ECV_VAPOUR),
    }


# --- derived numbers, computed here so that the derivation is the code -------------------
# Gypsum (Okamoto & Arakawa 2009 run 1 via Jutzi 2015 Table 1): M_t = 12.1 g, D = 28.8 mm.
_GYPSUM_BULK_DENSITY = 12.1e-3 / (math.pi / 6.0 * 28.8e-3 ** 3)        # 967.4 kg/m^3
_GYPSUM_MATRIX_DENSITY = 2320.0      # gypsum mineral CaSO4.2H2O, 2.31-2.33 g/cm^3 (handbook)
_GYPSUM_YOUNG = 5.3e11 * 0.1         # Jutzi 2015: 5.3e11 dyn/cm^2 = 53 GPa
_GYPSUM_POISSON = 0.25               # ASSUMED (no value in the paper)
_GYPSUM_K = _GYPSUM_YOUNG / (3.0 * (1.0 - 2.0 * _GYPSUM_POISSON))    # 35.3 GPa
_GYPSUM_G = _GYPSUM_YOUNG / (2.0 * (1.0 + _GYPSUM_POISSON))          # 21.2 GPa
_GYPSUM_ALPHA0 = _GYPSUM_MATRIX_DENSITY / _GYPSUM_BULK_DENSITY       # 2.40
# The measured ~2 km/s (Okamoto & Arakawa 2009, via Jutzi 2015) is a *longitudinal* speed.
# In the elastic P-alpha regime both porous moduli are the matrix ones times f / alpha with
# f = (c_e / c_s)^2 (sph.porosity.p_alpha: bulk rho c_e^2, shear f G_s / alpha), so
# c_l^2 = c_e^2 (1 + 4 G_s / (3 K_s)) and the bulk c_e of the model is 2000 / 1.342.
_GYPSUM_LONGITUDINAL_SPEED = 2000.0
_GYPSUM_CE = _GYPSUM_LONGITUDINAL_SPEED / math.sqrt(1.0 + 4.0 * _GYPSUM_G / (3.0 * _GYPSUM_K))
# Weibull k fitted to run 1 at 12000 target particles (benchmarks/gypsum/README.md
# "Calibration"); the paper's k is 8e37 per cm^3 = 8e43 m^-3.
_GYPSUM_WEIBULL_K = 2.6e46

# Rubber, SI variant of the Gray, Monaghan & Swift (2001) rings: E = 1e7 Pa, nu = 0.3975.
_RUBBER_E = 1.0e7
_RUBBER_NU = 0.3975
_RUBBER_K = _RUBBER_E / (3.0 * (1.0 - 2.0 * _RUBBER_NU))   # 1.626e7 Pa
_RUBBER_G = _RUBBER_E / (2.0 * (1.0 + _RUBBER_NU))         # 3.578e6 Pa (G/K = 0.22)

# Porous elastic sound speed where no measurement exists: the gypsum measurement
# (c_l ~ 2 km/s, Jutzi 2015) is ~0.5 of its matrix bulk sound speed sqrt(K/rho_s) = 3.9 km/s;
# the same ratio is ASSUMED for the bulk c_e of the other porous materials (the Q* targets'
# runs were made with it; gypsum itself now uses the bulk c_e that gives c_l = 2 km/s, a
# ratio of 0.38).
_CE_RATIO = 0.5
_QSTAR_BULK_DENSITY = 1300.0         # Jutzi 2015 sec. 3.2: rho = 1.3 g/cm^3 for all targets
_BASALT_RHO0 = 2700.0
_PUMICE_RHO0 = 2327.0

_MU_S_GLASS = math.tan(math.radians(20.9))    # 0.3819
_MU_2_GLASS = math.tan(math.radians(32.76))   # 0.6434


def _entry(models: dict, params: dict) -> dict:
    """Build a library record from {key: (value, source)} dicts."""
    record = {}
    source = {}
    for key, (value, src) in {**models, **params}.items():
        record[key] = value
        source[key] = src
    record["source"] = source
    return record


def _models(eos, yield_model, friction_law, porosity_model, damage_model, src: dict):
    values = dict(eos=eos, yield_model=yield_model, friction_law=friction_law,
                  porosity_model=porosity_model, damage_model=damage_model)
    return {k: (v, src[k]) for k, v in values.items()}


def _qstar_target(number: int) -> dict:
    """Jutzi 2015 sec. 3.2 target types 1-4 (R_t = 100 km study, rho = 1300 kg/m^3)."""
    porous = number >= 3
    rho0 = _BASALT_RHO0 if porous else _QSTAR_BULK_DENSITY
    matrix_note = "matrix EOS not given in Jutzi 2015; basalt Tillotson ASSUMED"
    till = _proxy(_BASALT_TILLOTSON, matrix_note)
    params = {
        "rho0": (rho0, (
            "ASSUMED basalt matrix density (" + _BA99 + "); bulk 1300 kg/m^3 (" + _J15_QSTAR
            + ") reached with alpha_0 = 2700/1300" if porous else
            _J15_QSTAR + ": rho = 1.3 g/cm^3 and no crushing (alpha_0 = 1), so the matrix "
            "density is the bulk density")),
        **till,
        **_till_derived(_BASALT_TILLOTSON),
        "shear_modulus": (22.7e9, "ASSUMED basalt value, " + _BA99_BERN_BASALT),
        "damaged_friction_mu_d": (0.8, _J15_QSTAR + ": mu_d = 0.8 in all cases"),
        "limiting_strength_Y_M": (3.5e9, _J15_QSTAR + ": Y_M = 3.5 GPa in all cases"),
        "melt_energy_u_melt": (3.4e6, "ASSUMED basalt value, " + _BA99_BERN_BASALT
                               + ": 3.4e10 erg/g"),
        "alpha_0": (rho0 / _QSTAR_BULK_DENSITY if porous else 1.0, (
            "= rho0 / 1300 kg/m^3 (bulk density of " + _J15_QSTAR + ")" if porous else
            _J15_QSTAR + ": 'no crushing' targets have alpha_0 = 1")),
    }
    src = {
        "eos": "ASSUMED Tillotson (Jutzi 2015 does not give the matrix EOS)",
        "yield_model": (_J15_QSTAR + ": target 1 is purely hydrodynamic" if number == 1 else
                        _J15 + ", eqs. 3-6 (pressure-dependent yield)"),
        "friction_law": _J15 + ", eq. 9 (constant mu_d unless indicated otherwise)",
        "porosity_model": (_J15_QSTAR + ": pumice crush curve of Jutzi et al. 2009 (two-power)"
                           if porous else _J15_QSTAR + ": no crushing"),
        "damage_model": (_J15_QSTAR + ": target 4 is intact with cohesion and tensile strength"
                         if number == 4 else
                         _J15_QSTAR + ": fully damaged target, no tensile strength"),
    }
    models = _models("tillotson", "none" if number == 1 else "pressure_dependent", "constant",
                     "palpha_two_power" if porous else "none",
                     "grady_kipp" if number == 4 else "none", src)
    if number >= 2:
        if number == 4:
            params["cohesion_Y0"] = (100.0e6, _J15_QSTAR + ": target 4 Y_0 = 100 MPa")
            params["internal_friction_mu_i"] = (1.5, _J15_QSTAR + ": target 4 mu_i = 1.5")
        else:
            params["cohesion_Y0"] = (0.0, _J15_QSTAR + ": no cohesion")
            params["internal_friction_mu_i"] = (0.8, (
                "= mu_d: with Y_0 = 0 and mu_i = mu_d, Y_i >= Y_d = mu_d P and eq. 6 gives the "
                "fully damaged friction law whatever the damage field (" + _J15 + ", eqs. 3-6)"))
    if porous:
        params.update({
            "P_e": (1.0e6, _J09_PUMICE),
            "P_t": (6.80e7, _J09_PUMICE),
            "P_s": (2.13e8, _J09_PUMICE),
            "alpha_e": (4.64, _J09_PUMICE),
            "alpha_t": (1.90, _J09_PUMICE),
            "crush_n1": (12.0, _J09_PUMICE),
            "crush_n2": (3.0, _J09_PUMICE),
            "porous_sound_speed": (_CE_RATIO * math.sqrt(26.7e9 / rho0), (
                "ASSUMED 0.5 sqrt(A/rho0) of the matrix, the ratio of the gypsum's "
                "measured c_l ~ 2 km/s (" + _J15_GYPSUM + ") to its matrix sqrt(K/rho0)")),
        })
    if number == 4:
        params.update({
            "weibull_k": (4.0e35, "ASSUMED basalt value (not given in Jutzi 2015), "
                          + _BA99_BERN_BASALT + ": 4e29 cm^-3"),
            "weibull_m": (9.0, "ASSUMED basalt value, " + _BA99_BERN_BASALT),
            "crack_speed_fraction": (0.4, _BA94_CRACK),
        })
    return _entry(models, params)


def _build_library() -> dict:
    lib = {}

    # --- basalt: Benz & Asphaug (1999) -----------------------------------------------
    lib["basalt"] = _entry(
        _models("tillotson", "von_mises", "constant", "none", "grady_kipp", {
            "eos": _BA99 + ": Tillotson EOS",
            "yield_model": _BA99 + ": von Mises yield (Benz & Asphaug 1994)",
            "friction_law": "unused by von Mises (package default)",
            "porosity_model": _BA99 + ": non-porous",
            "damage_model": _BA99 + ": Grady-Kipp / Weibull flaws (Benz & Asphaug 1994)",
        }),
        {
            "rho0": (_BASALT_RHO0, _BA99_TILL_BASALT),
            **_BASALT_TILLOTSON,
            **_till_derived(_BASALT_TILLOTSON),
            "shear_modulus": (22.7e9, _BA99_BERN_BASALT + ": 2.27e11 dyn/cm^2"),
            "cohesion_Y0": (3.5e9, _BA99_BERN_BASALT + ": Y = 3.5e10 dyn/cm^2 (miluphcuda "
                            "BasaltNakamura.cfg yield_stress = 3.5e9)"),
            "limiting_strength_Y_M": (3.5e9, _J15 + ", sec. 3.1: the same Y_M as the von Mises "
                                      "Y_0 reproduces Benz & Asphaug 1999"),
            "melt_energy_u_melt": (3.4e6, _BA99_BERN_BASALT + ": 3.4e10 erg/g"),
            "weibull_k": (4.0e35, _BA99_BERN_BASALT + ": k = 4e29 cm^-3"),
            "weibull_m": (9.0, _BA99_BERN_BASALT),
            "crack_speed_fraction": (0.4, _BA94_CRACK),
        })

    # --- granite: Allen (1967) Tillotson, Collins et al. (2004) strength -------------------
    granite_till = {k: (v, _ALLEN_GRANITE) for k, v in {
        "tillotson_A": 18.0e9, "tillotson_B": 18.0e9, "tillotson_E0": 16.0e6,
        "tillotson_Eiv": 3.5e6, "tillotson_Ecv": 18.0e6, "tillotson_a": 0.5,
        "tillotson_b": 1.3, "tillotson_alpha": 5.0, "tillotson_beta": 5.0}.items()}
    lib["granite"] = _entry(
        _models("tillotson", "pressure_dependent", "constant", "none", "grady_kipp", {
            "eos": _ALLEN_GRANITE,
            "yield_model": _COLLINS_GRANITE,
            "friction_law": _J15 + ", eq. 9",
            "porosity_model": "non-porous intact rock",
            "damage_model": "Grady-Kipp / Weibull flaws (Benz & Asphaug 1994)",
        }),
        {
            "rho0": (2680.0, _ALLEN_GRANITE),
            **granite_till,
            **_till_derived(granite_till),
            "shear_modulus": (27.0e9, "miluphcuda material_data/Granite.cfg (sphlatch "
                              "param/tillotson.txt mat=1 gives 25 GPa; check)"),
            "cohesion_Y0": (90.0e6, _COLLINS_GRANITE + ": cohesion = 90 MPa"),
            "internal_friction_mu_i": (2.0, _COLLINS_GRANITE + ": mu_i = tan(1.11) = 2.0"),
            "limiting_strength_Y_M": (1.5e9, _COLLINS_GRANITE + ": yield_stress = 1.5 GPa"),
            "damaged_friction_mu_d": (0.8, _COLLINS_GRANITE + ": mu_d = tan(0.675) = 0.8"),
            "melt_energy_u_melt": (3.0e6, "sphlatch param/tillotson.txt mat=1: 3.0e10 erg/g "
                                   "(check)"),
            "weibull_k": (1.0e33, "sphlatch param/tillotson.txt mat=1: 1e27 cm^-3 (check)"),
            "weibull_m": (6.2, "sphlatch param/tillotson.txt mat=1 (check)"),
            "crack_speed_fraction": (0.4, _BA94_CRACK),
        })

    # --- ice: Benz & Asphaug (1999) ------------------------------------------------------
    ice_till = {k: (v, _BA99_ICE) for k, v in {
        "tillotson_A": 9.47e9, "tillotson_B": 9.47e9, "tillotson_E0": 10.0e6,
        "tillotson_Eiv": 0.773e6, "tillotson_Ecv": 3.04e6, "tillotson_a": 0.3,
        "tillotson_b": 0.1, "tillotson_alpha": 10.0, "tillotson_beta": 5.0}.items()}
    ice_bern = _BA99 + " (ice), via sphlatch param/tillotson.txt mat=17 (cgs)"
    lib["ice"] = _entry(
        _models("tillotson", "von_mises", "constant", "none", "grady_kipp", {
            "eos": _BA99 + ": Tillotson EOS",
            "yield_model": _BA99 + ": von Mises yield",
            "friction_law": "unused by von Mises (package default)",
            "porosity_model": _BA99 + ": non-porous",
            "damage_model": _BA99 + ": Grady-Kipp / Weibull flaws",
        }),
        {
            "rho0": (917.0, _BA99_ICE),
            **ice_till,
            **_till_derived(ice_till),
            "shear_modulus": (2.8e9, ice_bern + ": 2.8e10 dyn/cm^2; miluphcuda Ice.cfg"),
            "cohesion_Y0": (1.0e9, ice_bern + ": 1e10 dyn/cm^2; miluphcuda Ice.cfg"),
            "limiting_strength_Y_M": (1.0e9, "= cohesion_Y0 (as for basalt, " + _J15
                                      + ", sec. 3.1)"),
            "melt_energy_u_melt": (0.7e6, ice_bern + ": 7e9 erg/g"),
            "weibull_k": (1.28e38, ice_bern + ": 1.28e32 cm^-3 (miluphcuda Ice.cfg: 1e38 m^-3; "
                          "numbers.md: 1.4e38 m^-3; check)"),
            "weibull_m": (9.57, ice_bern + " (miluphcuda Ice.cfg: 9.6; check)"),
            "crack_speed_fraction": (0.4, _BA94_CRACK),
        })

    # --- granular glass beads (cliff collapse, Jutzi 2015 sec. 2.3.1) ---------------------
    glass_src = {
        "eos": ("Murnaghan with a soft bulk modulus (" + _REGOLITH + "): the cliff collapse "
                "is quasi-static, so a low sound speed keeps time steps long"),
        "yield_model": _J15 + ", eqs. 3-6 (fully damaged, cohesionless)",
        "friction_law": _J15 + ", eq. 9: constant mu_d = mu_s (the second case of sec. 2.3.1)",
        "porosity_model": "no compaction modelled (" + _J15 + ", sec. 2.3.1)",
        "damage_model": "granular material is fully damaged: no fracture model",
    }
    glass_params = {
        "rho0": (1500.0, "ASSUMED bulk density of a glass-bead packing: grain density "
                 "~2500 kg/m^3 x packing fraction ~0.6 (check); also " + _REGOLITH),
        "murnaghan_K0": (2.0e6, _REGOLITH + ": bulk_modulus = 2e6 Pa (c0 = 36.5 m/s; raise "
                         "as K0 = rho0 (10 sqrt(g H0))^2 for tall columns)"),
        "murnaghan_n": (4.0, _REGOLITH + ": n = 4"),
        "bulk_modulus": (2.0e6, _REGOLITH),
        "shear_modulus": (1.0e6, _REGOLITH),
        "cohesion_Y0": (0.0, _J15_CLIFF + ": cohesionless granular material"),
        "internal_friction_mu_i": (_MU_S_GLASS, (
            "= mu_s: with Y_0 = 0 and mu_i = mu_d the yield is mu_s P whatever the damage "
            "field (" + _J15 + ", eqs. 3-6)")),
        "limiting_strength_Y_M": (3.5e9, "ASSUMED (as " + _J15 + "; never reached at "
                                  "cliff-collapse pressures)"),
        "damaged_friction_mu_d": (_MU_S_GLASS, _J15_CLIFF + ": mu_d = mu_s = tan(20.9 deg)"),
        "mu_s": (_MU_S_GLASS, _J15_CLIFF + ": mu_s = tan(20.9 deg)"),
        "mu_2": (_MU_2_GLASS, _J15_CLIFF + ": mu_2 = tan(32.76 deg)"),
        "I_0": (0.279, _J15_CLIFF + ": I_0 = 0.279"),
        "grain_size": (1.15e-3, (
            "d of eq. 7 (" + _J15 + ": 'd is the particle size', i.e. the grain size, which the "
            "paper scales up with the column, sec. 2.3.1): glass beads of the Lajeunesse et al. "
            "(2005) experiments, d = 1.15 mm (check; Jop et al. 2006 calibrated mu(I) on 0.5 mm "
            "beads). With this d, the median I of the flowing grains is 0.01-0.06 and mu(I) - "
            "mu_s 0.01-0.045, as the paper says (I stays small); 0 would use the SPH smoothing length, which makes I and mu(I) "
            "resolution-dependent")),
        "grain_density": (2500.0, (
            "ASSUMED density of soda-lime glass beads (~2500 kg/m^3; check): rho_s of eq. 7 is "
            "the grain density (Jop et al. 2006), not the bulk density rho0 of the packing")),
    }
    lib["glass_beads"] = _entry(_models("murnaghan", "pressure_dependent", "constant",
                                        "none", "none", glass_src), glass_params)
    glass_mu_i_src = dict(glass_src)
    glass_mu_i_src["friction_law"] = _J15 + ", eq. 8: mu(I) of Jop et al. 2006 (sec. 2.3.1)"
    glass_mu_i_params = dict(glass_params)
    glass_mu_i_params["internal_friction_mu_i"] = (_MU_2_GLASS, (
        "= mu_2, so that the intact cap Y_i = mu_i P never limits mu(I) <= mu_2; needs the "
        "scene to start fully damaged (D = 1), " + _J15 + ", eqs. 5-6"))
    lib["glass_beads_mu_of_I"] = _entry(_models("murnaghan", "pressure_dependent", "mu_of_I",
                                                "none", "none", glass_mu_i_src),
                                        glass_mu_i_params)

    # --- rubber (colliding rubber rings) ---------------------------------------------------
    rubber_src = {
        "eos": _GMS01 + ": linear EOS P = c0^2 (rho - rho0), Murnaghan n = 1",
        "yield_model": _GMS01 + ": purely elastic",
        "friction_law": "unused (package default)",
        "porosity_model": "non-porous solid (no crush curve)",
        "damage_model": _GMS01 + ": no fracture",
    }
    si = "reference/numbers.md SI variant of " + _GMS01 + ": E = 1e7 Pa, nu = 0.3975"
    lib["rubber"] = _entry(_models("murnaghan", "elastic", "constant", "none", "none",
                                   rubber_src), {
        "rho0": (1000.0, "ASSUMED (density of rubber ~1000-1200 kg/m^3; not given with the SI "
                 "variant; check)"),
        "murnaghan_K0": (_RUBBER_K, "K = E / (3 (1 - 2 nu)), " + si),
        "murnaghan_n": (1.0, _GMS01 + ": linear EOS"),
        "bulk_modulus": (_RUBBER_K, "K = E / (3 (1 - 2 nu)), " + si),
        "shear_modulus": (_RUBBER_G, "G = E / (2 (1 + nu)), " + si + " (G/K = 0.22)"),
    })
    rings = "miluphcuda material_data/rubber_rings.cfg (" + _GMS01 + ", dimensionless units)"
    lib["rubber_dimensionless"] = _entry(_models("murnaghan", "elastic", "constant", "none",
                                                 "none", rubber_src), {
        "rho0": (1.0, rings + ": rho_0 = 1"),
        "murnaghan_K0": (1.0, rings + ": K_0 = 1"),
        "murnaghan_n": (1.0, rings + ": n = 1"),
        "bulk_modulus": (1.0, rings + ": bulk_modulus = 1"),
        "shear_modulus": (0.22, rings + ": shear_modulus = 0.22 (G/K = 0.22)"),
    })

    # --- porous gypsum (Okamoto & Arakawa 2009 targets, Jutzi 2015 sec. 2.3.2) ----------------
    gyps_proxy = "no gypsum Tillotson set published; basalt shape constants ASSUMED"
    gyps_till = _proxy({k: v for k, v in _BASALT_TILLOTSON.items()
                        if k not in ("tillotson_A", "tillotson_B")}, gyps_proxy)
    k_src = ("K = E / (3 (1 - 2 nu)) with E = 5.3e11 dyn/cm^2 = 53 GPa (" + _J15_GYPSUM
             + ") and nu = 0.25 ASSUMED")
    gyps_till["tillotson_A"] = (_GYPSUM_K, k_src)
    gyps_till["tillotson_B"] = (_GYPSUM_K, "= tillotson_A (ASSUMED, as A = B for basalt)")
    lib["gypsum"] = _entry(
        _models("tillotson", "pressure_dependent", "constant", "palpha_quadratic", "grady_kipp", {
            "eos": "Tillotson matrix EOS, PROXY constants (" + gyps_proxy + ")",
            "yield_model": _J15_GYPSUM + ": eqs. 3-6",
            "friction_law": _J15 + ", eq. 9",
            "porosity_model": _J15_GYPSUM + ": quadratic crush curve (Jutzi et al. 2008)",
            "damage_model": _J15_GYPSUM + ": Weibull parameters fitted to run 1",
        }),
        {
            "rho0": (_GYPSUM_MATRIX_DENSITY, "matrix: gypsum mineral CaSO4.2H2O density "
                     "2.31-2.33 g/cm^3 (handbook value; check)"),
            **gyps_till,
            "bulk_modulus": (_GYPSUM_K, k_src),
            "vaporisation_energy": (_BASALT_TILLOTSON["tillotson_Ecv"][0],
                                    "PROXY " + _ECV_VAPOUR),
            "shear_modulus": (_GYPSUM_G, "G = E / (2 (1 + nu)), E = 53 GPa (" + _J15_GYPSUM
                              + "), nu = 0.25 ASSUMED"),
            "cohesion_Y0": (30.0e6, "ASSUMED, inferred from " + _J15 + " Fig. 3 (Y_0 is not "
                            "given): the pressure-dependent and von Mises runs agree there only "
                            "if the intact yield does not bind; here that needs Y_0 >= 10-30 "
                            "MPa (benchmarks/gypsum: 2.5 MPa, the tensile strength, gives "
                            "m_l/M_t 0.85 against 0.28 for von Mises)"),
            "internal_friction_mu_i": (1.5, _J15_GYPSUM + ": mu_i = 1.5"),
            "limiting_strength_Y_M": (3.5e9, _J15_GYPSUM + ": Y_m = 3.5 GPa"),
            "damaged_friction_mu_d": (0.55, _J15_GYPSUM + ": mu_d = 0.55"),
            "melt_energy_u_melt": (0.0, "ASSUMED 0 (no melt softening; no value published)"),
            "weibull_k": (_GYPSUM_WEIBULL_K, "CALIBRATED on run 1 as " + _J15_GYPSUM + " did "
                          "('the Weibull parameters were varied ... to obtain a match of the "
                          "largest remnant for run 1'): m = 9.5 kept, k fitted at 12000 target "
                          "particles to m_l/M_t = 0.377 (benchmarks/gypsum); the paper's own "
                          "fit, k = 8e37 per cm^3 = 8e43 m^-3, gives 0.59 in this code. Weakest "
                          "flaw of the run-1 target (k V)^(-1/m) = 4.3e-5 (paper: ~3e-5; "
                          "8e43 m^-3 gives 7.9e-5)"),
            "weibull_m": (9.5, _J15_GYPSUM + ": m = 9.5"),
            "crack_speed_fraction": (0.4, _BA94_CRACK),
            "alpha_0": (_GYPSUM_ALPHA0, "= rho0 / rho_bulk, rho_bulk = M_t / (pi D^3 / 6) = "
                        "967 kg/m^3 from M_t = 12.1 g, D = 28.8 mm (" + _J15 + ", Table 1, run 1)"),
            "alpha_e": (_GYPSUM_ALPHA0, "= alpha_0: elastic compaction before P_e neglected "
                        "(ASSUMED; the quadratic curve of Jutzi et al. 2008 starts at alpha_e)"),
            "P_e": (1.0e7, _J15_GYPSUM + ": P_e = 1e8 dyn/cm^2"),
            "P_s": (4.0e8, _J15_GYPSUM + ": P_s = 4e9 dyn/cm^2"),
            "porous_sound_speed": (_GYPSUM_CE, "bulk c_e = c_l / sqrt(1 + 4 G / (3 K)) = 1491 "
                                   "m/s for the measured longitudinal speed c_l ~ 2 km/s ("
                                   + _J15_GYPSUM + "); see the derivation in the source"),
        })

    # --- pumice (Jutzi et al. 2009) --------------------------------------------------------
    pumice_till = {k: (v, _SPHERAL_PUMICE) for k, (v, _src) in _BASALT_TILLOTSON.items()}
    pumice_strength = (_J15_QSTAR + ", target 4 ('an intact porous body, similar to pumice'); "
                       "not a pumice measurement (check)")
    lib["pumice"] = _entry(
        _models("tillotson", "pressure_dependent", "constant", "palpha_two_power", "grady_kipp", {
            "eos": _SPHERAL_PUMICE,
            "yield_model": pumice_strength,
            "friction_law": _J15 + ", eq. 9",
            "porosity_model": _J09_PUMICE,
            "damage_model": "Grady-Kipp / Weibull flaws (Jutzi et al. 2009)",
        }),
        {
            "rho0": (_PUMICE_RHO0, _SPHERAL_PUMICE),
            **pumice_till,
            **_till_derived(pumice_till),
            "shear_modulus": (22.7e9, "ASSUMED basalt value for the matrix, " + _BA99_BERN_BASALT),
            "cohesion_Y0": (100.0e6, pumice_strength),
            "internal_friction_mu_i": (1.5, pumice_strength),
            "limiting_strength_Y_M": (3.5e9, pumice_strength),
            "damaged_friction_mu_d": (0.8, pumice_strength),
            "melt_energy_u_melt": (3.4e6, "ASSUMED basalt value, " + _BA99_BERN_BASALT),
            "weibull_k": (4.0e35, "ASSUMED basalt value (Jutzi et al. 2009 pumice fit not "
                          "available here), " + _BA99_BERN_BASALT),
            "weibull_m": (9.0, "ASSUMED basalt value, " + _BA99_BERN_BASALT),
            "crack_speed_fraction": (0.4, _BA94_CRACK),
            "alpha_0": (3.0, _J09_PUMICE + ": alpha_0 = 3.0 (bulk 776 kg/m^3)"),
            "alpha_e": (4.64, _J09_PUMICE),
            "alpha_t": (1.90, _J09_PUMICE),
            "P_e": (1.0e6, _J09_PUMICE),
            "P_t": (6.80e7, _J09_PUMICE),
            "P_s": (2.13e8, _J09_PUMICE),
            "crush_n1": (12.0, _J09_PUMICE),
            "crush_n2": (3.0, _J09_PUMICE),
            "porous_sound_speed": (_CE_RATIO * math.sqrt(26.7e9 / _PUMICE_RHO0), (
                "ASSUMED 0.5 sqrt(A/rho0) of the matrix, the ratio of the gypsum's "
                "measured c_l ~ 2 km/s (" + _J15_GYPSUM + ") to its matrix sqrt(K/rho0)")),
        })

    # --- nylon (projectiles of the gypsum experiments) --------------------------------------
    nylon_till = {k: (v, _SPHERAL_NYLON) for k, v in {
        "tillotson_A": 1.01e11 * 0.1, "tillotson_B": 3.38e11 * 0.1,
        "tillotson_E0": 7.0e10 * 1e-4, "tillotson_Eiv": 2.0e10 * 1e-4,
        "tillotson_Ecv": 2.4e10 * 1e-4, "tillotson_a": 0.6, "tillotson_b": 2.0,
        "tillotson_alpha": 10.0, "tillotson_beta": 5.0}.items()}
    lib["nylon"] = _entry(
        _models("tillotson", "von_mises", "constant", "none", "none", {
            "eos": _SPHERAL_NYLON,
            "yield_model": "von Mises (projectile; ASSUMED)",
            "friction_law": "unused by von Mises (package default)",
            "porosity_model": "non-porous solid (no crush curve)",
            "damage_model": "projectile fracture not modelled (ASSUMED)",
        }),
        {
            "rho0": (1185.0, _SPHERAL_NYLON + ": rho0 = 1.185 g/cm^3"),
            **nylon_till,
            **_till_derived(nylon_till),
            "shear_modulus": (1.0e9, "ASSUMED typical nylon 6/6: E ~ 2.8 GPa, nu ~ 0.4 "
                              "(handbook range; check)"),
            "cohesion_Y0": (7.0e7, "ASSUMED typical tensile yield of nylon 6/6, 50-85 MPa "
                            "(handbook range; check)"),
        })

    # --- the four Q* targets of Jutzi 2015 sec. 3.2 -----------------------------------------
    for number in (1, 2, 3, 4):
        lib[f"qstar_target_{number}"] = _qstar_target(number)

    # --- ideal gas (hydrodynamics tests) ------------------------------------------------------
    lib["ideal_gas"] = _entry(
        _models("ideal_gas", "none", "constant", "none", "none", {
            "eos": "ideal gas (Sedov-Taylor and shock-tube tests)",
            "yield_model": "fluid: no deviatoric stress",
            "friction_law": "unused (package default)",
            "porosity_model": "no porosity for a gas",
            "damage_model": "no fracture for a gas",
        }),
        {
            "rho0": (1.0, "nominal reference density (unused by the ideal-gas EOS)"),
            "gamma": (5.0 / 3.0, "monatomic ideal gas (Sedov-Taylor xi_0 = 1.152, "
                      "reference/numbers.md)"),
        })
    return lib


MATERIALS: dict[str, dict] = _build_library()

DESCRIPTIONS = {
    "basalt": "intact basalt of Benz & Asphaug (1999): Tillotson, von Mises, Grady-Kipp",
    "granite": "granite: Allen (1967) Tillotson, Collins et al. (2004) pressure-dependent yield",
    "ice": "water ice of Benz & Asphaug (1999)",
    "glass_beads": "cohesionless glass beads (cliff collapse), constant friction mu_s",
    "glass_beads_mu_of_I": "glass beads with the mu(I) law of Jop et al. (2006); start with D = 1",
    "rubber": "rubber of the colliding rings, SI (E = 1e7 Pa, nu = 0.3975), linear elastic",
    "rubber_dimensionless": "rubber rings in the dimensionless units of Gray et al. (2001)",
    "gypsum": "porous gypsum of Okamoto & Arakawa (2009), Jutzi (2015) sec. 2.3.2",
    "pumice": "porous pumice: Jutzi et al. (2009) two-power crush curve",
    "nylon": "nylon projectile (Tillotson constants of lucite)",
    "qstar_target_1": "Jutzi (2015) Q* target 1: no friction, no crushing, no cohesion",
    "qstar_target_2": "Jutzi (2015) Q* target 2: friction, no crushing, no cohesion",
    "qstar_target_3": "Jutzi (2015) Q* target 3: friction and crushing, no cohesion",
    "qstar_target_4": "Jutzi (2015) Q* target 4: friction, crushing and cohesion (intact)",
    "ideal_gas": "monatomic ideal gas, gamma = 5/3",
}

_ALLOWED_KEYS = set(PARAMETER_NAMES) | set(MODEL_TABLES)


def list_materials() -> list[str]:
    """Names of the built-in materials, sorted."""
    return sorted(MATERIALS)


def _number(key, value, name):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"material {name!r}: {key} = {value!r}: expected a number (SI units)")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"material {name!r}: {key} = {value!r}: expected a finite number")
    return value


def _check_physical(rec: dict, name: str) -> None:
    """Raise ValueError naming the first unphysical parameter of a resolved record."""
    def get(key):
        return rec.get(key, DEFAULTS.get(key, 0.0))

    def fail(key, expected):
        raise ValueError(f"material {name!r}: {key} = {get(key)!r}: expected {expected}")

    for key, table in MODEL_TABLES.items():
        value = rec.get(key, MODEL_DEFAULTS[key])
        if value not in table:
            raise ValueError(f"material {name!r}: {key} = {value!r}: expected one of "
                             f"{sorted(table)}")
    eos = rec.get("eos", MODEL_DEFAULTS["eos"])
    yield_model = rec.get("yield_model", MODEL_DEFAULTS["yield_model"])
    friction_law = rec.get("friction_law", MODEL_DEFAULTS["friction_law"])
    porosity = rec.get("porosity_model", MODEL_DEFAULTS["porosity_model"])
    damage = rec.get("damage_model", MODEL_DEFAULTS["damage_model"])

    if not get("rho0") > 0.0:
        fail("rho0", "> 0 kg/m^3")
    if eos == "ideal_gas" and not get("gamma") > 1.0:
        fail("gamma", "> 1")
    if "gamma" in rec and not get("gamma") > 1.0:
        fail("gamma", "> 1")
    nonnegative = ["tillotson_A", "tillotson_B", "tillotson_E0", "tillotson_Eiv",
                   "tillotson_Ecv", "tillotson_a", "tillotson_b", "tillotson_alpha",
                   "tillotson_beta", "murnaghan_K0", "murnaghan_n", "bulk_modulus",
                   "shear_modulus", "cohesion_Y0", "internal_friction_mu_i",
                   "limiting_strength_Y_M", "damaged_friction_mu_d", "melt_energy_u_melt",
                   "mu_s", "mu_2", "I_0", "grain_size", "weibull_k", "weibull_m", "P_e",
                   "P_t", "P_s", "crush_n1", "crush_n2", "porous_sound_speed",
                   "vaporisation_energy", "grain_density"]
    for key in nonnegative:
        if get(key) < 0.0:
            fail(key, ">= 0 (no negative moduli, energies, strengths or friction)")
    if eos == "tillotson":
        for key in ("tillotson_A", "tillotson_E0"):
            if not get(key) > 0.0:
                fail(key, "> 0 for the Tillotson EOS")
        if not get("tillotson_Ecv") > get("tillotson_Eiv"):
            fail("tillotson_Ecv", f"> tillotson_Eiv = {get('tillotson_Eiv')!r}")
    if eos == "murnaghan" and not get("murnaghan_K0") > 0.0:
        fail("murnaghan_K0", "> 0 for the Murnaghan EOS")
    if yield_model in ("elastic", "von_mises", "pressure_dependent") and not get("shear_modulus") > 0.0:
        fail("shear_modulus", f"> 0 for yield_model {yield_model!r}")
    if yield_model == "pressure_dependent" and not get("limiting_strength_Y_M") > get("cohesion_Y0"):
        fail("limiting_strength_Y_M", f"> cohesion_Y0 = {get('cohesion_Y0')!r} (eq. 3)")
    if friction_law == "mu_of_I":
        if not get("I_0") > 0.0:
            fail("I_0", "> 0 for friction_law 'mu_of_I'")
        if get("mu_2") < get("mu_s"):
            fail("mu_2", f">= mu_s = {get('mu_s')!r}")
    if damage == "grady_kipp":
        for key in ("weibull_k", "weibull_m"):
            if not get(key) > 0.0:
                fail(key, "> 0 for damage_model 'grady_kipp'")
    cf = get("crack_speed_fraction")
    if not 0.0 < cf <= 1.0:
        fail("crack_speed_fraction", "in (0, 1]")
    for key in ("alpha_0", "alpha_e", "alpha_t"):
        if get(key) < 1.0:
            fail(key, ">= 1 (distention alpha = rho_s / rho)")
    if porosity != "none":
        if not get("P_e") > 0.0:
            fail("P_e", "> 0 Pa")
        if not get("P_s") > get("P_e"):
            fail("P_s", f"> P_e = {get('P_e')!r}")
        if not get("porous_sound_speed") > 0.0:
            fail("porous_sound_speed", "> 0 m/s for a porous material")
    if porosity == "palpha_two_power":
        if not get("P_e") <= get("P_t") <= get("P_s"):
            fail("P_t", f"between P_e = {get('P_e')!r} and P_s = {get('P_s')!r}")
        for key in ("crush_n1", "crush_n2"):
            if not get(key) > 0.0:
                fail(key, "> 0 for porosity_model 'palpha_two_power'")
    if not 0.0 <= get("density_floor_fraction") < 1.0:
        fail("density_floor_fraction", "in [0, 1)")


def resolve_material(name: str, overrides: dict | None = None) -> dict:
    """A copy of library material ``name`` with ``overrides`` applied and checked.

    ``overrides`` maps parameter names (:data:`sph.materials.PARAMETERS`) or model keys to
    values; an overridden value's source becomes ``"override"``. The returned record has a
    ``"name"`` key and is ready for :class:`sph.materials.MaterialTable`. Raises
    ``ValueError`` naming the material and key for an unknown material or key, a value of
    the wrong type, or an unphysical value.
    """
    if name not in MATERIALS:
        raise ValueError(f"material {name!r}: unknown; expected one of {list_materials()}")
    record = copy.deepcopy(MATERIALS[name])
    for key, value in (overrides or {}).items():
        if key not in _ALLOWED_KEYS:
            raise ValueError(f"material {name!r}: unknown parameter {key!r}; expected a "
                             f"parameter of sph.materials.PARAMETERS or one of "
                             f"{sorted(MODEL_TABLES)}")
        if key in MODEL_TABLES:
            if value not in MODEL_TABLES[key]:
                raise ValueError(f"material {name!r}: {key} = {value!r}: expected one of "
                                 f"{sorted(MODEL_TABLES[key])}")
        else:
            value = _number(key, value, name)
        record[key] = value
        record["source"][key] = "override"
    _check_physical(record, name)
    record["name"] = name
    return record


def params_row(material) -> np.ndarray:
    """The packed float64 parameter row of a material (a library name or a resolved record),
    for calling the compiled EOS kernels directly in tests and plots."""
    record = resolve_material(material) if isinstance(material, str) else dict(material)
    record.setdefault("name", "material")
    return MaterialTable([record]).params[0].copy()


def parameter_tables_markdown() -> str:
    """One Markdown table per material (key, value, SI unit, source), for docs/materials.md."""
    from sph.materials import PARAMETERS

    units = {name: unit for name, unit, _ in PARAMETERS}
    lines = []
    for name in list_materials():
        entry = MATERIALS[name]
        lines += [f"### `{name}`", "", f"{DESCRIPTIONS[name]}.", "",
                  "| key | value | unit | source |", "|---|---|---|---|"]
        for key in MODEL_TABLES:
            lines.append(f"| {key} | `{entry[key]}` | | {entry['source'][key]} |")
        for key in PARAMETER_NAMES:
            if key in entry:
                lines.append(f"| {key} | {entry[key]:.6g} | {units[key]} | "
                             f"{entry['source'][key]} |")
        lines.append("")
    return "\n".join(lines) + "\n"
