"""The papers whose methods an SPH run used (``summary.json`` ``citations``; ``sph cite``).

:func:`scene_citations` reads a resolved scene and lists only the physics it enables, the
way REBOUND's ``Simulation.cite()`` does: the SPH equations, kernel, artificial viscosity
and time integration always; the solid scheme with ``strength.enabled``; the Grady-Kipp
damage with ``damage.enabled``; P-alpha porosity with ``porosity.enabled``; each equation
of state, yield model and friction law only if a material of the scene uses it;
Barnes-Hut gravity with ``gravity.self_gravity``; the source of a built-in initial
condition. Each record says what the run used the paper for. The entry format and the
references other stages share (Jutzi 2015, Barnes & Hut 1986, ...) live in
:mod:`handoff.citations` (the leaf package), the SPH-only ones here: one home per
reference. Bibliographic data as in ``docs/references.md`` and the module docstrings that
cite them (``sph/scheme/``, ``sph/kernels.py``, ``sph/integrator.py``, ...); DOIs only where
checked (see :mod:`handoff.citations`).
"""
from __future__ import annotations

from handoff.citations import (BARNES_HUT_1986, JUTZI_2015, citation, entry)

MONAGHAN_1992 = entry("Monaghan1992", "article", ["Monaghan, J. J."], 1992,
                      "Smoothed particle hydrodynamics",
                      "Annual Review of Astronomy and Astrophysics", 30, "543--574")
MONAGHAN_GINGOLD_1983 = entry("Monaghan1983", "article", ["Monaghan, J. J.", "Gingold, R. A."],
                              1983, "Shock simulation by the particle method SPH",
                              "Journal of Computational Physics", 52, "374--389")
BALSARA_1995 = entry("Balsara1995", "article", ["Balsara, D. S."], 1995,
                     "von Neumann stability analysis of smoothed particle hydrodynamics -- "
                     "suggestions for optimal algorithms", "Journal of Computational Physics",
                     121, "357--372")
MONAGHAN_LATTANZIO_1985 = entry("Monaghan1985", "article", ["Monaghan, J. J.",
                                                            "Lattanzio, J. C."], 1985,
                                "A refined particle method for astrophysical problems",
                                "Astronomy and Astrophysics", 149, "135--143")
WENDLAND_1995 = entry("Wendland1995", "article", ["Wendland, H."], 1995,
                      "Piecewise polynomial, positive definite and compactly supported radial "
                      "functions of minimal degree", "Advances in Computational Mathematics", 4,
                      "389--396")
DEHNEN_ALY_2012 = entry("Dehnen2012", "article", ["Dehnen, W.", "Aly, H."], 2012,
                        "Improving convergence in smoothed particle hydrodynamics simulations "
                        "without pairing instability", "Monthly Notices of the Royal "
                        "Astronomical Society", 425, "1068--1082")
HERNQUIST_KATZ_1989 = entry("Hernquist1989", "article", ["Hernquist, L.", "Katz, N."], 1989,
                            "TREESPH: a unification of SPH with the hierarchical tree method",
                            "The Astrophysical Journal Supplement Series", 70, "419--446")
MONAGHAN_1997 = entry("Monaghan1997", "article", ["Monaghan, J. J."], 1997,
                      "SPH and Riemann solvers", "Journal of Computational Physics", 136,
                      "298--307")
MORRIS_MONAGHAN_1997 = entry("Morris1997", "article", ["Morris, J. P.", "Monaghan, J. J."], 1997,
                             "A switch to reduce SPH viscosity",
                             "Journal of Computational Physics", 136, "41--50")
ROSSWOG_2000 = entry("Rosswog2000", "article", ["Rosswog, S.", "Davies, M. B.",
                                                "Thielemann, F.-K.", "Piran, T."], 2000,
                     "Merging neutron stars: asymmetric systems", "Astronomy and Astrophysics",
                     360, "171--184")
PRICE_2008 = entry("Price2008", "article", ["Price, D. J."], 2008,
                   "Modelling discontinuities and Kelvin-Helmholtz instabilities in SPH",
                   "Journal of Computational Physics", 227, "10040--10057")
SPRINGEL_2005 = entry("Springel2005", "article", ["Springel, V."], 2005,
                      "The cosmological simulation code GADGET-2", "Monthly Notices of the Royal "
                      "Astronomical Society", 364, "1105--1134")
SAITOH_MAKINO_2009 = entry("Saitoh2009", "article", ["Saitoh, T. R.", "Makino, J."], 2009,
                           "A necessary condition for individual time steps in SPH simulations",
                           "The Astrophysical Journal Letters", 697, "L99--L102")
LIBERSKY_PETSCHEK_1991 = entry("Libersky1991", "incollection", ["Libersky, L. D.",
                                                                 "Petschek, A. G."], 1991,
                               "Smooth particle hydrodynamics with strength of materials",
                               "Advances in the Free-Lagrange Method", None, "248--257",
                               publisher="Springer (Lecture Notes in Physics 395)")
RANDLES_LIBERSKY_1996 = entry("Randles1996", "article", ["Randles, P. W.", "Libersky, L. D."],
                              1996, "Smoothed particle hydrodynamics: some recent improvements "
                              "and applications", "Computer Methods in Applied Mechanics and "
                              "Engineering", 139, "375--408")
BENZ_ASPHAUG_1994 = entry("Benz1994", "article", ["Benz, W.", "Asphaug, E."], 1994,
                          "Impact simulations with fracture. I. Method and tests", "Icarus",
                          107, "98--116")
BENZ_ASPHAUG_1995 = entry("Benz1995", "article", ["Benz, W.", "Asphaug, E."], 1995,
                          "Simulations of brittle solids using smooth particle hydrodynamics",
                          "Computer Physics Communications", 87, "253--265")
GRADY_KIPP_1980 = entry("Grady1980", "article", ["Grady, D. E.", "Kipp, M. E."], 1980,
                        "Continuum modelling of explosive fracture in oil shale",
                        "International Journal of Rock Mechanics and Mining Sciences", 17,
                        "147--157")
COLLINS_2004 = entry("Collins2004", "article", ["Collins, G. S.", "Melosh, H. J.",
                                                "Ivanov, B. A."], 2004,
                     "Modeling damage and deformation in impact simulations",
                     "Meteoritics & Planetary Science", 39, "217--231")
JOP_2006 = entry("Jop2006", "article", ["Jop, P.", "Forterre, Y.", "Pouliquen, O."], 2006,
                 "A constitutive law for dense granular flows", "Nature", 441, "727--730")
MONAGHAN_2000 = entry("Monaghan2000", "article", ["Monaghan, J. J."], 2000,
                      "SPH without a tensile instability", "Journal of Computational Physics",
                      159, "290--311")
GRAY_2001 = entry("Gray2001", "article", ["Gray, J. P.", "Monaghan, J. J.", "Swift, R. P."],
                  2001, "SPH elastic dynamics", "Computer Methods in Applied Mechanics and "
                  "Engineering", 190, "6641--6662")
JUTZI_2008 = entry("Jutzi2008", "article", ["Jutzi, M.", "Benz, W.", "Michel, P."], 2008,
                   "Numerical simulations of impacts involving porous bodies. I. Implementing "
                   "sub-resolution porosity in a 3D SPH hydrocode", "Icarus", 198, "242--255")
JUTZI_2009 = entry("Jutzi2009", "article", ["Jutzi, M.", "Michel, P.", "Hiraoka, K.",
                                            "Nakamura, A. M.", "Benz, W."], 2009,
                   "Numerical simulations of impacts involving porous bodies. II. Comparison "
                   "with laboratory experiments", "Icarus", 201, "802--813")
TILLOTSON_1962 = entry("Tillotson1962", "techreport", ["Tillotson, J. H."], 1962,
                       "Metallic equations of state for hypervelocity impact",
                       "General Atomic", number="GA-3216")
MURNAGHAN_1944 = entry("Murnaghan1944", "article", ["Murnaghan, F. D."], 1944,
                       "The compressibility of media under extreme pressures",
                       "Proceedings of the National Academy of Sciences", 30, "244--247")
PRICE_MONAGHAN_2007 = entry("Price2007", "article", ["Price, D. J.", "Monaghan, J. J."], 2007,
                            "An energy-conserving formalism for adaptive gravitational force "
                            "softening in smoothed particle hydrodynamics and N-body codes",
                            "Monthly Notices of the Royal Astronomical Society", 374,
                            "1347--1358")
LEINHARDT_STEWART_2012 = entry("Leinhardt2012", "article", ["Leinhardt, Z. M.",
                                                             "Stewart, S. T."], 2012,
                               "Collisions between gravity-dominated bodies. I. Outcome regimes "
                               "and scaling laws", "The Astrophysical Journal", 745, "79")
SOD_1978 = entry("Sod1978", "article", ["Sod, G. A."], 1978,
                 "A survey of several finite difference methods for systems of nonlinear "
                 "hyperbolic conservation laws", "Journal of Computational Physics", 27, "1--31")
SEDOV_1959 = entry("Sedov1959", "book", ["Sedov, L. I."], 1959,
                   "Similarity and Dimensional Methods in Mechanics", "Academic Press")
LAJEUNESSE_2005 = entry("Lajeunesse2005", "article", ["Lajeunesse, E.", "Monnier, J. B.",
                                                      "Homsy, G. M."], 2005,
                        "Granular slumping on a horizontal surface", "Physics of Fluids", 17,
                        "103302")
OKAMOTO_ARAKAWA_2009 = entry("Okamoto2009", "article", ["Okamoto, C.", "Arakawa, M."], 2009,
                             "Experimental study on the collisional disruption of porous "
                             "gypsum spheres", "Meteoritics & Planetary Science", 44,
                             "1947--1954")

#: the built-in generators whose set-up follows a paper
GENERATOR_SOURCES = {
    "impact": (LEINHARDT_STEWART_2012, "the reduced specific impact energy Q_R that sizes "
                                       "the projectile (impact generator)"),
    "shock_tube": (SOD_1978, "the shock-tube initial states"),
    "sedov": (SEDOV_1959, "the point-explosion set-up"),
    "rubber_rings": (GRAY_2001, "the colliding-rings set-up"),
    "cliff_collapse": (LAJEUNESSE_2005, "the granular column set-up"),
    "gypsum_impact": (OKAMOTO_ARAKAWA_2009, "the laboratory impact set-up"),
}


def _materials(scene: dict) -> list[dict]:
    from sph.scene import resolve_material_record
    return [resolve_material_record(name, spec) for name, spec in scene["materials"].items()]


def scene_citations(scene: dict) -> list[dict]:
    """The citation records of a resolved scene (only what it enables), in a fixed order."""
    out = [citation(JUTZI_2015, "the method: SPH with the solid-body models of Jutzi (2015)"),
           citation(MONAGHAN_1992, "the SPH equations of density, momentum and energy"),
           citation(HERNQUIST_KATZ_1989, "the symmetrised kernel W(r_ij, h_ij)")]
    if scene["kernel"] == "wendland_c2":
        out += [citation(WENDLAND_1995, "the Wendland C2 kernel"),
                citation(DEHNEN_ALY_2012, "the Wendland C2 kernel in SPH")]
    else:
        out.append(citation(MONAGHAN_LATTANZIO_1985, "the cubic-spline kernel"))
    av = scene["artificial_viscosity"]
    if av["alpha"] > 0 or av["beta"] > 0:
        out.append(citation(MONAGHAN_GINGOLD_1983, "the artificial viscosity"))
        if av["balsara"]:
            out.append(citation(BALSARA_1995, "the Balsara switch of the artificial viscosity"))
        if av.get("switch", "none") == "morris_monaghan":
            out += [citation(MORRIS_MONAGHAN_1997, "the time-dependent viscosity alpha"),
                    citation(ROSSWOG_2000, "the bounded source term of the viscosity switch")]
    if scene.get("artificial_conductivity", {}).get("alpha", 0.0) > 0.0:
        out.append(citation(PRICE_2008, "the artificial thermal conductivity"))
    out += [citation(MONAGHAN_1997, "the signal speed of the Courant time step"),
            citation(SPRINGEL_2005, "the kick-drift-kick leapfrog"
                     + (" and the block time steps" if scene["time"].get("individual_steps")
                        else ""))]
    if scene["time"].get("individual_steps"):
        out.append(citation(SAITOH_MAKINO_2009, "the neighbour limit of individual time steps"))
    materials = _materials(scene)
    strength = bool(scene["strength"]["enabled"])
    if strength:
        out += [citation(LIBERSKY_PETSCHEK_1991, "SPH with strength: the stress tensor"),
                citation(BENZ_ASPHAUG_1994, "the solid scheme with elastic-plastic strength")]
        if scene["strength"].get("corrected_gradients"):
            out.append(citation(RANDLES_LIBERSKY_1996, "the corrected velocity gradient"))
        if any(m.get("yield_model") == "pressure_dependent" for m in materials):
            out.append(citation(COLLINS_2004, "the pressure-dependent intact yield (Jutzi "
                                              "2015 eq. 3)"))
        if any(m.get("friction_law") == "mu_of_I" for m in materials
               if m.get("yield_model") == "pressure_dependent"):
            out.append(citation(JOP_2006, "the rate-dependent friction mu(I) (Jutzi 2015 "
                                          "eqs. 7-8)"))
    if scene["artificial_stress"]["enabled"]:
        out += [citation(MONAGHAN_2000, "the artificial stress against the tensile "
                                        "instability"),
                citation(GRAY_2001, "the artificial stress in elastic dynamics")]
    if scene["damage"]["enabled"]:
        out += [citation(GRADY_KIPP_1980, "the tensile damage model with Weibull flaws"),
                citation(BENZ_ASPHAUG_1994, "the flaw assignment and damage growth in SPH"),
                citation(BENZ_ASPHAUG_1995, "the damage model in SPH")]
    if scene["porosity"]["enabled"]:
        out.append(citation(JUTZI_2008, "the P-alpha porosity model"))
        if any(m.get("porosity_model") == "palpha_two_power" for m in materials):
            out.append(citation(JUTZI_2009, "the two-power crush curve"))
    eos_used = {m.get("eos", "ideal_gas") for m in materials}
    if "tillotson" in eos_used:
        out.append(citation(TILLOTSON_1962, "the Tillotson equation of state"))
    if "murnaghan" in eos_used:
        out.append(citation(MURNAGHAN_1944, "the Murnaghan equation of state"))
    if scene["gravity"].get("self_gravity"):
        out += [citation(BARNES_HUT_1986, "the tree self-gravity"),
                citation(PRICE_MONAGHAN_2007, "the kernel-softened gravity")]
    ic = scene["initial_conditions"]
    if isinstance(ic, dict) and ic.get("generator") in GENERATOR_SOURCES:
        source, used_for = GENERATOR_SOURCES[ic["generator"]]
        out.append(citation(source, used_for))
    from handoff.citations import merge
    return merge(out)
