# Built-in materials (SI units), loaded and validated by sph/materials/library.py.
#
# Every value carries its source. A source may name a citation of the `citations`
# table in braces ({BA99}); a citation may use earlier ones. A parameter is given as
#   {value: <number>, unit: <SI unit of sph.materials.PARAMETERS>, source: ...}
# or derived, so that each number has one home:
#   {same_as: <key> | <material>.<key>, ...}  the value of another parameter
#   {derive: <function>, ...}  a named function of library.py (DERIVATIONS) of this
#                              material's parameters and `inputs`
# `inputs` are published or assumed numbers that are not kernel parameters (E, nu, ...).
# Models are {value: <name of sph.materials.MODEL_TABLES>, source: ...}.
# See docs/materials.md; the ASSUMED / check / PROXY markers are explained there.

citations:
  BA99: "Benz & Asphaug 1999, Icarus 142, 5, Table II"
  BA99_TILL_BASALT: "{BA99} (basalt); SI as in miluphcuda material_data/BasaltNakamura.cfg and sphlatch param/tillotson_cgs.txt mat=2"
  BA99_BERN_BASALT: "{BA99} (basalt), via sphlatch param/tillotson.txt mat=20 (cgs)"
  BA94_CRACK: "Benz & Asphaug 1994, Icarus 107, 98: crack growth speed 0.4 c_l"
  ALLEN_GRANITE: "Allen 1967 via miluphcuda material_data/Granite.cfg (Marinova et al. 2011) and sphlatch param/tillotson_cgs.txt mat=1"
  COLLINS_GRANITE: "miluphcuda material_data/Granite.cfg (Collins et al. 2004 model parameters)"
  BA99_ICE: "{BA99} (ice); SI as in miluphcuda material_data/Ice.cfg and sphlatch param/tillotson_cgs.txt mat=17"
  J15: "Jutzi 2015, Planet. Space Sci. 107, 3"
  J15_GYPSUM: "{J15}, sec. 2.3.2 (gypsum, Okamoto & Arakawa 2009)"
  J15_CLIFF: "{J15}, sec. 2.3.1 (Jop et al. 2006 values)"
  J15_QSTAR: "{J15}, sec. 3.2"
  J09_PUMICE: "Jutzi et al. 2009 pumice crush curve, as in the miluphcuda documentation (docs/references.md; check)"
  SPHERAL_PUMICE: "Spheral src/SolidMaterial/MaterialPropertiesLib.py 'pumice' (basalt Tillotson constants, rho0 = 2.327 g/cm^3; check)"
  SPHERAL_NYLON: "Spheral src/SolidMaterial/MaterialPropertiesLib.py 'nylon' (cgs; the Tillotson constants of lucite, sphlatch param/tillotson_cgs.txt mat=6; check)"
  REGOLITH: "miluphcuda material_data/Regolith.cfg (Murnaghan granular regolith)"
  GMS01: "Gray, Monaghan & Swift 2001, CMAME 190, 6641 (colliding rubber rings)"
  ECV_VAPOUR: "= tillotson_Ecv: energy of complete vaporisation (Tillotson 1962 definition)"
  A_IS_K: "= tillotson_A (the EOS bulk modulus; miluphcuda uses bulk_modulus = till_A for basalt)"
  ICE_BERN: "{BA99} (ice), via sphlatch param/tillotson.txt mat=17 (cgs)"
  QSTAR_MATRIX_NOTE: "matrix EOS not given in Jutzi 2015; basalt Tillotson ASSUMED"
  PUMICE_STRENGTH: "{J15_QSTAR}, target 4 ('an intact porous body, similar to pumice'); not a pumice measurement (check)"
  GYPSUM_PROXY: "no gypsum Tillotson set published; basalt shape constants ASSUMED"
  GYPSUM_K: "K = E / (3 (1 - 2 nu)) with E = 5.3e11 dyn/cm^2 = 53 GPa ({J15_GYPSUM}) and nu = 0.25 ASSUMED"
  RUBBER_SI: "docs/references.md SI variant of {GMS01}: E = 1e7 Pa, nu = 0.3975"
  RUBBER_RINGS: "miluphcuda material_data/rubber_rings.cfg ({GMS01}, dimensionless units)"
  QSTAR_CONSISTENT: "MODELLING CHOICE (ASSUMED; {J15_QSTAR} gives rho = 1.3 g/cm^3, alpha_0 = 1 and no EOS for the non-crushing targets): one body for the four target types, the matrix of targets 3-4 (basalt Tillotson shape constants and energies) with the bulk modulus those targets have at 1300 kg/m^3 before any crushing, so all four start with the same bulk elastic wave speed (docs/materials.md, 'The four Q* targets')"
  REGOLITH_SOFT: "Murnaghan with a soft bulk modulus ({REGOLITH}): the cliff collapse is quasi-static, so a low sound speed keeps time steps long"

materials:
  basalt:
    description: "intact basalt of Benz & Asphaug (1999): Tillotson, von Mises, Grady-Kipp"
    models:
      eos: {value: tillotson, source: "{BA99}: Tillotson EOS"}
      yield_model: {value: von_mises, source: "{BA99}: von Mises yield (Benz & Asphaug 1994)"}
      friction_law: {value: constant, source: "unused by von Mises (package default)"}
      porosity_model: {value: none, source: "{BA99}: non-porous"}
      damage_model: {value: grady_kipp, source: "{BA99}: Grady-Kipp / Weibull flaws (Benz & Asphaug 1994)"}
    parameters:
      rho0: {value: 2700.0, unit: "kg/m^3", source: "{BA99_TILL_BASALT}"}
      tillotson_A: {value: 2.67e10, unit: "Pa", source: "{BA99_TILL_BASALT}"}
      tillotson_B: {value: 2.67e10, unit: "Pa", source: "{BA99_TILL_BASALT}"}
      tillotson_E0: {value: 4.87e8, unit: "J/kg", source: "{BA99_TILL_BASALT}"}
      tillotson_Eiv: {value: 4.72e6, unit: "J/kg", source: "{BA99_TILL_BASALT}"}
      tillotson_Ecv: {value: 1.82e7, unit: "J/kg", source: "{BA99_TILL_BASALT}"}
      tillotson_a: {value: 0.5, unit: "1", source: "{BA99_TILL_BASALT}"}
      tillotson_b: {value: 1.5, unit: "1", source: "{BA99_TILL_BASALT}"}
      tillotson_alpha: {value: 5.0, unit: "1", source: "{BA99_TILL_BASALT}"}
      tillotson_beta: {value: 5.0, unit: "1", source: "{BA99_TILL_BASALT}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{A_IS_K}"}
      shear_modulus: {value: 2.27e10, unit: "Pa", source: "{BA99_BERN_BASALT}: 2.27e11 dyn/cm^2"}
      cohesion_Y0: {value: 3.5e9, unit: "Pa", source: "{BA99_BERN_BASALT}: Y = 3.5e10 dyn/cm^2 (miluphcuda BasaltNakamura.cfg yield_stress = 3.5e9)"}
      limiting_strength_Y_M: {value: 3.5e9, unit: "Pa", source: "{J15}, sec. 3.1: the same Y_M as the von Mises Y_0 reproduces Benz & Asphaug 1999"}
      melt_energy_u_melt: {value: 3.4e6, unit: "J/kg", source: "{BA99_BERN_BASALT}: 3.4e10 erg/g"}
      weibull_k: {value: 4.0e35, unit: "1/m^3", source: "{BA99_BERN_BASALT}: k = 4e29 cm^-3"}
      weibull_m: {value: 9.0, unit: "1", source: "{BA99_BERN_BASALT}"}
      crack_speed_fraction: {value: 0.4, unit: "1", source: "{BA94_CRACK}"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "{ECV_VAPOUR}"}

  granite:
    description: "granite: Allen (1967) Tillotson, Collins et al. (2004) pressure-dependent yield"
    models:
      eos: {value: tillotson, source: "{ALLEN_GRANITE}"}
      yield_model: {value: pressure_dependent, source: "{COLLINS_GRANITE}"}
      friction_law: {value: constant, source: "{J15}, eq. 9"}
      porosity_model: {value: none, source: "non-porous intact rock"}
      damage_model: {value: grady_kipp, source: "Grady-Kipp / Weibull flaws (Benz & Asphaug 1994)"}
    parameters:
      rho0: {value: 2680.0, unit: "kg/m^3", source: "{ALLEN_GRANITE}"}
      tillotson_A: {value: 1.8e10, unit: "Pa", source: "{ALLEN_GRANITE}"}
      tillotson_B: {value: 1.8e10, unit: "Pa", source: "{ALLEN_GRANITE}"}
      tillotson_E0: {value: 1.6e7, unit: "J/kg", source: "{ALLEN_GRANITE}"}
      tillotson_Eiv: {value: 3.5e6, unit: "J/kg", source: "{ALLEN_GRANITE}"}
      tillotson_Ecv: {value: 1.8e7, unit: "J/kg", source: "{ALLEN_GRANITE}"}
      tillotson_a: {value: 0.5, unit: "1", source: "{ALLEN_GRANITE}"}
      tillotson_b: {value: 1.3, unit: "1", source: "{ALLEN_GRANITE}"}
      tillotson_alpha: {value: 5.0, unit: "1", source: "{ALLEN_GRANITE}"}
      tillotson_beta: {value: 5.0, unit: "1", source: "{ALLEN_GRANITE}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{A_IS_K}"}
      shear_modulus: {value: 2.7e10, unit: "Pa", source: "miluphcuda material_data/Granite.cfg (sphlatch param/tillotson.txt mat=1 gives 25 GPa; check)"}
      cohesion_Y0: {value: 9.0e7, unit: "Pa", source: "{COLLINS_GRANITE}: cohesion = 90 MPa"}
      internal_friction_mu_i: {value: 2.0, unit: "1", source: "{COLLINS_GRANITE}: mu_i = tan(1.11) = 2.0"}
      limiting_strength_Y_M: {value: 1.5e9, unit: "Pa", source: "{COLLINS_GRANITE}: yield_stress = 1.5 GPa"}
      damaged_friction_mu_d: {value: 0.8, unit: "1", source: "{COLLINS_GRANITE}: mu_d = tan(0.675) = 0.8"}
      melt_energy_u_melt: {value: 3.0e6, unit: "J/kg", source: "sphlatch param/tillotson.txt mat=1: 3.0e10 erg/g (check)"}
      weibull_k: {value: 1.0e33, unit: "1/m^3", source: "sphlatch param/tillotson.txt mat=1: 1e27 cm^-3 (check)"}
      weibull_m: {value: 6.2, unit: "1", source: "sphlatch param/tillotson.txt mat=1 (check)"}
      crack_speed_fraction: {value: 0.4, unit: "1", source: "{BA94_CRACK}"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "{ECV_VAPOUR}"}

  ice:
    description: "water ice of Benz & Asphaug (1999)"
    models:
      eos: {value: tillotson, source: "{BA99}: Tillotson EOS"}
      yield_model: {value: von_mises, source: "{BA99}: von Mises yield"}
      friction_law: {value: constant, source: "unused by von Mises (package default)"}
      porosity_model: {value: none, source: "{BA99}: non-porous"}
      damage_model: {value: grady_kipp, source: "{BA99}: Grady-Kipp / Weibull flaws"}
    parameters:
      rho0: {value: 917.0, unit: "kg/m^3", source: "{BA99_ICE}"}
      tillotson_A: {value: 9.47e9, unit: "Pa", source: "{BA99_ICE}"}
      tillotson_B: {value: 9.47e9, unit: "Pa", source: "{BA99_ICE}"}
      tillotson_E0: {value: 1.0e7, unit: "J/kg", source: "{BA99_ICE}"}
      tillotson_Eiv: {value: 7.73e5, unit: "J/kg", source: "{BA99_ICE}"}
      tillotson_Ecv: {value: 3.04e6, unit: "J/kg", source: "{BA99_ICE}"}
      tillotson_a: {value: 0.3, unit: "1", source: "{BA99_ICE}"}
      tillotson_b: {value: 0.1, unit: "1", source: "{BA99_ICE}"}
      tillotson_alpha: {value: 10.0, unit: "1", source: "{BA99_ICE}"}
      tillotson_beta: {value: 5.0, unit: "1", source: "{BA99_ICE}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{A_IS_K}"}
      shear_modulus: {value: 2.8e9, unit: "Pa", source: "{ICE_BERN}: 2.8e10 dyn/cm^2; miluphcuda Ice.cfg"}
      cohesion_Y0: {value: 1.0e9, unit: "Pa", source: "{ICE_BERN}: 1e10 dyn/cm^2; miluphcuda Ice.cfg"}
      limiting_strength_Y_M: {value: 1.0e9, unit: "Pa", source: "= cohesion_Y0 (as for basalt, {J15}, sec. 3.1)"}
      melt_energy_u_melt: {value: 7.0e5, unit: "J/kg", source: "{ICE_BERN}: 7e9 erg/g"}
      weibull_k: {value: 1.28e38, unit: "1/m^3", source: "{ICE_BERN}: 1.28e32 cm^-3 (miluphcuda Ice.cfg: 1e38 m^-3; docs/references.md: 1.4e38 m^-3; check)"}
      weibull_m: {value: 9.57, unit: "1", source: "{ICE_BERN} (miluphcuda Ice.cfg: 9.6; check)"}
      crack_speed_fraction: {value: 0.4, unit: "1", source: "{BA94_CRACK}"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "{ECV_VAPOUR}"}

  glass_beads:
    description: "cohesionless glass beads (cliff collapse), constant friction mu_s"
    models:
      eos: {value: murnaghan, source: "{REGOLITH_SOFT}"}
      yield_model: {value: pressure_dependent, source: "{J15}, eqs. 3-6 (fully damaged, cohesionless)"}
      friction_law: {value: constant, source: "{J15}, eq. 9: constant mu_d = mu_s (the second case of sec. 2.3.1)"}
      porosity_model: {value: none, source: "no compaction modelled ({J15}, sec. 2.3.1)"}
      damage_model: {value: none, source: "granular material is fully damaged: no fracture model"}
    inputs:
      static_friction_angle: {value: 20.9, unit: "deg", source: "{J15_CLIFF}: mu_s = tan(20.9 deg)"}
      limiting_friction_angle: {value: 32.76, unit: "deg", source: "{J15_CLIFF}: mu_2 = tan(32.76 deg)"}
    parameters:
      rho0: {value: 1500.0, unit: "kg/m^3", source: "ASSUMED bulk density of a glass-bead packing: grain density ~2500 kg/m^3 x packing fraction ~0.6 (check); also {REGOLITH}"}
      murnaghan_K0: {value: 2.0e6, unit: "Pa", source: "{REGOLITH}: bulk_modulus = 2e6 Pa (c0 = 36.5 m/s; raise as K0 = rho0 (10 sqrt(g H0))^2 for tall columns)"}
      murnaghan_n: {value: 4.0, unit: "1", source: "{REGOLITH}: n = 4"}
      bulk_modulus: {same_as: murnaghan_K0, unit: "Pa", source: "{REGOLITH}"}
      shear_modulus: {value: 1.0e6, unit: "Pa", source: "{REGOLITH}"}
      cohesion_Y0: {value: 0.0, unit: "Pa", source: "{J15_CLIFF}: cohesionless granular material"}
      internal_friction_mu_i: {same_as: mu_s, unit: "1", source: "= mu_s: with Y_0 = 0 and mu_i = mu_d the yield is mu_s P whatever the damage field ({J15}, eqs. 3-6)"}
      limiting_strength_Y_M: {value: 3.5e9, unit: "Pa", source: "ASSUMED (as {J15}; never reached at cliff-collapse pressures)"}
      damaged_friction_mu_d: {same_as: mu_s, unit: "1", source: "{J15_CLIFF}: mu_d = mu_s = tan(20.9 deg)"}
      mu_s: {derive: friction_of_angle, input: static_friction_angle, unit: "1", source: "{J15_CLIFF}: mu_s = tan(20.9 deg)"}
      mu_2: {derive: friction_of_angle, input: limiting_friction_angle, unit: "1", source: "{J15_CLIFF}: mu_2 = tan(32.76 deg)"}
      I_0: {value: 0.279, unit: "1", source: "{J15_CLIFF}: I_0 = 0.279"}
      grain_size: {value: 0.00115, unit: "m", source: "d of eq. 7 ({J15}: 'd is the particle size', i.e. the grain size, which the paper scales up with the column, sec. 2.3.1): glass beads of the Lajeunesse et al. (2005) experiments, d = 1.15 mm (check; Jop et al. 2006 calibrated mu(I) on 0.5 mm beads). With this d, the median I of the flowing grains is 0.01-0.06 and mu(I) - mu_s 0.01-0.045, as the paper says (I stays small); 0 would use the SPH smoothing length, which makes I and mu(I) resolution-dependent"}
      grain_density: {value: 2500.0, unit: "kg/m^3", source: "ASSUMED density of soda-lime glass beads (~2500 kg/m^3; check): rho_s of eq. 7 is the grain density (Jop et al. 2006), not the bulk density rho0 of the packing"}

  glass_beads_mu_of_I:
    description: "glass beads with the mu(I) law of Jop et al. (2006); start with D = 1"
    models:
      eos: {value: murnaghan, source: "{REGOLITH_SOFT}"}
      yield_model: {value: pressure_dependent, source: "{J15}, eqs. 3-6 (fully damaged, cohesionless)"}
      friction_law: {value: mu_of_I, source: "{J15}, eq. 8: mu(I) of Jop et al. 2006 (sec. 2.3.1)"}
      porosity_model: {value: none, source: "no compaction modelled ({J15}, sec. 2.3.1)"}
      damage_model: {value: none, source: "granular material is fully damaged: no fracture model"}
    inputs:
      static_friction_angle: {value: 20.9, unit: "deg", source: "{J15_CLIFF}: mu_s = tan(20.9 deg)"}
      limiting_friction_angle: {value: 32.76, unit: "deg", source: "{J15_CLIFF}: mu_2 = tan(32.76 deg)"}
    parameters:
      rho0: {value: 1500.0, unit: "kg/m^3", source: "ASSUMED bulk density of a glass-bead packing: grain density ~2500 kg/m^3 x packing fraction ~0.6 (check); also {REGOLITH}"}
      murnaghan_K0: {value: 2.0e6, unit: "Pa", source: "{REGOLITH}: bulk_modulus = 2e6 Pa (c0 = 36.5 m/s; raise as K0 = rho0 (10 sqrt(g H0))^2 for tall columns)"}
      murnaghan_n: {value: 4.0, unit: "1", source: "{REGOLITH}: n = 4"}
      bulk_modulus: {same_as: murnaghan_K0, unit: "Pa", source: "{REGOLITH}"}
      shear_modulus: {value: 1.0e6, unit: "Pa", source: "{REGOLITH}"}
      cohesion_Y0: {value: 0.0, unit: "Pa", source: "{J15_CLIFF}: cohesionless granular material"}
      internal_friction_mu_i: {same_as: mu_2, unit: "1", source: "= mu_2, so that the intact cap Y_i = mu_i P never limits mu(I) <= mu_2; needs the scene to start fully damaged (D = 1), {J15}, eqs. 5-6"}
      limiting_strength_Y_M: {value: 3.5e9, unit: "Pa", source: "ASSUMED (as {J15}; never reached at cliff-collapse pressures)"}
      damaged_friction_mu_d: {same_as: mu_s, unit: "1", source: "{J15_CLIFF}: mu_d = mu_s = tan(20.9 deg)"}
      mu_s: {derive: friction_of_angle, input: static_friction_angle, unit: "1", source: "{J15_CLIFF}: mu_s = tan(20.9 deg)"}
      mu_2: {derive: friction_of_angle, input: limiting_friction_angle, unit: "1", source: "{J15_CLIFF}: mu_2 = tan(32.76 deg)"}
      I_0: {value: 0.279, unit: "1", source: "{J15_CLIFF}: I_0 = 0.279"}
      grain_size: {value: 0.00115, unit: "m", source: "d of eq. 7 ({J15}: 'd is the particle size', i.e. the grain size, which the paper scales up with the column, sec. 2.3.1): glass beads of the Lajeunesse et al. (2005) experiments, d = 1.15 mm (check; Jop et al. 2006 calibrated mu(I) on 0.5 mm beads). With this d, the median I of the flowing grains is 0.01-0.06 and mu(I) - mu_s 0.01-0.045, as the paper says (I stays small); 0 would use the SPH smoothing length, which makes I and mu(I) resolution-dependent"}
      grain_density: {value: 2500.0, unit: "kg/m^3", source: "ASSUMED density of soda-lime glass beads (~2500 kg/m^3; check): rho_s of eq. 7 is the grain density (Jop et al. 2006), not the bulk density rho0 of the packing"}

  rubber:
    description: "rubber of the colliding rings, SI (E = 1e7 Pa, nu = 0.3975), linear elastic"
    models:
      eos: {value: murnaghan, source: "{GMS01}: linear EOS P = c0^2 (rho - rho0), Murnaghan n = 1"}
      yield_model: {value: elastic, source: "{GMS01}: purely elastic"}
      friction_law: {value: constant, source: "unused (package default)"}
      porosity_model: {value: none, source: "non-porous solid (no crush curve)"}
      damage_model: {value: none, source: "{GMS01}: no fracture"}
    inputs:
      young_modulus: {value: 1.0e7, unit: "Pa", source: "{RUBBER_SI}"}
      poisson_ratio: {value: 0.3975, unit: "1", source: "{RUBBER_SI}"}
    parameters:
      rho0: {value: 1000.0, unit: "kg/m^3", source: "ASSUMED (density of rubber ~1000-1200 kg/m^3; not given with the SI variant; check)"}
      murnaghan_K0: {derive: bulk_modulus_from_young_poisson, unit: "Pa", source: "K = E / (3 (1 - 2 nu)), {RUBBER_SI}"}
      murnaghan_n: {value: 1.0, unit: "1", source: "{GMS01}: linear EOS"}
      bulk_modulus: {same_as: murnaghan_K0, unit: "Pa", source: "K = E / (3 (1 - 2 nu)), {RUBBER_SI}"}
      shear_modulus: {derive: shear_modulus_from_young_poisson, unit: "Pa", source: "G = E / (2 (1 + nu)), {RUBBER_SI} (G/K = 0.22)"}

  rubber_dimensionless:
    description: "rubber rings in the dimensionless units of Gray et al. (2001)"
    models:
      eos: {value: murnaghan, source: "{GMS01}: linear EOS P = c0^2 (rho - rho0), Murnaghan n = 1"}
      yield_model: {value: elastic, source: "{GMS01}: purely elastic"}
      friction_law: {value: constant, source: "unused (package default)"}
      porosity_model: {value: none, source: "non-porous solid (no crush curve)"}
      damage_model: {value: none, source: "{GMS01}: no fracture"}
    parameters:
      rho0: {value: 1.0, unit: "kg/m^3", source: "{RUBBER_RINGS}: rho_0 = 1"}
      murnaghan_K0: {value: 1.0, unit: "Pa", source: "{RUBBER_RINGS}: K_0 = 1"}
      murnaghan_n: {value: 1.0, unit: "1", source: "{RUBBER_RINGS}: n = 1"}
      bulk_modulus: {value: 1.0, unit: "Pa", source: "{RUBBER_RINGS}: bulk_modulus = 1"}
      shear_modulus: {value: 0.22, unit: "Pa", source: "{RUBBER_RINGS}: shear_modulus = 0.22 (G/K = 0.22)"}

  gypsum:
    description: "porous gypsum of Okamoto & Arakawa (2009), Jutzi (2015) sec. 2.3.2"
    models:
      eos: {value: tillotson, source: "Tillotson matrix EOS, PROXY constants ({GYPSUM_PROXY})"}
      yield_model: {value: pressure_dependent, source: "{J15_GYPSUM}: eqs. 3-6"}
      friction_law: {value: constant, source: "{J15}, eq. 9"}
      porosity_model: {value: palpha_quadratic, source: "{J15_GYPSUM}: quadratic crush curve (Jutzi et al. 2008)"}
      damage_model: {value: grady_kipp, source: "{J15_GYPSUM}: Weibull parameters fitted to run 1"}
    inputs:
      young_modulus: {value: 5.3e10, unit: "Pa", source: "{J15_GYPSUM}: E = 5.3e11 dyn/cm^2 = 53 GPa"}
      poisson_ratio: {value: 0.25, unit: "1", source: "ASSUMED (no value in the paper)"}
      target_mass: {value: 0.0121, unit: "kg", source: "{J15}, Table 1, run 1: M_t = 12.1 g"}
      target_diameter: {value: 0.0288, unit: "m", source: "{J15}, Table 1, run 1: D = 28.8 mm"}
      longitudinal_speed: {value: 2000.0, unit: "m/s", source: "{J15_GYPSUM}: measured c_l ~ 2 km/s (Okamoto & Arakawa 2009), a longitudinal speed"}
    parameters:
      rho0: {value: 2320.0, unit: "kg/m^3", source: "matrix: gypsum mineral CaSO4.2H2O density 2.31-2.33 g/cm^3 (handbook value; check)"}
      tillotson_A: {derive: bulk_modulus_from_young_poisson, unit: "Pa", source: "{GYPSUM_K}"}
      tillotson_B: {same_as: tillotson_A, unit: "Pa", source: "= tillotson_A (ASSUMED, as A = B for basalt)"}
      tillotson_E0: {same_as: basalt.tillotson_E0, unit: "J/kg", source: "PROXY ({GYPSUM_PROXY}): {BA99_TILL_BASALT}"}
      tillotson_Eiv: {same_as: basalt.tillotson_Eiv, unit: "J/kg", source: "PROXY ({GYPSUM_PROXY}): {BA99_TILL_BASALT}"}
      tillotson_Ecv: {same_as: basalt.tillotson_Ecv, unit: "J/kg", source: "PROXY ({GYPSUM_PROXY}): {BA99_TILL_BASALT}"}
      tillotson_a: {same_as: basalt.tillotson_a, unit: "1", source: "PROXY ({GYPSUM_PROXY}): {BA99_TILL_BASALT}"}
      tillotson_b: {same_as: basalt.tillotson_b, unit: "1", source: "PROXY ({GYPSUM_PROXY}): {BA99_TILL_BASALT}"}
      tillotson_alpha: {same_as: basalt.tillotson_alpha, unit: "1", source: "PROXY ({GYPSUM_PROXY}): {BA99_TILL_BASALT}"}
      tillotson_beta: {same_as: basalt.tillotson_beta, unit: "1", source: "PROXY ({GYPSUM_PROXY}): {BA99_TILL_BASALT}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{GYPSUM_K}"}
      shear_modulus: {derive: shear_modulus_from_young_poisson, unit: "Pa", source: "G = E / (2 (1 + nu)), E = 53 GPa ({J15_GYPSUM}), nu = 0.25 ASSUMED"}
      cohesion_Y0: {value: 3.0e7, unit: "Pa", source: "ASSUMED, inferred from {J15} Fig. 3 (Y_0 is not given): the pressure-dependent and von Mises runs agree there only if the intact yield does not bind; here that needs Y_0 >= 10-30 MPa (benchmarks/gypsum: 2.5 MPa, the tensile strength, gives m_l/M_t 0.85 against 0.28 for von Mises)"}
      internal_friction_mu_i: {value: 1.5, unit: "1", source: "{J15_GYPSUM}: mu_i = 1.5"}
      limiting_strength_Y_M: {value: 3.5e9, unit: "Pa", source: "{J15_GYPSUM}: Y_m = 3.5 GPa"}
      damaged_friction_mu_d: {value: 0.55, unit: "1", source: "{J15_GYPSUM}: mu_d = 0.55"}
      melt_energy_u_melt: {value: 0.0, unit: "J/kg", source: "ASSUMED 0 (no melt softening; no value published)"}
      weibull_k: {value: 2.6e46, unit: "1/m^3", source: "CALIBRATED on run 1 as {J15_GYPSUM} did ('the Weibull parameters were varied ... to obtain a match of the largest remnant for run 1'): m = 9.5 kept, k fitted at 12000 target particles to m_l/M_t = 0.377 (benchmarks/gypsum); the paper's own fit, k = 8e37 per cm^3 = 8e43 m^-3, gives 0.59 in this code. Weakest flaw of the run-1 target (k V)^(-1/m) = 4.3e-5 (paper: ~3e-5; 8e43 m^-3 gives 7.9e-5)"}
      weibull_m: {value: 9.5, unit: "1", source: "{J15_GYPSUM}: m = 9.5"}
      crack_speed_fraction: {value: 0.4, unit: "1", source: "{BA94_CRACK}"}
      alpha_0: {derive: distention_of_sphere, unit: "1", source: "= rho0 / rho_bulk, rho_bulk = M_t / (pi D^3 / 6) = 967 kg/m^3 from M_t = 12.1 g, D = 28.8 mm ({J15}, Table 1, run 1)"}
      alpha_e: {same_as: alpha_0, unit: "1", source: "= alpha_0: elastic compaction before P_e neglected (ASSUMED; the quadratic curve of Jutzi et al. 2008 starts at alpha_e)"}
      P_e: {value: 1.0e7, unit: "Pa", source: "{J15_GYPSUM}: P_e = 1e8 dyn/cm^2"}
      P_s: {value: 4.0e8, unit: "Pa", source: "{J15_GYPSUM}: P_s = 4e9 dyn/cm^2"}
      porous_sound_speed: {derive: bulk_speed_from_longitudinal, unit: "m/s", source: "bulk c_e = c_l / sqrt(1 + 4 G / (3 K)) = 1491 m/s for the measured longitudinal speed c_l ~ 2 km/s ({J15_GYPSUM}); see the derivation in the source"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "PROXY {ECV_VAPOUR}"}

  pumice:
    description: "porous pumice: Jutzi et al. (2009) two-power crush curve"
    models:
      eos: {value: tillotson, source: "{SPHERAL_PUMICE}"}
      yield_model: {value: pressure_dependent, source: "{PUMICE_STRENGTH}"}
      friction_law: {value: constant, source: "{J15}, eq. 9"}
      porosity_model: {value: palpha_two_power, source: "{J09_PUMICE}"}
      damage_model: {value: grady_kipp, source: "Grady-Kipp / Weibull flaws (Jutzi et al. 2009)"}
    parameters:
      rho0: {value: 2327.0, unit: "kg/m^3", source: "{SPHERAL_PUMICE}"}
      tillotson_A: {same_as: basalt.tillotson_A, unit: "Pa", source: "{SPHERAL_PUMICE}"}
      tillotson_B: {same_as: basalt.tillotson_B, unit: "Pa", source: "{SPHERAL_PUMICE}"}
      tillotson_E0: {same_as: basalt.tillotson_E0, unit: "J/kg", source: "{SPHERAL_PUMICE}"}
      tillotson_Eiv: {same_as: basalt.tillotson_Eiv, unit: "J/kg", source: "{SPHERAL_PUMICE}"}
      tillotson_Ecv: {same_as: basalt.tillotson_Ecv, unit: "J/kg", source: "{SPHERAL_PUMICE}"}
      tillotson_a: {same_as: basalt.tillotson_a, unit: "1", source: "{SPHERAL_PUMICE}"}
      tillotson_b: {same_as: basalt.tillotson_b, unit: "1", source: "{SPHERAL_PUMICE}"}
      tillotson_alpha: {same_as: basalt.tillotson_alpha, unit: "1", source: "{SPHERAL_PUMICE}"}
      tillotson_beta: {same_as: basalt.tillotson_beta, unit: "1", source: "{SPHERAL_PUMICE}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{A_IS_K}"}
      shear_modulus: {same_as: basalt.shear_modulus, unit: "Pa", source: "ASSUMED basalt value for the matrix, {BA99_BERN_BASALT}"}
      cohesion_Y0: {value: 1.0e8, unit: "Pa", source: "{PUMICE_STRENGTH}"}
      internal_friction_mu_i: {value: 1.5, unit: "1", source: "{PUMICE_STRENGTH}"}
      limiting_strength_Y_M: {value: 3.5e9, unit: "Pa", source: "{PUMICE_STRENGTH}"}
      damaged_friction_mu_d: {value: 0.8, unit: "1", source: "{PUMICE_STRENGTH}"}
      melt_energy_u_melt: {same_as: basalt.melt_energy_u_melt, unit: "J/kg", source: "ASSUMED basalt value, {BA99_BERN_BASALT}"}
      weibull_k: {same_as: basalt.weibull_k, unit: "1/m^3", source: "ASSUMED basalt value (Jutzi et al. 2009 pumice fit not available here), {BA99_BERN_BASALT}"}
      weibull_m: {same_as: basalt.weibull_m, unit: "1", source: "ASSUMED basalt value, {BA99_BERN_BASALT}"}
      crack_speed_fraction: {value: 0.4, unit: "1", source: "{BA94_CRACK}"}
      alpha_0: {value: 3.0, unit: "1", source: "{J09_PUMICE}: alpha_0 = 3.0 (bulk 776 kg/m^3)"}
      alpha_e: {value: 4.64, unit: "1", source: "{J09_PUMICE}"}
      alpha_t: {value: 1.9, unit: "1", source: "{J09_PUMICE}"}
      P_e: {value: 1.0e6, unit: "Pa", source: "{J09_PUMICE}"}
      P_t: {value: 6.8e7, unit: "Pa", source: "{J09_PUMICE}"}
      P_s: {value: 2.13e8, unit: "Pa", source: "{J09_PUMICE}"}
      crush_n1: {value: 12.0, unit: "1", source: "{J09_PUMICE}"}
      crush_n2: {value: 3.0, unit: "1", source: "{J09_PUMICE}"}
      porous_sound_speed: {derive: porous_sound_speed_half_matrix, unit: "m/s", source: "ASSUMED 0.5 sqrt(A/rho0) of the matrix, the ratio of the gypsum's measured c_l ~ 2 km/s ({J15_GYPSUM}) to its matrix sqrt(K/rho0)"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "{ECV_VAPOUR}"}

  nylon:
    description: "nylon projectile (Tillotson constants of lucite)"
    models:
      eos: {value: tillotson, source: "{SPHERAL_NYLON}"}
      yield_model: {value: von_mises, source: "von Mises (projectile; ASSUMED)"}
      friction_law: {value: constant, source: "unused by von Mises (package default)"}
      porosity_model: {value: none, source: "non-porous solid (no crush curve)"}
      damage_model: {value: none, source: "projectile fracture not modelled (ASSUMED)"}
    parameters:
      rho0: {value: 1185.0, unit: "kg/m^3", source: "{SPHERAL_NYLON}: rho0 = 1.185 g/cm^3"}
      tillotson_A: {value: 1.01e10, unit: "Pa", source: "{SPHERAL_NYLON}"}
      tillotson_B: {value: 3.38e10, unit: "Pa", source: "{SPHERAL_NYLON}"}
      tillotson_E0: {value: 7.0e6, unit: "J/kg", source: "{SPHERAL_NYLON}"}
      tillotson_Eiv: {value: 2.0e6, unit: "J/kg", source: "{SPHERAL_NYLON}"}
      tillotson_Ecv: {value: 2.4e6, unit: "J/kg", source: "{SPHERAL_NYLON}"}
      tillotson_a: {value: 0.6, unit: "1", source: "{SPHERAL_NYLON}"}
      tillotson_b: {value: 2.0, unit: "1", source: "{SPHERAL_NYLON}"}
      tillotson_alpha: {value: 10.0, unit: "1", source: "{SPHERAL_NYLON}"}
      tillotson_beta: {value: 5.0, unit: "1", source: "{SPHERAL_NYLON}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{A_IS_K}"}
      shear_modulus: {value: 1.0e9, unit: "Pa", source: "ASSUMED typical nylon 6/6: E ~ 2.8 GPa, nu ~ 0.4 (handbook range; check)"}
      cohesion_Y0: {value: 7.0e7, unit: "Pa", source: "ASSUMED typical tensile yield of nylon 6/6, 50-85 MPa (handbook range; check)"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "{ECV_VAPOUR}"}

  qstar_target_1:
    description: "Jutzi (2015) Q* target 1: no friction, no crushing, no cohesion"
    models:
      eos: {value: tillotson, source: "ASSUMED Tillotson (Jutzi 2015 does not give the matrix EOS)"}
      yield_model: {value: none, source: "{J15_QSTAR}: target 1 is purely hydrodynamic"}
      friction_law: {value: constant, source: "{J15}, eq. 9 (constant mu_d unless indicated otherwise)"}
      porosity_model: {value: none, source: "{J15_QSTAR}: no crushing"}
      damage_model: {value: none, source: "{J15_QSTAR}: fully damaged target, no tensile strength"}
    parameters:
      rho0: {value: 1300.0, unit: "kg/m^3", source: "{J15_QSTAR}: rho = 1.3 g/cm^3 and no crushing (alpha_0 = 1), so the matrix density is the bulk density"}
      tillotson_A: {derive: bulk_modulus_matched_to, material: qstar_target_3, unit: "Pa", source: "{QSTAR_CONSISTENT}: A = K = rho c^2 of qstar_target_3 at its reference state"}
      tillotson_B: {same_as: tillotson_A, unit: "Pa", source: "{QSTAR_CONSISTENT}: B/A = 1 as for basalt ({BA99_TILL_BASALT})"}
      tillotson_E0: {same_as: basalt.tillotson_E0, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Eiv: {same_as: basalt.tillotson_Eiv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Ecv: {same_as: basalt.tillotson_Ecv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_a: {same_as: basalt.tillotson_a, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_b: {same_as: basalt.tillotson_b, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_alpha: {same_as: basalt.tillotson_alpha, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_beta: {same_as: basalt.tillotson_beta, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{A_IS_K}"}
      shear_modulus: {derive: shear_modulus_at_poisson_ratio_of, material: qstar_target_3, unit: "Pa", source: "{QSTAR_CONSISTENT}: G = K G_s / K_s, the Poisson ratio (0.17) of the basalt matrix of qstar_target_3 ({BA99_BERN_BASALT}: G_s = 22.7 GPa); the Carroll & Holt scaling of both moduli by the same factor"}
      limiting_strength_Y_M: {value: 3.5e9, unit: "Pa", source: "{J15_QSTAR}: Y_M = 3.5 GPa in all cases"}
      damaged_friction_mu_d: {value: 0.8, unit: "1", source: "{J15_QSTAR}: mu_d = 0.8 in all cases"}
      melt_energy_u_melt: {same_as: basalt.melt_energy_u_melt, unit: "J/kg", source: "ASSUMED basalt value, {BA99_BERN_BASALT}: 3.4e10 erg/g"}
      alpha_0: {value: 1.0, unit: "1", source: "{J15_QSTAR}: 'no crushing' targets have alpha_0 = 1"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "{ECV_VAPOUR}"}

  qstar_target_2:
    description: "Jutzi (2015) Q* target 2: friction, no crushing, no cohesion"
    models:
      eos: {value: tillotson, source: "ASSUMED Tillotson (Jutzi 2015 does not give the matrix EOS)"}
      yield_model: {value: pressure_dependent, source: "{J15}, eqs. 3-6 (pressure-dependent yield)"}
      friction_law: {value: constant, source: "{J15}, eq. 9 (constant mu_d unless indicated otherwise)"}
      porosity_model: {value: none, source: "{J15_QSTAR}: no crushing"}
      damage_model: {value: none, source: "{J15_QSTAR}: fully damaged target, no tensile strength"}
    parameters:
      rho0: {value: 1300.0, unit: "kg/m^3", source: "{J15_QSTAR}: rho = 1.3 g/cm^3 and no crushing (alpha_0 = 1), so the matrix density is the bulk density"}
      tillotson_A: {derive: bulk_modulus_matched_to, material: qstar_target_3, unit: "Pa", source: "{QSTAR_CONSISTENT}: A = K = rho c^2 of qstar_target_3 at its reference state"}
      tillotson_B: {same_as: tillotson_A, unit: "Pa", source: "{QSTAR_CONSISTENT}: B/A = 1 as for basalt ({BA99_TILL_BASALT})"}
      tillotson_E0: {same_as: basalt.tillotson_E0, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Eiv: {same_as: basalt.tillotson_Eiv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Ecv: {same_as: basalt.tillotson_Ecv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_a: {same_as: basalt.tillotson_a, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_b: {same_as: basalt.tillotson_b, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_alpha: {same_as: basalt.tillotson_alpha, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_beta: {same_as: basalt.tillotson_beta, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{A_IS_K}"}
      shear_modulus: {derive: shear_modulus_at_poisson_ratio_of, material: qstar_target_3, unit: "Pa", source: "{QSTAR_CONSISTENT}: G = K G_s / K_s, the Poisson ratio (0.17) of the basalt matrix of qstar_target_3 ({BA99_BERN_BASALT}: G_s = 22.7 GPa); the Carroll & Holt scaling of both moduli by the same factor"}
      cohesion_Y0: {value: 0.0, unit: "Pa", source: "{J15_QSTAR}: no cohesion"}
      internal_friction_mu_i: {value: 0.8, unit: "1", source: "= mu_d: with Y_0 = 0 and mu_i = mu_d, Y_i >= Y_d = mu_d P and eq. 6 gives the fully damaged friction law whatever the damage field ({J15}, eqs. 3-6)"}
      limiting_strength_Y_M: {value: 3.5e9, unit: "Pa", source: "{J15_QSTAR}: Y_M = 3.5 GPa in all cases"}
      damaged_friction_mu_d: {value: 0.8, unit: "1", source: "{J15_QSTAR}: mu_d = 0.8 in all cases"}
      melt_energy_u_melt: {same_as: basalt.melt_energy_u_melt, unit: "J/kg", source: "ASSUMED basalt value, {BA99_BERN_BASALT}: 3.4e10 erg/g"}
      alpha_0: {value: 1.0, unit: "1", source: "{J15_QSTAR}: 'no crushing' targets have alpha_0 = 1"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "{ECV_VAPOUR}"}

  qstar_target_3:
    description: "Jutzi (2015) Q* target 3: friction and crushing, no cohesion"
    models:
      eos: {value: tillotson, source: "ASSUMED Tillotson (Jutzi 2015 does not give the matrix EOS)"}
      yield_model: {value: pressure_dependent, source: "{J15}, eqs. 3-6 (pressure-dependent yield)"}
      friction_law: {value: constant, source: "{J15}, eq. 9 (constant mu_d unless indicated otherwise)"}
      porosity_model: {value: palpha_two_power, source: "{J15_QSTAR}: pumice crush curve of Jutzi et al. 2009 (two-power)"}
      damage_model: {value: none, source: "{J15_QSTAR}: fully damaged target, no tensile strength"}
    inputs:
      bulk_density: {value: 1300.0, unit: "kg/m^3", source: "{J15_QSTAR}: rho = 1.3 g/cm^3 for all targets"}
    parameters:
      rho0: {same_as: basalt.rho0, unit: "kg/m^3", source: "ASSUMED basalt matrix density ({BA99}); bulk 1300 kg/m^3 ({J15_QSTAR}) reached with alpha_0 = 2700/1300"}
      tillotson_A: {same_as: basalt.tillotson_A, unit: "Pa", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_B: {same_as: basalt.tillotson_B, unit: "Pa", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_E0: {same_as: basalt.tillotson_E0, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Eiv: {same_as: basalt.tillotson_Eiv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Ecv: {same_as: basalt.tillotson_Ecv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_a: {same_as: basalt.tillotson_a, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_b: {same_as: basalt.tillotson_b, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_alpha: {same_as: basalt.tillotson_alpha, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_beta: {same_as: basalt.tillotson_beta, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{A_IS_K}"}
      shear_modulus: {same_as: basalt.shear_modulus, unit: "Pa", source: "ASSUMED basalt value, {BA99_BERN_BASALT}"}
      cohesion_Y0: {value: 0.0, unit: "Pa", source: "{J15_QSTAR}: no cohesion"}
      internal_friction_mu_i: {value: 0.8, unit: "1", source: "= mu_d: with Y_0 = 0 and mu_i = mu_d, Y_i >= Y_d = mu_d P and eq. 6 gives the fully damaged friction law whatever the damage field ({J15}, eqs. 3-6)"}
      limiting_strength_Y_M: {value: 3.5e9, unit: "Pa", source: "{J15_QSTAR}: Y_M = 3.5 GPa in all cases"}
      damaged_friction_mu_d: {value: 0.8, unit: "1", source: "{J15_QSTAR}: mu_d = 0.8 in all cases"}
      melt_energy_u_melt: {same_as: basalt.melt_energy_u_melt, unit: "J/kg", source: "ASSUMED basalt value, {BA99_BERN_BASALT}: 3.4e10 erg/g"}
      alpha_0: {derive: distention_of_bulk_density, unit: "1", source: "= rho0 / 1300 kg/m^3 (bulk density of {J15_QSTAR})"}
      alpha_e: {same_as: pumice.alpha_e, unit: "1", source: "{J09_PUMICE}"}
      alpha_t: {same_as: pumice.alpha_t, unit: "1", source: "{J09_PUMICE}"}
      P_e: {same_as: pumice.P_e, unit: "Pa", source: "{J09_PUMICE}"}
      P_t: {same_as: pumice.P_t, unit: "Pa", source: "{J09_PUMICE}"}
      P_s: {same_as: pumice.P_s, unit: "Pa", source: "{J09_PUMICE}"}
      crush_n1: {same_as: pumice.crush_n1, unit: "1", source: "{J09_PUMICE}"}
      crush_n2: {same_as: pumice.crush_n2, unit: "1", source: "{J09_PUMICE}"}
      porous_sound_speed: {derive: porous_sound_speed_half_matrix, unit: "m/s", source: "ASSUMED 0.5 sqrt(A/rho0) of the matrix, the ratio of the gypsum's measured c_l ~ 2 km/s ({J15_GYPSUM}) to its matrix sqrt(K/rho0)"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "{ECV_VAPOUR}"}

  qstar_target_4:
    description: "Jutzi (2015) Q* target 4: friction, crushing and cohesion (intact)"
    models:
      eos: {value: tillotson, source: "ASSUMED Tillotson (Jutzi 2015 does not give the matrix EOS)"}
      yield_model: {value: pressure_dependent, source: "{J15}, eqs. 3-6 (pressure-dependent yield)"}
      friction_law: {value: constant, source: "{J15}, eq. 9 (constant mu_d unless indicated otherwise)"}
      porosity_model: {value: palpha_two_power, source: "{J15_QSTAR}: pumice crush curve of Jutzi et al. 2009 (two-power)"}
      damage_model: {value: grady_kipp, source: "{J15_QSTAR}: target 4 is intact with cohesion and tensile strength"}
    inputs:
      bulk_density: {value: 1300.0, unit: "kg/m^3", source: "{J15_QSTAR}: rho = 1.3 g/cm^3 for all targets"}
    parameters:
      rho0: {same_as: basalt.rho0, unit: "kg/m^3", source: "ASSUMED basalt matrix density ({BA99}); bulk 1300 kg/m^3 ({J15_QSTAR}) reached with alpha_0 = 2700/1300"}
      tillotson_A: {same_as: basalt.tillotson_A, unit: "Pa", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_B: {same_as: basalt.tillotson_B, unit: "Pa", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_E0: {same_as: basalt.tillotson_E0, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Eiv: {same_as: basalt.tillotson_Eiv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Ecv: {same_as: basalt.tillotson_Ecv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_a: {same_as: basalt.tillotson_a, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_b: {same_as: basalt.tillotson_b, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_alpha: {same_as: basalt.tillotson_alpha, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_beta: {same_as: basalt.tillotson_beta, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{A_IS_K}"}
      shear_modulus: {same_as: basalt.shear_modulus, unit: "Pa", source: "ASSUMED basalt value, {BA99_BERN_BASALT}"}
      cohesion_Y0: {value: 1.0e8, unit: "Pa", source: "{J15_QSTAR}: target 4 Y_0 = 100 MPa"}
      internal_friction_mu_i: {value: 1.5, unit: "1", source: "{J15_QSTAR}: target 4 mu_i = 1.5"}
      limiting_strength_Y_M: {value: 3.5e9, unit: "Pa", source: "{J15_QSTAR}: Y_M = 3.5 GPa in all cases"}
      damaged_friction_mu_d: {value: 0.8, unit: "1", source: "{J15_QSTAR}: mu_d = 0.8 in all cases"}
      melt_energy_u_melt: {same_as: basalt.melt_energy_u_melt, unit: "J/kg", source: "ASSUMED basalt value, {BA99_BERN_BASALT}: 3.4e10 erg/g"}
      weibull_k: {same_as: basalt.weibull_k, unit: "1/m^3", source: "ASSUMED basalt value (not given in Jutzi 2015), {BA99_BERN_BASALT}: 4e29 cm^-3"}
      weibull_m: {same_as: basalt.weibull_m, unit: "1", source: "ASSUMED basalt value, {BA99_BERN_BASALT}"}
      crack_speed_fraction: {value: 0.4, unit: "1", source: "{BA94_CRACK}"}
      alpha_0: {derive: distention_of_bulk_density, unit: "1", source: "= rho0 / 1300 kg/m^3 (bulk density of {J15_QSTAR})"}
      alpha_e: {same_as: pumice.alpha_e, unit: "1", source: "{J09_PUMICE}"}
      alpha_t: {same_as: pumice.alpha_t, unit: "1", source: "{J09_PUMICE}"}
      P_e: {same_as: pumice.P_e, unit: "Pa", source: "{J09_PUMICE}"}
      P_t: {same_as: pumice.P_t, unit: "Pa", source: "{J09_PUMICE}"}
      P_s: {same_as: pumice.P_s, unit: "Pa", source: "{J09_PUMICE}"}
      crush_n1: {same_as: pumice.crush_n1, unit: "1", source: "{J09_PUMICE}"}
      crush_n2: {same_as: pumice.crush_n2, unit: "1", source: "{J09_PUMICE}"}
      porous_sound_speed: {derive: porous_sound_speed_half_matrix, unit: "m/s", source: "ASSUMED 0.5 sqrt(A/rho0) of the matrix, the ratio of the gypsum's measured c_l ~ 2 km/s ({J15_GYPSUM}) to its matrix sqrt(K/rho0)"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "{ECV_VAPOUR}"}

  qstar_target_1_stiff:
    description: "Jutzi (2015) Q* target 1, stiff variant (basalt Tillotson A, B at the 1300 kg/m^3 bulk density, 1.7x the elastic wave speed of targets 3-4): no friction, no crushing, no cohesion"
    models:
      eos: {value: tillotson, source: "ASSUMED Tillotson (Jutzi 2015 does not give the matrix EOS)"}
      yield_model: {value: none, source: "{J15_QSTAR}: target 1 is purely hydrodynamic"}
      friction_law: {value: constant, source: "{J15}, eq. 9 (constant mu_d unless indicated otherwise)"}
      porosity_model: {value: none, source: "{J15_QSTAR}: no crushing"}
      damage_model: {value: none, source: "{J15_QSTAR}: fully damaged target, no tensile strength"}
    parameters:
      rho0: {value: 1300.0, unit: "kg/m^3", source: "{J15_QSTAR}: rho = 1.3 g/cm^3 and no crushing (alpha_0 = 1), so the matrix density is the bulk density"}
      tillotson_A: {same_as: basalt.tillotson_A, unit: "Pa", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_B: {same_as: basalt.tillotson_B, unit: "Pa", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_E0: {same_as: basalt.tillotson_E0, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Eiv: {same_as: basalt.tillotson_Eiv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Ecv: {same_as: basalt.tillotson_Ecv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_a: {same_as: basalt.tillotson_a, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_b: {same_as: basalt.tillotson_b, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_alpha: {same_as: basalt.tillotson_alpha, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_beta: {same_as: basalt.tillotson_beta, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{A_IS_K}"}
      shear_modulus: {same_as: basalt.shear_modulus, unit: "Pa", source: "ASSUMED basalt value, {BA99_BERN_BASALT}"}
      limiting_strength_Y_M: {value: 3.5e9, unit: "Pa", source: "{J15_QSTAR}: Y_M = 3.5 GPa in all cases"}
      damaged_friction_mu_d: {value: 0.8, unit: "1", source: "{J15_QSTAR}: mu_d = 0.8 in all cases"}
      melt_energy_u_melt: {same_as: basalt.melt_energy_u_melt, unit: "J/kg", source: "ASSUMED basalt value, {BA99_BERN_BASALT}: 3.4e10 erg/g"}
      alpha_0: {value: 1.0, unit: "1", source: "{J15_QSTAR}: 'no crushing' targets have alpha_0 = 1"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "{ECV_VAPOUR}"}

  qstar_target_2_stiff:
    description: "Jutzi (2015) Q* target 2, stiff variant (basalt Tillotson A, B at the 1300 kg/m^3 bulk density, 1.7x the elastic wave speed of targets 3-4): friction, no crushing, no cohesion"
    models:
      eos: {value: tillotson, source: "ASSUMED Tillotson (Jutzi 2015 does not give the matrix EOS)"}
      yield_model: {value: pressure_dependent, source: "{J15}, eqs. 3-6 (pressure-dependent yield)"}
      friction_law: {value: constant, source: "{J15}, eq. 9 (constant mu_d unless indicated otherwise)"}
      porosity_model: {value: none, source: "{J15_QSTAR}: no crushing"}
      damage_model: {value: none, source: "{J15_QSTAR}: fully damaged target, no tensile strength"}
    parameters:
      rho0: {value: 1300.0, unit: "kg/m^3", source: "{J15_QSTAR}: rho = 1.3 g/cm^3 and no crushing (alpha_0 = 1), so the matrix density is the bulk density"}
      tillotson_A: {same_as: basalt.tillotson_A, unit: "Pa", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_B: {same_as: basalt.tillotson_B, unit: "Pa", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_E0: {same_as: basalt.tillotson_E0, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Eiv: {same_as: basalt.tillotson_Eiv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_Ecv: {same_as: basalt.tillotson_Ecv, unit: "J/kg", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_a: {same_as: basalt.tillotson_a, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_b: {same_as: basalt.tillotson_b, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_alpha: {same_as: basalt.tillotson_alpha, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      tillotson_beta: {same_as: basalt.tillotson_beta, unit: "1", source: "PROXY ({QSTAR_MATRIX_NOTE}): {BA99_TILL_BASALT}"}
      bulk_modulus: {same_as: tillotson_A, unit: "Pa", source: "{A_IS_K}"}
      shear_modulus: {same_as: basalt.shear_modulus, unit: "Pa", source: "ASSUMED basalt value, {BA99_BERN_BASALT}"}
      cohesion_Y0: {value: 0.0, unit: "Pa", source: "{J15_QSTAR}: no cohesion"}
      internal_friction_mu_i: {value: 0.8, unit: "1", source: "= mu_d: with Y_0 = 0 and mu_i = mu_d, Y_i >= Y_d = mu_d P and eq. 6 gives the fully damaged friction law whatever the damage field ({J15}, eqs. 3-6)"}
      limiting_strength_Y_M: {value: 3.5e9, unit: "Pa", source: "{J15_QSTAR}: Y_M = 3.5 GPa in all cases"}
      damaged_friction_mu_d: {value: 0.8, unit: "1", source: "{J15_QSTAR}: mu_d = 0.8 in all cases"}
      melt_energy_u_melt: {same_as: basalt.melt_energy_u_melt, unit: "J/kg", source: "ASSUMED basalt value, {BA99_BERN_BASALT}: 3.4e10 erg/g"}
      alpha_0: {value: 1.0, unit: "1", source: "{J15_QSTAR}: 'no crushing' targets have alpha_0 = 1"}
      vaporisation_energy: {same_as: tillotson_Ecv, unit: "J/kg", source: "{ECV_VAPOUR}"}

  ideal_gas:
    description: "monatomic ideal gas, gamma = 5/3"
    models:
      eos: {value: ideal_gas, source: "ideal gas (Sedov-Taylor and shock-tube tests)"}
      yield_model: {value: none, source: "fluid: no deviatoric stress"}
      friction_law: {value: constant, source: "unused (package default)"}
      porosity_model: {value: none, source: "no porosity for a gas"}
      damage_model: {value: none, source: "no fracture for a gas"}
    parameters:
      rho0: {value: 1.0, unit: "kg/m^3", source: "nominal reference density (unused by the ideal-gas EOS)"}
      gamma: {value: 1.6666666666666667, unit: "1", source: "monatomic ideal gas (Sedov-Taylor xi_0 = 1.152, docs/references.md)"}
