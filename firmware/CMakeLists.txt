# Control core. Every compiled target here is defined with dp_firmware_library() so that it
# builds with -fno-exceptions -fno-rtti (checked at configure time, see DpBuildFlags.cmake).
add_subdirectory(common)
add_subdirectory(math)
add_subdirectory(protocol)
add_subdirectory(app)
add_subdirectory(control)
add_subdirectory(estimation)
add_subdirectory(allocation)
add_subdirectory(operator)  # the operator-panel codec (dpctl, SIL, HIL)
add_subdirectory(programs)  # dpfw, dpctl
