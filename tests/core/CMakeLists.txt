# tests for core (filled by the stage's owner)
