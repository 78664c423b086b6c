"""swath-fe: wave loads on twin-hull cross structures, from CAD hull to FE load cases.

The data flow is one module per stage:
``geometry`` (hull mesh -> stations and sections) -> ``hydro`` (2D section
potential-flow solver) -> ``motions`` -> ``loads`` -> ``loadcases`` -> exporters.

Conventions (axes, signs, time dependence) are those of ``docs/theory.md`` in the
shared project notes: x forward, y to port, z up, origin on the calm waterline at
the centreplane, complex amplitudes with x(t) = Re[X exp(-i w t)].
"""

__version__ = "0.1.0"
