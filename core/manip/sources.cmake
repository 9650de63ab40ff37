# Sources of the manip area (paths relative to core/).
