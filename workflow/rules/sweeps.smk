# Result family "sweeps": placeholder until its issue lands (registers nothing yet).
