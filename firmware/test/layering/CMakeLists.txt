# The layering of firmware/lib (its CMakeLists.txt) is enforced by each library's include path. These
# ctest probes prove that it really refuses: each compiles one include with exactly one library's
# include path; an include the wrong way (or of a board header) must fail for that reason, and an
# allowed one must compile (so a probe cannot pass because the probe itself is broken).
function(layer_probe name library expect source)
  add_test(NAME layering.${name}
    COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
            "-DINCLUDES=$<JOIN:$<TARGET_PROPERTY:${library},INCLUDE_DIRECTORIES>,|>"
            -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/${source} -DEXPECT=${expect} "-DMISSING=${ARGN}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_include.cmake)
endfunction()

layer_probe(float_app_sees_its_layers fw_float_app pass allowed_float_app.cpp)
layer_probe(bridge_sees_protocol fw_bridge pass allowed_bridge.cpp)
layer_probe(control_cannot_include_float_app fw_control fail control_up.cpp float_app/float_app.h)
layer_probe(protocol_cannot_include_bridge fw_protocol fail protocol_up.cpp bridge/bridge_app.h)
layer_probe(mission_log_cannot_include_motion fw_mission_log fail mission_log_sideways.cpp motion/motion.h)
layer_probe(bridge_cannot_include_float_app fw_bridge fail bridge_sideways.cpp float_app/float_app.h)
layer_probe(protocol_cannot_include_arduino fw_protocol fail protocol_board.cpp Arduino.h)
