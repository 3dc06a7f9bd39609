# tests for io (filled by the stage's owner)
