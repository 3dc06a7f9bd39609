# tests for integration (filled by the stage's owner)
