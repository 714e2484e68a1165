"""Control-law synthesis (thesis §4.1): fit the MK-law family to optimal solutions, validate the
fitted laws on the analytical model, test their robustness by Monte-Carlo, recommend M̂ and
export the control-law parameter tables.
"""
