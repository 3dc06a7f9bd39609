# tests for print: perimeters, skins, infill, bridges, ordering on hand-made slices.
curvy_add_test(print_tests SOURCES object_print_test.cpp infill_test.cpp skin_margin_test.cpp LIBS curvy_print)
