# Tests on real servers that the tests start themselves: a one-node Slurm cluster on localhost
# (slurm_cluster.sh: munged, slurmctld and slurmd with a generated config in a fresh folder).
# A missing server fails them; nothing here skips.
if(ANIMATE3D_GUI)
  # Two batch.json files compared as batch_summaries_equal does it.
  add_executable(same_batch same_batch.cpp)
  target_link_libraries(same_batch PRIVATE a3d_app_core a3d_warnings)
  # 40 assets through `batch --slurm --submit` as 4 array tasks against a `--jobs 2` run, and a
  # task cancelled halfway and submitted again.
  add_test(NAME slurm_batch_on_a_one_node_cluster
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster.sh run -
            ${CMAKE_CURRENT_SOURCE_DIR}/slurm_batch_check.sh $<TARGET_FILE:animate3d>
            $<TARGET_FILE:same_batch> ${ANIMATE3D_TEST_DATA_DIR}/meshes
            ${CMAKE_BINARY_DIR}/test-output/slurm-batch)
  # It keeps both cores busy and runs its own daemons.
  set_tests_properties(slurm_batch_on_a_one_node_cluster PROPERTIES
    LABELS cluster TIMEOUT 1500 RUN_SERIAL TRUE)
endif()
