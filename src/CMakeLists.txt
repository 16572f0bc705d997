# One static library per build (binsynth_core) holding every layer; the executable is a thin CLI
# and the Python module (src/python/) a thin binding over the same library.
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS
  core/*.cpp config/*.cpp assets/*.cpp scene/*.cpp render/*.cpp image/*.cpp
  physics/*.cpp sensor/*.cpp dataset/*.cpp codebook/*.cpp jobs/*.cpp)

add_library(binsynth_core STATIC ${CORE_SOURCES})
# Position-independent, so that the Python module (a shared object) links the same library. No
# semantic interposition: calls between the library's own functions stay direct and inlinable.
set_target_properties(binsynth_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(binsynth_core PRIVATE -fno-semantic-interposition)
# The denoiser's row loops are written branch-free for the vectoriser; with the default
# -ftrapping-math GCC keeps some of their selects as branches (a select may skip an operation
# that could raise a floating-point exception). Nothing reads those exceptions, and the flag
# changes no value (no reassociation, no reciprocal, signed zeros and NaNs kept).
set_source_files_properties(render/denoiser.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
target_include_directories(binsynth_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Bullet's own headers warn under -Wextra: include them as system headers.
target_include_directories(binsynth_core SYSTEM PUBLIC ${BULLET_INCLUDE_DIR} ${MINIZIP_INCLUDE_DIR})
target_compile_definitions(binsynth_core PUBLIC
  BINSYNTH_SHARE_DIR="${BINSYNTH_SHARE_DIR}"
  BINSYNTH_VERSION="${PROJECT_VERSION}")
target_link_libraries(binsynth_core PUBLIC
  embree TBB::tbb assimp::assimp binsynth_oiio yaml-cpp
  Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt Threads::Threads
  ${BULLET_LIBRARIES} ${MINIZIP_LIBRARY})

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(binsynth ${CLI_SOURCES})
target_link_libraries(binsynth PRIVATE binsynth_core CLI11::CLI11)
