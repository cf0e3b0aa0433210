# Regression guard for the committed champions (results/*.genome): fingerprints, fitness bit
# for bit, and the walking criterion for those listed in results/WALKING.
gaitevo_add_test(champions_test champions_test.cpp)
