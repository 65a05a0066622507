# "paper": placeholder until issue 6 lands.
