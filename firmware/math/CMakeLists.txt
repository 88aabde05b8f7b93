# Math vocabulary of the whole project (angles, planar frames, vector types). Header-only;
# used by firmware/, and by sim_host/ and tests/ so that there is one definition of each.
dp_firmware_library(dp_math INTERFACE)
target_link_libraries(dp_math INTERFACE Eigen3::Eigen)
