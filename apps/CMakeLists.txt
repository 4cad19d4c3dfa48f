# Apps arrive with their issues (pm-map-build, pm-localize).
