# "archive": placeholder until issue 6 lands.
