"""The SPH schemes: fluid equations (:mod:`.fluid`), the solid stress-tensor scheme
(:mod:`.solid`), artificial viscosity and artificial stress."""
