# pipeline: the named steps before slicing (load, repair, Q, place, orient).
curvy_add_test(pipeline_tests
  SOURCES test_slice_job.cpp
  LIBS curvy_pipeline)
