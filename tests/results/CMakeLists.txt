# Regression guard for the committed champions (results/*.genome): fingerprints, fitness bit
# for bit, the walking criterion for those listed in results/WALKING, and the robustness battery
# of those with a FILE.robustness.json.
gaitevo_add_test(champions_test champions_test.cpp LIBS gaitevo_master)
