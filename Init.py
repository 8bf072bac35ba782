# CAGD Sections & Offsets: application-side start-up (headless). Nothing to register:
# the document types live in freecad_cagd.app and are found by their module paths.
