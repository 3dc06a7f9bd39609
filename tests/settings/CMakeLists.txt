# tests for settings (filled by the stage's owner)
