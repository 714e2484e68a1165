"""Explicit finite-element simulation of the folded web's spin deployment (thesis section 3.4).

Geometry and folding (:mod:`.mesh`, :mod:`.folding`), elements, hub and contact in one compiled
time loop (:mod:`.kernel`), feedback torques compiled from the law dataclasses
(:mod:`.torque_codes`), scenarios from case files (:mod:`.case`), the run wrapper with typed
results (:mod:`.simulate`), the comparison with the analytical model (:mod:`.compare`) and the
plotly animation (:mod:`.animation`).
"""
