# Result family "continuity": placeholder until its issue lands (registers nothing yet).
