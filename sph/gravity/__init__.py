"""Self-gravity: the Barnes-Hut octree and direct sum (:mod:`.tree`) and the simulation
process that adds its accelerations (:mod:`.process`)."""
