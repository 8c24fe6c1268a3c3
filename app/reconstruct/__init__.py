"""Physics-based reconstruction of vehicles from published figures (pure numerics).

aero: aerodynamic tables over Mach x incidence 0..180 deg from geometry; mass: mass, cg, inertia
and thrust tables from motor figures; vehicles: the note's Shotput and Scout SX-1; write: solve
the unpublished motor figures and write the vehicle files.
"""
