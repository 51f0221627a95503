# The batch module (unit tests), `aniclipart batch` end to end with the tiny model, and on a real
# single-node Slurm started by the test (label "slurm"; skipped when slurm-wlm is not installed).
aniclipart_add_test(batch_tests
  SOURCES batch_test.cpp
  DEPS aniclipart::batch)
