"""d-offsets of plane curves and sections of offset surfaces.

Modules: ``pieces`` (source pieces: B-splines, polylines, explicit and implicit
curves; their sampling with position, normal and curvature), ``raw`` (raw offset
paths and their sharp or round joins at corners), ``intersect`` (crossings of the raw
paths: sweep and prune over chunk boxes, Newton refinement), ``distance`` (distance of
points to the source chains), ``trim`` (``offset_chains``: cut the raw paths at their
crossings, keep the pieces at distance >= d), ``assemble`` (kept pieces into offset
chains with their corners), ``limits`` (tolerance and vanishing checks before an
offset), ``critical`` (cusp and first-collision distances), ``equation`` (the exact
implicit offset equation, generic in d, by resultants), ``surface`` (sections of the
offset surface: the centre path of a ball tool).
"""
