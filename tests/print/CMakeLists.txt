# tests for print (filled by the stage's owner)
