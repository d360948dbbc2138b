# `primshade submit slurm` on a real one-node Slurm cluster on localhost (docs/farm.md),
# label `farm`: slurm_cluster_test.sh starts munged, slurmctld and slurmd from a generated
# slurm.conf in a temporary folder, submits, checks and tears the cluster down. It needs
# root, Debian's slurm-wlm and munge (scripts/install-deps.sh); where they are missing it
# exits 77, which CTest reports as skipped and CI (scripts/run-tests.sh) as a failure.
# Serial: it measures a task's overhead, and its tasks take the machine's cores. Not in the
# sanitizer builds (as tests/blender): the jobs would inherit the suite's ASAN_OPTIONS.
if(PRIMSHADE_SANITIZE)
  return()
endif()
add_test(NAME farm.slurm_cluster
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:primshade>)
set_tests_properties(farm.slurm_cluster PROPERTIES LABELS farm TIMEOUT 600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
