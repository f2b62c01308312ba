# wavanim-crowd: many characters on all cores. Runtime only, plus the baker
# (when built) to generate its default clips.
add_executable(wavanim-crowd crowd.cpp)
target_link_libraries(wavanim-crowd PRIVATE wavanim::runtime)
find_package(Threads REQUIRED)
target_link_libraries(wavanim-crowd PRIVATE Threads::Threads)
if(TARGET wavanim::bake)
  target_link_libraries(wavanim-crowd PRIVATE wavanim::bake)
  target_compile_definitions(wavanim-crowd PRIVATE WAVANIM_CROWD_CAN_BAKE)
endif()
wavanim_warnings(wavanim-crowd)
