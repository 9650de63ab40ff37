# Sources of the cgcp area (paths relative to core/).
