"""Plane sections of surfaces: ``n . P(s, t) - level W(s, t) = 0`` per Bézier patch, and the
elementary surfaces in closed form.

Modules: ``height`` (the height function ``n . P / W`` of a patch and its critical
values, which are the only levels where a section's topology can change),
``patch`` (the curve ``F = N - d W = 0`` of one patch and what its paths share),
``regular`` (the regular (Morse) path between critical values), ``exact_path`` (the
exact path through the curve topology at and near them),
``analytic`` (exact sections of planes, cylinders, cones, spheres and tori),
``carrier`` (the curves of a surface's untrimmed section), ``trim`` (exact trimming
at the crossings of the plane with the face's edges), ``join`` (pieces joined by the
B-rep's edge and vertex keys, or by distance), ``surface`` (the pipeline:
``section_surface`` for a kernel ``BSplineSurface``, ``section_patches`` and the
steps the document side composes). ``docs/sections.md`` tells the whole story.
"""
