"""Initial conditions: particle bodies (:mod:`.bodies`), lithostatic profiles
(:mod:`.hydrostatic`) and the scene generators (:mod:`.generators`, one module each)."""
