"""Input and output: HDF5 snapshots (:mod:`.snapshot`), XDMF sidecars (:mod:`.xdmf`),
cross-section plots (:mod:`.plotting`)."""
