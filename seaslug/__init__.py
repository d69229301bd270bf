"""SeaSlug autopilot: command line, configuration and the SITL launcher."""
