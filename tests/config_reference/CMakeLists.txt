# The shipped reference files of config/components/ are what their tools print with
# --print-config (teleop/app/field_options.hpp): one table per config struct makes the loader,
# the command-line options and the file, so the file cannot drift from the code. To refresh
# one after changing its table: `build/bin/TOOL --print-config > config/components/FILE`.
function(teleop_config_reference tool file)
  add_test(NAME config_reference_${tool}
    COMMAND sh -c "\"$1\" --print-config | diff -u \"$2\" - && echo \"$2 is what $1 --print-config prints\""
            sh $<TARGET_FILE:${tool}> ${CMAKE_SOURCE_DIR}/config/components/${file})
  set_tests_properties(config_reference_${tool} PROPERTIES LABELS config TIMEOUT 30)
endfunction()

teleop_config_reference(teleop-waypoints waypoints.yaml)
