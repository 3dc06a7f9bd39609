# pipeline: the named steps before slicing (load, repair, Q, place, orient) and the session.
curvy_add_test(pipeline_tests
  SOURCES test_slice_job.cpp test_session.cpp test_curvy_work.cpp test_support_figures.cpp test_options.cpp
  LIBS curvy_pipeline curvy_analysis)
