"""The particle state: one array per field (structure of arrays).

Vectors and tensors are stored with three components whatever the scene's dimension
(unused components are zero), so every compiled loop is the same in 1, 2 and 3D. A 2D
scene is plane strain and a 1D scene uniaxial strain: the out-of-plane components of the
deviatoric stress are physical there and are kept.

Optional fields exist only where the scene uses them ("leave out what a scene does not
need"): ``damage`` with a damage model or an initial damage, ``distention`` with porosity,
``deviatoric_stress`` with strength, ``viscosity_alpha`` with the viscosity switch.
Readers treat an absent field as its default (damage 0, distention 1, stress 0; alpha 1,
though a run without the switch uses the scene's constant alpha).
"""
from __future__ import annotations

import numpy as np

#: name -> (trailing shape, dtype, SI unit, description); the snapshot schema's fields
FIELDS = {
    "id": ((), np.int64, "1", "particle identifier, unique and stable across snapshots"),
    "position": ((3,), np.float64, "m", "position"),
    "velocity": ((3,), np.float64, "m/s", "velocity"),
    "mass": ((), np.float64, "kg", "particle mass"),
    "density": ((), np.float64, "kg/m^3", "bulk mass density"),
    "specific_internal_energy": ((), np.float64, "J/kg", "specific internal energy"),
    "pressure": ((), np.float64, "Pa", "pressure (bulk, after porosity scaling)"),
    "sound_speed": ((), np.float64, "m/s", "bulk sound speed from the EOS"),
    "smoothing_length": ((), np.float64, "m", "SPH smoothing length h (kernel support 2h)"),
    "material_id": ((), np.int64, "1", "index into the materials group"),
}
OPTIONAL_FIELDS = {
    "damage": ((), np.float64, "1", "tensile damage D in [0, 1] (Grady-Kipp)"),
    "distention": ((), np.float64, "1", "distention alpha = rho_s / rho >= 1 (P-alpha)"),
    "deviatoric_stress": ((3, 3), np.float64, "Pa", "deviatoric stress tensor S"),
    "viscosity_alpha": ((), np.float64, "1",
                        "the particle's own artificial-viscosity alpha (Morris & Monaghan 1997 "
                        "switch)"),
}
OPTIONAL_DEFAULTS = {"damage": 0.0, "distention": 1.0, "deviatoric_stress": 0.0,
                     "viscosity_alpha": 1.0}


class Particles:
    """Particle arrays; ``fields`` maps a field name to its array (first axis = particle)."""

    def __init__(self, n: int, optional: tuple[str, ...] = ()):
        self.fields: dict[str, np.ndarray] = {}
        for name, (shape, dtype, _, _) in FIELDS.items():
            self.fields[name] = np.zeros((n,) + shape, dtype=dtype)
        self.fields["id"][:] = np.arange(n)
        for name in optional:
            self.add_field(name)

    @classmethod
    def from_arrays(cls, **arrays) -> "Particles":
        n = len(arrays["mass"])
        optional = tuple(k for k in arrays if k in OPTIONAL_FIELDS)
        p = cls(n, optional)
        for name, value in arrays.items():
            p.set(name, value)
        return p

    def add_field(self, name: str) -> None:
        if name in self.fields:
            return
        shape, dtype, _, _ = OPTIONAL_FIELDS[name]
        self.fields[name] = np.full((self.n,) + shape, OPTIONAL_DEFAULTS[name], dtype=dtype)

    def set(self, name: str, value) -> None:
        """Assign a field; vectors of fewer than 3 components are zero-padded."""
        if name not in self.fields:
            if name in OPTIONAL_FIELDS:
                self.add_field(name)
            else:
                self.fields[name] = np.array(value)
                return
        target = self.fields[name]
        value = np.asarray(value)
        if target.ndim == 2 and value.ndim == 2 and value.shape[1] < 3:
            target[:] = 0.0
            target[:, : value.shape[1]] = value
        elif target.ndim == 3 and value.ndim == 3 and value.shape[1] < 3:
            d = value.shape[1]
            target[:] = 0.0
            target[:, :d, :d] = value
            if d < 3:
                # traceless: the out-of-plane normal components share -trace of the block
                tr = np.trace(value, axis1=1, axis2=2)
                for k in range(d, 3):
                    target[:, k, k] = -tr / (3 - d)
        else:
            target[...] = value

    def __getattr__(self, name):
        fields = self.__dict__.get("fields")
        if fields is not None and name in fields:
            return fields[name]
        raise AttributeError(name)

    def __setattr__(self, name, value):
        # `p.velocity += dv` ends in `p.velocity = ...`: route it to the field, since an
        # instance attribute would shadow the field and go stale at the next re-sort
        fields = self.__dict__.get("fields")
        if fields is not None and name in fields:
            if np.shape(value) != fields[name].shape:
                raise ValueError(f"particle field {name!r}: shape {np.shape(value)} does not "
                                 f"match {fields[name].shape}")
            fields[name] = np.asarray(value, dtype=fields[name].dtype)
        else:
            object.__setattr__(self, name, value)

    @property
    def n(self) -> int:
        return self.fields["mass"].shape[0]

    def has(self, name: str) -> bool:
        return name in self.fields

    def copy(self) -> "Particles":
        p = Particles.__new__(Particles)
        p.fields = {k: v.copy() for k, v in self.fields.items()}
        return p

    def permute(self, order: np.ndarray) -> None:
        """Reorder every field (spatial sorting for memory locality)."""
        for k, v in self.fields.items():
            self.fields[k] = np.ascontiguousarray(v[order])

    def select(self, mask: np.ndarray) -> "Particles":
        p = Particles.__new__(Particles)
        p.fields = {k: v[mask].copy() for k, v in self.fields.items()}
        return p

    @staticmethod
    def concatenate(parts: list["Particles"]) -> "Particles":
        names = set()
        for part in parts:
            names |= set(part.fields)
        for part in parts:
            for name in names:
                if name not in part.fields and name in OPTIONAL_FIELDS:
                    part.add_field(name)
        p = Particles.__new__(Particles)
        p.fields = {k: np.concatenate([q.fields[k] for q in parts]) for k in parts[0].fields}
        p.fields["id"] = np.arange(p.n, dtype=np.int64)
        return p
