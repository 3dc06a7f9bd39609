# tests for slicing (filled by the stage's owner)
