# tests for gcode (filled by the stage's owner)
