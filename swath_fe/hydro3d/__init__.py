"""3D hydrodynamics: wetted panel meshes and the hydrodynamic backends.

The package may import the ground floor, the geometry, the mass model, the motions,
the viscous roll damping model (:mod:`swath_fe.roll_damping`) and the cut loads;
never the analysis, the load cases or the CLI. Capytaine is imported only inside
:mod:`.capytaine_backend`.
"""
