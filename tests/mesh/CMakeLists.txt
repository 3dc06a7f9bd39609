# tests for mesh (filled by the stage's owner)
