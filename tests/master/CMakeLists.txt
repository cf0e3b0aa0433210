gaitevo_add_test(ga_test ga_test.cpp LIBS gaitevo_master)
gaitevo_add_test(checkpoint_test checkpoint_test.cpp LIBS gaitevo_master)
gaitevo_add_test(evolve_test evolve_test.cpp LIBS gaitevo_master)
