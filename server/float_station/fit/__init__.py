"""Fitting float-sim's plant to the team's own float: a recorded depth and piston trace in, a float-sim
scenario, a report with uncertainties, controller settings and a rehearsal out."""
