# Cited validation cases (ctest -L validation). Each case: model.yaml + reference.json; the runner
# prints the Markdown table that validation/README.md shows.
find_program(CARBODY_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
foreach(case beam_free_free beam_cantilever two_dof_chain
             shell_fv12_quad shell_fv12_quad_lumped shell_fv12_quad_averaged shell_fv12_tri shell_fv12_skewed
             shell_fv12_unstructured shell_fv12_perturbed shell_ss_plate shell_fv32 shell_fv32_tri
             shell_tube_beam shell_tube_beam_warped shell_tube_torsion shell_tube_ring)
  add_test(NAME validation_${case}
           COMMAND ${CARBODY_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/validate.py --carbody $<TARGET_FILE:carbody>
                   ${CMAKE_CURRENT_SOURCE_DIR}/${case})
  set_tests_properties(validation_${case} PROPERTIES LABELS validation)
endforeach()
