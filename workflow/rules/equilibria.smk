# Result family "equilibria": placeholder until its issue lands (registers nothing yet).
