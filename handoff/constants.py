"""Physical constants shared by :mod:`handoff` and :mod:`reaccumulation` (SI units).

Both stages set the gravitational constant explicitly: REBOUND's default is G = 1 and its
``units = ('m', 's', 'kg')`` shortcut uses an older CODATA value, so neither is relied on.
"""
import scipy.constants


#: Newtonian constant of gravitation, m^3 kg^-1 s^-2: SciPy's CODATA 2018 recommended value
#: (Tiesinga et al. 2021, Rev. Mod. Phys. 93, 025010), the source sph and reaccumulation use too.
G_SI = scipy.constants.G

#: Unit strings written into every file this stage produces.
UNITS = {"length": "m", "mass": "kg", "time": "s", "velocity": "m/s",
         "momentum": "kg m/s", "angular_momentum": "kg m^2/s", "energy": "J",
         "specific_energy": "J/kg", "density": "kg/m^3"}
