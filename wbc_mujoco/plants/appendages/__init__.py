"""Appendage models beyond the typed lattice: panels by their physical data (``lattice_fit``,
``planar_panels``) and what was derived from what was typed (``report``)."""
