add_executable(wavanim-drag drag.cpp)
target_link_libraries(wavanim-drag PRIVATE wavanim::bake wavanim::pose_prior wavanim::ik)
wavanim_warnings(wavanim-drag)
