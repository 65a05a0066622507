# Result family "uniqueness": placeholder until its issue lands (registers nothing yet).
