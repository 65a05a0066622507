# Result family "wazewski": placeholder until its issue lands (registers nothing yet).
