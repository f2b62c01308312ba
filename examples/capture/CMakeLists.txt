add_executable(wavanim-capture capture.cpp)
target_link_libraries(wavanim-capture PRIVATE wavanim::bake wavanim::capture)
wavanim_warnings(wavanim-capture)
