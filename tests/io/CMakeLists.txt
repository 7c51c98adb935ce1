demcal_add_test(test_io SOURCES test_job.cpp LIBS demcal_io)
