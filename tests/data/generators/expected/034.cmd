gensky -defaults
